#pragma once
/// @file
/// `n-step`: n-step TD on the 19-state random walk (Sutton & Barto 2nd ed., Example 7.1,
/// Figure 7.2).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 7.2: n-step TD for n = 1, 2, 4, …, 512 and α = 0.05, 0.10, …, 1 (α = 0 is
/// exact), V = 0 initially; the RMS error over the 19 states at the end of each of the first
/// 10 episodes, averaged over those episodes and over 100 runs.
Result n_step(const RunOptions& options = {});

/// The registry entry of `n-step`.
ExperimentInfo n_step_info();

}  // namespace mdp::classic
