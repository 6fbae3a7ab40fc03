#pragma once
/// @file
/// `cartpole-dqn`: DQN and Double DQN (the `standard` preset) on Gymnasium's CartPole-v1 with
/// its continuous observation: the greedy policy's mean return over 100 evaluation episodes
/// every 5,000 of 50,000 environment steps, and at the end each method's over-estimation
/// Q(s₀, greedy) − the Monte Carlo return of the greedy policy, in paired runs.

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs the experiment with `options.runs` paired runs (10 by default).
Result cartpole_dqn(const RunOptions& options = {});

/// The registry entry of `cartpole-dqn`.
ExperimentInfo cartpole_dqn_info();

/// Runs the cart-pole report's Algorithm 1 (`dqn` with the `report` preset: replay 100,000, a
/// minibatch of 64 drawn and 5 gradient steps of batch 32 per step, target copied every 50
/// episodes, ε = 0.1) for 250 episodes, `options.runs` runs (3 by default): episode lengths and
/// the greedy policy's mean return over 100 episodes at the end.
Result cartpole_dqn_report(const RunOptions& options = {});

/// The registry entry of `cartpole-dqn-report`.
ExperimentInfo cartpole_dqn_report_info();

}  // namespace mdp::classic
