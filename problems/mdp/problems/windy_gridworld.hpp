#pragma once
/// @file
/// `windy-gridworld`: Sutton & Barto (2nd ed.), Example 6.5, with Exercises 6.9 and 6.10.
///
/// A 7×10 grid with start S at row 3 column 0 and goal G at row 3 column 7 (0-based, row 0
/// at the top). A crosswind blows upward through the middle: the wind strength of each column
/// is 0 0 0 1 1 1 2 2 1 0, and a move from a cell is shifted up by the strength of that
/// cell's column. The result is clipped to the grid (as in the book's figure and the
/// reference implementations). Reward −1 per move until G is reached (terminal); γ 1. The
/// shortest path takes 15 moves.
///
/// - `king=true` (Exercise 6.9): eight actions, the four diagonal king's moves added
///   (`up-left`, `up-right`, `down-left`, `down-right`); the shortest path takes 7 moves.
/// - `stay=true`: a ninth action `stay` that moves only with the wind (Exercise 6.9's
///   "ninth action"; allowed with or without `king`).
/// - `stochastic=true` (Exercise 6.10): in a column with wind, the shift is the column's
///   strength, one more, or one less, each with probability 1/3; calm columns stay calm.
///
/// States are named `r<row>c<col>`; actions `left`, `down`, `right`, `up` (then the
/// diagonals, then `stay`).

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of the windy gridworld.
struct WindyGridworldParams {
  bool king = false;        ///< add the four diagonal moves (Exercise 6.9)
  bool stay = false;        ///< add the `stay` action (Exercise 6.9)
  bool stochastic = false;  ///< wind varies by ±1 with probability 1/3 each (Exercise 6.10)
  double gamma = 1.0;       ///< discount
};

/// The wind strength of each of the ten columns (Example 6.5).
inline constexpr int kWindyWind[10] = {0, 0, 0, 1, 1, 1, 2, 2, 1, 0};

/// Builds the windy gridworld and its layout. Throws `InvalidArgument` for γ outside (0, 1].
Problem windy_gridworld(const WindyGridworldParams& p = {});

/// Registers `windy-gridworld`.
void register_windy_gridworld();

}  // namespace mdp::problems
