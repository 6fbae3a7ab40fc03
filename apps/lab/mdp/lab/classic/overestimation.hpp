#pragma once
/// @file
/// `overestimation`: DQN against Double DQN (van Hasselt, Guez & Silver 2016), measured two
/// ways — on the maximisation-bias MDP (Sutton & Barto, Example 6.7) against its exact Q*, and
/// on Gymnasium's cart-pole as Q(s₀, greedy) minus the Monte Carlo return of the greedy policy.
/// Run i of both methods draws from the same `Rng(seed, i)` streams (same initial weights, same
/// start states), so the comparison is paired.

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs the experiment: `options.runs` paired runs of each method on each task (default 20 on
/// max-bias; the cart-pole part uses at most 10 of them, 50,000 steps each).
Result overestimation(const RunOptions& options = {});

/// The registry entry of `overestimation`.
ExperimentInfo overestimation_info();

}  // namespace mdp::classic
