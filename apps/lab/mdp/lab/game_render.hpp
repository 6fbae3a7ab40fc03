#pragma once
/// @file
/// Tic-tac-toe boards as text: a position with its cell numbers or with the value of each
/// move, and the solution of a tic-tac-toe MDP as the boards met along optimal play.

#include <array>
#include <string>
#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/problems/tic_tac_toe.hpp"

namespace mdp::lab {

/// A 3×3 board: marked cells show X or O, each free cell shows `free_text[cell]` (e.g. its
/// number, or the value of playing there), centred in a cell 7 characters wide.
std::string render_board(const problems::TicTacToeBoard& b,
                         const std::array<std::string, 9>& free_text);

/// A board with its free cells numbered 1–9 (what `mdplab play` shows).
std::string render_board_numbered(const problems::TicTacToeBoard& b);

/// Whether `m` is a tic-tac-toe MDP (its states are boards).
bool is_tic_tac_toe(const Mdp& m);

/// The positions met with positive probability when the agent plays the first optimal move of
/// `optimal` (against the model's opponent), breadth first, at most `max_boards` of them: each
/// board with Q(s, a) in every free cell, `*` marking the moves in `optimal[s]`, and V(s) and
/// the probability of reaching it. `value` is V (V* for a solution).
std::string render_tic_tac_toe_values(const Mdp& m, const std::vector<double>& value,
                                      const std::vector<std::vector<RowIndex>>& optimal,
                                      int max_boards = 8);

}  // namespace mdp::lab
