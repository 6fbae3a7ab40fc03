#pragma once
/// @file
/// `gambler`: value iteration on the gambler's problem (Sutton & Barto 2nd ed., Example 4.3,
/// Figure 4.3).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 4.3 with p_h = 0.4: in-place value-iteration sweeps (the book's §4.4 box) from
/// V = 0, the estimates after sweeps 1, 2, 3 and 32 and at convergence, and the final policy,
/// against the exact solution (policy iteration), bold play and its closed-form values. Exact:
/// it has no runs.
Result gambler(const RunOptions& options = {});

/// The registry entry of `gambler`.
ExperimentInfo gambler_info();

}  // namespace mdp::classic
