#pragma once
/// @file
/// `random-walk`: the random walks of Sutton & Barto (2nd ed.), Example 6.2 (5 states) and
/// Example 7.1 / Figure 7.2 (19 states).
///
/// States in a row between two terminal ends `left` and `right`; each step moves one state
/// left or right with probability 1/2. Episodes start in the centre. The walk is a Markov
/// reward process: to fit an MDP it has a single action, `walk`, so every solver and learner
/// evaluates the one policy there is (TD prediction, as in the book).
///
/// - `states=5` (Example 6.2): states `A` .. `E`; reward +1 on entering `right`, 0 otherwise.
///   True values 1/6, 2/6, ..., 5/6.
/// - `states=19` (Example 7.1): states `s1` .. `s19`; reward −1 on entering `left`, +1 on
///   entering `right`. True values −0.9, −0.8, ..., 0.9.
/// - any other odd or even count n ≥ 1 is allowed (states `s1` .. `sn`, start at the middle,
///   the left one of the two middles for even n); the left reward defaults to −1 for every n
///   but 5 (`left_reward` sets it).
///
/// Undiscounted (γ 1) by default, as in the book.

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of the random walk.
struct RandomWalkParams {
  int states = 5;  ///< number of non-terminal states
  /// Reward on entering the left end: 0 as in Example 6.2. (The registry's default `auto`
  /// picks 0 for 5 states and −1, Example 7.1's, for any other number.)
  double left_reward = 0.0;
  double right_reward = 1.0;  ///< reward on entering the right end
  double gamma = 1.0;         ///< discount
};

/// Builds the random walk and its one-row layout. Throws `InvalidArgument` for states < 1 or
/// γ outside (0, 1].
Problem random_walk(const RandomWalkParams& p = {});

/// Registers `random-walk`.
void register_random_walk();

}  // namespace mdp::problems
