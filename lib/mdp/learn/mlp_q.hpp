#pragma once
/// @file
/// `mlp-q`: online Q-learning with a multi-layer perceptron as the Q-function — the lecture
/// notes' first approach to generalisation (and Sutton & Barto §10.1's semi-gradient update,
/// eq. 10.2, with Q-learning's target): after every step, one back-propagation step on
///     (R + γ max_a' q̂(S', a'; w) − q̂(S, A; w))²,
/// the target taken as a constant (a semi-gradient). No replay memory and no target network:
/// it is `Dqn` with a memory of one transition, a batch of one and the target network copied
/// after every update, so the two share one implementation and one set of tests.

#include "mdp/learn/dqn.hpp"

namespace mdp {

/// The declared parameters of `mlp-q`.
const std::vector<ParameterSpec>& mlp_q_parameters();
/// The `Dqn` settings that make online MLP Q-learning from checked `mlp-q` parameters.
DqnSettings mlp_q_settings(const ParameterSet& parameters);
/// The catalogue entry of `mlp-q`.
VectorAlgorithmInfo mlp_q_algorithm();

}  // namespace mdp
