#pragma once
/// @file
/// `td-vs-mc`: TD(0) against constant-α Monte Carlo on the 5-state random walk (Sutton & Barto
/// 2nd ed., Example 6.2 and its two graphs).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Example 6.2: TD(0) with α ∈ {0.05, 0.1, 0.15} and constant-α (every-visit) MC with
/// α ∈ {0.01, 0.02, 0.03, 0.04}, values initialised to 0.5, 100 episodes per run, 100 runs by
/// default; the RMS error over the five states after every episode (right graph) and the
/// estimates of one TD(0) α = 0.1 run after 0, 1, 10 and 100 episodes (left graph).
Result td_vs_mc(const RunOptions& options = {});

/// The registry entry of `td-vs-mc`.
ExperimentInfo td_vs_mc_info();

}  // namespace mdp::classic
