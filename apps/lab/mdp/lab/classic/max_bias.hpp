#pragma once
/// @file
/// `max-bias`: Q-learning against Double Q-learning on the maximisation-bias MDP (Sutton &
/// Barto 2nd ed., Example 6.7, Figure 6.5).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 6.5: Q-learning and Double Q-learning, ε-greedy ε = 0.1, α = 0.1, Q = 0, for
/// 300 episodes from A; the fraction of runs that go left from A in each episode (10 000 runs
/// by default, the book's count), against the 5% of the optimal ε-greedy policy.
Result max_bias(const RunOptions& options = {});

/// The registry entry of `max-bias`.
ExperimentInfo max_bias_info();

}  // namespace mdp::classic
