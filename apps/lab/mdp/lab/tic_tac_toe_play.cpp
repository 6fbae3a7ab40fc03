#include "mdp/lab/tic_tac_toe_play.hpp"

#include <fmt/format.h>

#include <cctype>

#include "mdp/lab/afterstate_file.hpp"
#include "mdp/lab/game_render.hpp"
#include "mdp/model/error.hpp"

namespace mdp::lab {

using problems::TicTacToeBoard;

TicTacToeMatch::TicTacToeMatch(const PlayOptions& o)
    : options_(o),
      computer_(o.human == 'x' ? 'o' : 'x'),
      kind_(Kind::optimal),
      board_(problems::tic_tac_toe_empty()),
      rng_(o.seed, 0) {
  if (o.human != 'x' && o.human != 'o') throw InvalidArgument("play: --as is x or o");
  if (o.against == "optimal")
    kind_ = Kind::optimal;
  else if (o.against == "random")
    kind_ = Kind::random;
  else if (o.against.rfind("learned:", 0) == 0) {
    kind_ = Kind::learned;
    values_ = read_afterstate_values(o.against.substr(8));
    // The values must be of the computer's afterstates: boards after its move.
    const TicTacToeBoard b = problems::tic_tac_toe_parse(values_.begin()->first);
    const char mover = problems::tic_tac_toe_to_move(b) == 'x' ? 'o' : 'x';
    if (mover != computer_)
      throw InvalidArgument(fmt::format(
          "play: '{}' holds values of {}'s moves, but the computer plays {} (use --as {})",
          o.against.substr(8), mover, computer_, mover == 'x' ? 'o' : 'x'));
  } else
    throw InvalidArgument("play: --against is optimal, random or learned:FILE, got '" + o.against +
                          "'");
}

bool TicTacToeMatch::over() const noexcept {
  return problems::tic_tac_toe_winner(board_) || problems::tic_tac_toe_full(board_);
}

char TicTacToeMatch::result() const noexcept {
  if (const char w = problems::tic_tac_toe_winner(board_)) return w;
  return problems::tic_tac_toe_full(board_) ? 'd' : 0;
}

int TicTacToeMatch::computer_move() {
  std::vector<int> free;
  for (int c = 0; c < 9; ++c)
    if (board_[static_cast<std::size_t>(c)] == '.') free.push_back(c);
  std::vector<std::pair<int, double>> moves;
  if (kind_ == Kind::random) {
    for (int c : free) moves.emplace_back(c, 1.0);
  } else if (kind_ == Kind::optimal) {
    moves = problems::TicTacToeOpponent("minimax").moves(board_);
  } else {
    // Greedy in the learned values; an afterstate the learner never valued counts as 0.
    double best = -1e300;
    for (int c : free) {
      TicTacToeBoard after = board_;
      after[static_cast<std::size_t>(c)] = computer_;
      const auto it = values_.find(problems::tic_tac_toe_name(after));
      const double v = it == values_.end() ? 0.0 : it->second;
      if (v > best) best = v, moves.clear();
      if (v == best) moves.emplace_back(c, 1.0);
    }
  }
  return moves[static_cast<std::size_t>(rng_.below(moves.size()))].first;
}

std::string TicTacToeMatch::show() const {
  return "\n" + render_board_numbered(board_) + "\n";
}

std::string TicTacToeMatch::outcome_text() const {
  const char r = result();
  if (r == 'd') return "A draw.\n";
  return r == options_.human ? "You win!\n" : "The computer wins.\n";
}

std::string TicTacToeMatch::begin() {
  std::string out = fmt::format(
      "Tic-tac-toe: you are {}, the computer ({}) is {}. X moves first.\n"
      "Type the number of a free cell (1-9, in reading order); Ctrl-D quits.\n",
      static_cast<char>(std::toupper(options_.human)), options_.against,
      static_cast<char>(std::toupper(computer_)));
  if (computer_ == 'x') {
    const int c = computer_move();
    board_[static_cast<std::size_t>(c)] = computer_;
    out += fmt::format("The computer plays {}.\n", c + 1);
  }
  return out + show();
}

std::string TicTacToeMatch::prompt() const {
  return "Your move (1-9): ";
}

std::string TicTacToeMatch::input(std::string_view line) {
  if (over()) return outcome_text();
  std::string t(line);
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.erase(0, 1);
  if (t.size() != 1 || t[0] < '1' || t[0] > '9')
    return fmt::format("'{}' is not a cell: type a number from 1 to 9.\n", t);
  const int c = t[0] - '1';
  if (board_[static_cast<std::size_t>(c)] != '.')
    return fmt::format("Cell {} is taken: choose a free one.\n", c + 1);
  board_[static_cast<std::size_t>(c)] = options_.human;
  std::string out;
  if (!over()) {
    const int r = computer_move();
    board_[static_cast<std::size_t>(r)] = computer_;
    out += fmt::format("The computer plays {}.\n", r + 1);
  }
  out += show();
  if (over()) out += outcome_text();
  return out;
}

}  // namespace mdp::lab
