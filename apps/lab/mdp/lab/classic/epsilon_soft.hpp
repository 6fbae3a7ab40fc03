#pragma once
/// @file
/// Exact references for ε-greedy learners: the value of an ε-greedy policy, the best ε-soft
/// policy (S&B §5.4's environment with ε-softness "moved inside"), and expected step counts.

#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/model/policy.hpp"

namespace mdp::classic {

/// The ε-greedy policy around `greedy_rows` (for each state, the rows it treats as greedy):
/// ε/|A(s)| on every row of s, plus (1 − ε)/|greedy_rows[s]| on each greedy row — the
/// behaviour of an ε-greedy learner whose greedy actions are those rows, ties broken uniformly.
StochasticPolicy epsilon_greedy_policy(const Mdp& m,
                                       const std::vector<std::vector<RowIndex>>& greedy_rows,
                                       double epsilon);

/// The model in which choosing action a in s means acting ε-greedily with a as the greedy
/// action: P_ε(·|s,a) = (1 − ε) P(·|s,a) + ε/|A(s)| Σ_b P(·|s,b), with the expected rewards
/// mixed alike. Its optimal policies are the best ε-greedy policies and its optimal value is
/// v*_ε, the best value an ε-soft policy of that form reaches (Sutton & Barto 2nd ed. §5.4: the
/// environment with the ε-soft requirement "moved inside"). This is where on-policy Sarsa with
/// a constant ε converges to (as α → 0).
Mdp epsilon_soft_mdp(const Mdp& m, double epsilon);

/// A copy of `m` with every reward −1 and γ = 1: a policy's value is minus its expected number
/// of steps to termination.
Mdp step_count_mdp(const Mdp& m);

}  // namespace mdp::classic
