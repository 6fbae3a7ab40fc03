#pragma once
/// @file
/// `cartpole`: the pendulum part's cart-pole study (problems/cartpole_experiment.hpp) as a
/// named experiment, so that it is listed, run and reported like the book's.

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs `mdp::lab::run_cartpole_experiment` with its default settings (6 bins, 1000
/// episodes of at most 200 steps, α 0.1, γ 0.99; constant ε = 0.1 vs GLIE ε_k = 100/(100+k),
/// from Q0 = 0 and from the optimistic Q0 = 1/(1−γ)), `options.runs` runs per configuration
/// (20 by default), and reports it against Gymnasium's CartPole-v0 threshold of 195. Not a
/// figure of the book: its rows carry no verdict. `mdplab experiment cartpole` has further
/// options of its own.
Result cartpole(const RunOptions& options = {});

/// The registry entry of `cartpole`.
ExperimentInfo cartpole_info();

}  // namespace mdp::classic
