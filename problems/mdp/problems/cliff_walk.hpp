#pragma once
/// @file
/// `cliff-walk`: the cliff-walking gridworld of Sutton & Barto (2nd ed.), Example 6.6.
///
/// A 4×12 grid, start S at the bottom left, goal G at the bottom right, and the cliff along
/// the bottom row between them. Every move costs −1 (including the move into G); stepping
/// into the cliff gives −100 and sends the agent back to S (the cliff cells are not states).
/// Moves off the grid leave the agent in place (−1). Episodic, undiscounted (γ 1): the optimal
/// path runs along the edge of the cliff in 13 moves (return −13), the path SARSA learns in
/// Figure 6.3 keeps farther away.
///
/// Built with the gridworld engine (problems/gridworld.hpp) from the map
///
///     ............
///     ............
///     ............
///     SCCCCCCCCCCG
///
/// so states are named `r<row>c<col>` and actions are left, down, right, up.

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of the cliff walk.
struct CliffWalkParams {
  double gamma = 1.0;     ///< discount (the book's task is undiscounted)
  double cliff = -100.0;  ///< reward for stepping into the cliff
};

/// Builds the cliff walk and its layout. Throws `InvalidArgument` for γ outside (0, 1].
Problem cliff_walk(const CliffWalkParams& p = {});

/// Registers `cliff-walk`.
void register_cliff_walk();

}  // namespace mdp::problems
