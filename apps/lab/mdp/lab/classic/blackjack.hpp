#pragma once
/// @file
/// `blackjack`: Monte Carlo ES on blackjack against the exact optimum (Sutton & Barto 2nd ed.,
/// Example 5.3, Figure 5.2).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 5.2: Monte Carlo with exploring starts (every state–action pair equally likely
/// to start an episode, then greedy; first-visit sample averages) on the exact blackjack MDP,
/// against its exact optimum from the solver suite — the book's π* itself, transcribed from
/// the figure, is checked against that optimum too. Reports the agreement of each run's greedy
/// policy with π* on the 200 decision states, whether each disagreement is a statistical near
/// tie, and the error of the learned V = max_a Q against V*.
Result blackjack(const RunOptions& options = {});

/// The registry entry of `blackjack`.
ExperimentInfo blackjack_info();

}  // namespace mdp::classic
