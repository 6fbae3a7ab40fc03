#pragma once
/// @file
/// The values of the best ε-soft policy: the fixed point that on-policy learners with a fixed
/// ε converge to (Sarsa, S&B §6.4; the tic-tac-toe learner that learns from its exploratory
/// moves, Exercise 1.4).

#include <cstdint>
#include <vector>

#include "mdp/model/mdp.hpp"

namespace mdp {

/// What `epsilon_soft_values` returns.
struct EpsilonSoftValues {
  std::vector<double> value;  ///< V per state (0 in terminal states)
  std::vector<double> q;      ///< Q per row
  std::int64_t sweeps = 0;    ///< Jacobi sweeps performed
  double last_change = 0.0;   ///< max |ΔV| of the last sweep
};

/// Solves V(s) = (1 − ε) max_a Q(s, a) + ε · mean_a Q(s, a), Q(s, a) = Σ_s' P(s'|s,a)[r + γV(s')]
/// — the values of the policy that is ε-greedy with respect to its own values (uniform
/// exploration over all actions, greedy ties valued alike), which is the best ε-soft policy.
/// Jacobi sweeps from V = 0 until the largest change is at most `tolerance`: the operator is a
/// γ-contraction, and on an acyclic model (a board game, γ = 1) the sweeps are exact after as
/// many as its longest path. Throws `SolverError` if `max_sweeps` is reached first and
/// `InvalidArgument` for ε outside [0, 1].
EpsilonSoftValues epsilon_soft_values(const Mdp& m, double epsilon, double tolerance = 1e-13,
                                      std::int64_t max_sweeps = 1000000);

}  // namespace mdp
