#pragma once
/// @file
/// A game of tic-tac-toe between a person and the computer, as text in and text out: the CLI
/// (`mdplab play tic-tac-toe`) feeds it the lines typed and prints what it returns, so the same
/// game runs in a test from a script.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "mdp/problems/tic_tac_toe.hpp"
#include "mdp/util/random.hpp"

namespace mdp::lab {

/// Who the computer is.
struct PlayOptions {
  char human = 'x';                 ///< the person's mark ('x' moves first)
  std::string against = "optimal";  ///< `optimal` (perfect play), `random`, `learned:FILE`
  std::uint64_t seed = 0;           ///< the computer's random choices (ties, random moves)
};

/// One game. Build it, print `begin()`, then while not `over()` print `prompt()`, read a line
/// and print `input(line)`.
class TicTacToeMatch {
 public:
  /// A game; throws `InvalidArgument` for a bad option and `ParseError` for a bad values file.
  explicit TicTacToeMatch(const PlayOptions& options);
  /// The introduction and the board (after the computer's first move when it plays X).
  std::string begin();
  /// Whether the game is over.
  bool over() const noexcept;
  /// What to ask for next ("Your move (1-9): ").
  std::string prompt() const;
  /// Handles a typed line: a free cell's number is played and the computer answers; anything
  /// else is explained and asked again. Returns the text to show (the board, the result).
  std::string input(std::string_view line);
  /// The result once over: 'x' or 'o' won, 'd' a draw, 0 while playing.
  char result() const noexcept;
  /// The board.
  const problems::TicTacToeBoard& board() const noexcept { return board_; }

 private:
  int computer_move();
  std::string show() const;
  std::string outcome_text() const;
  PlayOptions options_;
  char computer_;
  enum class Kind { optimal, random, learned } kind_;
  std::map<std::string, double> values_;  // learned: afterstate -> value
  problems::TicTacToeBoard board_;
  Rng rng_;
};

}  // namespace mdp::lab
