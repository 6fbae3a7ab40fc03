#pragma once
/// @file
/// `policy-evaluation`: iterative policy evaluation of the equiprobable random policy on the
/// 4×4 gridworld (Sutton & Barto 2nd ed., Example 4.1, Figure 4.1).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 4.1: the two-array sweeps v_{k+1}(s) = Σ_a π(a|s) Σ p(s',r|s,a)[r + v_k(s')]
/// (eq. 4.5) from v_0 = 0, the values after k = 0, 1, 2, 3, 10 sweeps and at convergence
/// (exact policy evaluation), and the greedy policy with respect to each, against the book's
/// printed tables and the optimal actions. Exact: it has no runs.
Result policy_evaluation(const RunOptions& options = {});

/// The registry entry of `policy-evaluation`.
ExperimentInfo policy_evaluation_info();

}  // namespace mdp::classic
