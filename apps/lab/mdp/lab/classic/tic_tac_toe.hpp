#pragma once
/// @file
/// `tic-tac-toe`: Sutton & Barto §1.5's learner (TD(0) on afterstates) against fixed opponents
/// and itself, every learned number beside the exact one.

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs the study: td0-afterstate as X against the random and first-free opponents (learning
/// from exploratory moves or not, Exercise 1.4) and in self-play; the exact win probability of
/// each greedy policy against V*, the learned afterstate values against both exact fixed points,
/// and whether the self-play players ever lose to minimax.
Result tic_tac_toe(const RunOptions& options = {});

/// The registry entry of `tic-tac-toe`.
ExperimentInfo tic_tac_toe_info();

}  // namespace mdp::classic
