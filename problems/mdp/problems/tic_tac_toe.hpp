#pragma once
/// @file
/// `tic-tac-toe`: the game of Sutton & Barto (2nd ed.) §1.5 against a fixed opponent, as an
/// exact MDP.
///
/// Rules: X moves first; players alternate marking a free cell of the 3×3 board; three marks in
/// a row, column or diagonal win; a full board without a line is a draw. Cells are numbered 1–9
/// in reading order (1 2 3 / 4 5 6 / 7 8 9), as on a phone keypad's top three rows.
///
/// The MDP: the agent plays `player` (x or o); the opponent's reply is part of the environment.
/// - States: every position where the agent is to move that is reachable when the agent may
///   play anything and the opponent plays any move its policy gives positive probability,
///   named by the board in reading order (`bx_o______`, see `tic_tac_toe_name`), plus three
///   terminal states `win`,
///   `draw` and `loss`.
/// - Actions `c1` … `c9`: mark that cell (only free cells are actions of a state).
/// - Transitions: the agent's mark; if it completes a line → `win` (reward 1); if it fills the
///   board → `draw` (reward `draw`); otherwise the opponent replies with each of its moves'
///   probabilities: a line of its own → `loss` (reward 0), a full board → `draw`, otherwise
///   the position reached.
/// - γ = 1; the start is the empty board (x) or the distribution of the opponent's first move
///   (o). With draw = 0, V(s) is the probability of winning from s.
///
/// Afterstates (S&B's "positions after the agent's move"): every board the agent's move can
/// make, terminal or not, named like the states; the problem gives the map from each row to its
/// afterstate, which `td0-afterstate` learns values of.
///
/// Opponents: `random` — uniform over the free cells; `first-free` — the first free cell in
/// reading order; `minimax` — a perfect player (game-theoretic value: win > draw > loss for it),
/// ties among its best moves broken uniformly; anything else is a policy file (see
/// `read_tic_tac_toe_policy`).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// A board: 'x', 'o' or '.' per cell, in reading order.
using TicTacToeBoard = std::array<char, 9>;

/// The empty board.
TicTacToeBoard tic_tac_toe_empty();
/// The board as 9 characters (`x.o......`).
std::string tic_tac_toe_text(const TicTacToeBoard& b);
/// The board as a state name: `b` and the 9 cells with `_` for a free one (`bx_o______`), an
/// identifier as Cassandra files need.
std::string tic_tac_toe_name(const TicTacToeBoard& b);
/// Parses 9 characters of `x`, `o`, `.` (case-insensitive, `-` or `_` for `.`), or a state name
/// (`b` and 9 such characters); throws `InvalidArgument` otherwise.
TicTacToeBoard tic_tac_toe_parse(std::string_view text);
/// 'x' or 'o' if that player has a line, else 0 (a position of legal play has at most one
/// winner).
char tic_tac_toe_winner(const TicTacToeBoard& b);
/// Whether every cell is marked.
bool tic_tac_toe_full(const TicTacToeBoard& b);
/// Whose turn it is: 'x' when both have as many marks, else 'o'.
char tic_tac_toe_to_move(const TicTacToeBoard& b);
/// The game-theoretic value of a position of legal play with perfect play from here: +1 X
/// wins, 0 draw, −1 O wins (memoised negamax over all 3^9 boards).
int tic_tac_toe_minimax(const TicTacToeBoard& b);

/// A fixed opponent: given a position where it is to move, its moves (cell 0–8) with their
/// probabilities.
class TicTacToeOpponent {
 public:
  /// The opponent named `spec`: `random`, `first-free`, `minimax`, or the path of a policy
  /// file (`read_tic_tac_toe_policy`). Throws `InvalidArgument`/`ParseError`.
  explicit TicTacToeOpponent(const std::string& spec);
  /// The moves in `b` (non-terminal, the opponent to move) with positive probability. Throws
  /// `InvalidArgument` when a policy file has no move for `b`.
  std::vector<std::pair<int, double>> moves(const TicTacToeBoard& b) const;
  /// The name it was made from.
  const std::string& name() const noexcept { return spec_; }

 private:
  std::string spec_;
  enum class Kind { random, first_free, minimax, file } kind_ = Kind::random;
  std::vector<std::pair<std::string, std::vector<std::pair<int, double>>>> table_;  // sorted
};

/// Reads a tic-tac-toe policy file: one position per line, `BOARD MOVE[:WEIGHT] ...` — the
/// board as 9 characters of `x o .`, then one or more cells 1–9, each optionally weighted
/// (weights are normalised; no weight means 1). `#` starts a comment. Throws `ParseError`
/// (file:line) for a malformed line, an occupied or repeated cell, or a board given twice, and
/// `InvalidArgument` when the file cannot be read.
std::vector<std::pair<std::string, std::vector<std::pair<int, double>>>> read_tic_tac_toe_policy(
    const std::string& path);

/// The game's description as the problem builds it.
struct TicTacToeOptions {
  char player = 'x';                ///< the agent's mark, 'x' (moves first) or 'o'
  std::string opponent = "random";  ///< the opponent (see `TicTacToeOpponent`)
  double draw = 0.0;                ///< the reward of a draw, in [0, 1]
};

/// Builds the MDP, with its afterstate map. Throws `InvalidArgument` for a bad option.
Problem tic_tac_toe(const TicTacToeOptions& options);

/// The board of a state of the tic-tac-toe MDP, or nothing for `win`/`draw`/`loss` (and for
/// any state name that is not a board).
std::optional<TicTacToeBoard> tic_tac_toe_state_board(const Mdp& m, StateIndex s);

/// Registers `tic-tac-toe`.
void register_tic_tac_toe();

}  // namespace mdp::problems
