#pragma once
/// @file
/// `cliff`: Sarsa against Q-learning on the cliff walk (Sutton & Barto 2nd ed., Example 6.6
/// and its graph).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Example 6.6: Sarsa and Q-learning, ε-greedy with ε = 0.1, α = 0.5, Q = 0, 500 episodes;
/// the sum of rewards per episode averaged over runs (and smoothed over 10 episodes for the
/// graph), the level each method settles at, and the paths their greedy policies take, against
/// the exact values of the limits (ε-greedy around the optimal policy for Q-learning, the best
/// ε-soft policy for Sarsa).
Result cliff(const RunOptions& options = {});

/// The registry entry of `cliff`.
ExperimentInfo cliff_info();

}  // namespace mdp::classic
