#pragma once
/// @file
/// `gamblers`: the gambler's problem of Sutton & Barto (2nd ed.), Example 4.3, Figure 4.3.
///
/// A gambler with capital s ∈ {1, ..., goal−1} stakes a whole number a ∈ {1, ..., min(s,
/// goal − s)} on a coin flip: heads (probability `p_heads`) wins a, tails loses it. The
/// episode ends at capital 0 (`capital0`) or at the goal (`capital<goal>`); reward +1 on
/// reaching the goal and 0 otherwise, undiscounted, so V*(s) is the probability of reaching
/// the goal. States are named `capital<s>`, actions `stake<a>`.
///
/// The book also lists a stake of 0. mdplab leaves it out: it never changes the state, so it
/// is never better than a real stake (every V*(s) > 0 when p_heads > 0), and under γ = 1 it
/// would make policies that never end yet have a finite value, which breaks the
/// stochastic-shortest-path assumptions the undiscounted solvers rely on. Without it every
/// policy ends with probability 1 (a run of `goal` losses, or wins, ends any episode).
///
/// Many stakes are optimal at once (Figure 4.3 shows one choice among ties); for p_heads < 1/2
/// bold play — stake min(s, goal − s) — is always among them (Dubins & Savage). The start
/// distribution is uniform over the non-terminal capitals (the book has none).

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of the gambler's problem.
struct GamblersParams {
  int goal = 100;        ///< the capital that wins (≥ 2)
  double p_heads = 0.4;  ///< probability that the coin comes up heads
  double gamma = 1.0;    ///< discount
};

/// Builds the gambler's problem. Throws `InvalidArgument` naming the bad parameter.
Mdp gamblers(const GamblersParams& p = {});

/// Registers `gamblers`.
void register_gamblers();

}  // namespace mdp::problems
