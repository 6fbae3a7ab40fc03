#pragma once
/// @file
/// `dyna-maze`: Dyna-Q with 0, 5 and 50 planning steps on the Dyna maze (Sutton & Barto 2nd
/// ed., Example 8.1, Figure 8.2).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 8.2: tabular Dyna-Q (the book's last-outcome model) with n = 0, 5, 50 planning
/// steps per real step, α = 0.1, ε = 0.1, γ = 0.95, Q = 0, 50 episodes, 30 runs by default;
/// steps per episode against the exact shortest path, the exact expected length of the first
/// episode (a uniform random walk, since every value is 0 until the goal is first reached) and
/// of an ε-greedy optimal agent's episodes.
Result dyna_maze(const RunOptions& options = {});

/// The registry entry of `dyna-maze`.
ExperimentInfo dyna_maze_info();

}  // namespace mdp::classic
