#pragma once
/// @file
/// `mountain-car`: semi-gradient Sarsa with tile coding on mountain car (Sutton & Barto 2nd
/// ed., Example 10.1, Figures 10.1–10.3), and the learners' greedy policies against the
/// exact-grid reference (problems/mountain_car_grid.hpp).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figure 10.2: episodic semi-gradient Sarsa, 8 tilings of 8×8 tiles, ε = 0, w = 0, for
/// 500 episodes with α ∈ {0.1/8, 0.2/8, 0.5/8}: steps per episode averaged over the runs, beside
/// readings of the book's curves, and Figure 10.3's 8-step Sarsa (α = 0.3/8); then every run's
/// final greedy policy flown from the start distribution against the greedy policy of a
/// 200×200 grid model solved exactly.
Result mountain_car(const RunOptions& options = {});

/// The registry entry of `mountain-car`.
ExperimentInfo mountain_car_info();

}  // namespace mdp::classic
