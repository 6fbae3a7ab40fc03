#include "mdp/problems/tic_tac_toe.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

namespace {

constexpr int kTttLines[8][3] = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {0, 3, 6},
                                 {1, 4, 7}, {2, 5, 8}, {0, 4, 8}, {2, 4, 6}};

int ttt_code(const TicTacToeBoard& b) {
  int c = 0;
  for (char x : b) c = c * 3 + (x == 'x' ? 1 : x == 'o' ? 2 : 0);
  return c;
}

char ttt_other(char p) {
  return p == 'x' ? 'o' : 'x';
}

// Negamax from the point of view of X: +1 X wins, 0 draw, -1 O wins; memo over 3^9 codes.
int ttt_solve(TicTacToeBoard& b, std::vector<signed char>& memo) {
  const int code = ttt_code(b);
  if (memo[static_cast<std::size_t>(code)] != 2) return memo[static_cast<std::size_t>(code)];
  int v = 0;
  if (const char w = tic_tac_toe_winner(b))
    v = w == 'x' ? 1 : -1;
  else if (tic_tac_toe_full(b))
    v = 0;
  else {
    const char p = tic_tac_toe_to_move(b);
    int best = p == 'x' ? -2 : 2;
    for (int c = 0; c < 9; ++c)
      if (b[static_cast<std::size_t>(c)] == '.') {
        b[static_cast<std::size_t>(c)] = p;
        const int r = ttt_solve(b, memo);
        b[static_cast<std::size_t>(c)] = '.';
        best = p == 'x' ? std::max(best, r) : std::min(best, r);
      }
    v = best;
  }
  memo[static_cast<std::size_t>(code)] = static_cast<signed char>(v);
  return v;
}

const std::vector<signed char>& ttt_memo() {
  static const std::vector<signed char> memo = [] {
    std::vector<signed char> m(19683, 2);
    TicTacToeBoard b = tic_tac_toe_empty();
    ttt_solve(b, m);
    return m;
  }();
  return memo;
}

std::string ttt_trim(std::string s) {
  const auto hash = s.find('#');
  if (hash != std::string::npos) s.erase(hash);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

}  // namespace

TicTacToeBoard tic_tac_toe_empty() {
  TicTacToeBoard b;
  b.fill('.');
  return b;
}

std::string tic_tac_toe_text(const TicTacToeBoard& b) {
  return std::string(b.begin(), b.end());
}

std::string tic_tac_toe_name(const TicTacToeBoard& b) {
  std::string s = "b";
  for (char c : b) s += c == '.' ? '_' : c;
  return s;
}

TicTacToeBoard tic_tac_toe_parse(std::string_view text) {
  if (text.size() == 10 && text[0] == 'b') text.remove_prefix(1);
  if (text.size() != 9)
    throw InvalidArgument("tic-tac-toe: a board is 9 characters of x, o and ., got '" +
                          std::string(text) + "'");
  TicTacToeBoard b;
  for (std::size_t i = 0; i < 9; ++i) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
    if (c == 'x' || c == 'o')
      b[i] = c;
    else if (c == '.' || c == '-' || c == '_')
      b[i] = '.';
    else
      throw InvalidArgument("tic-tac-toe: a board is 9 characters of x, o and ., got '" +
                            std::string(text) + "'");
  }
  return b;
}

char tic_tac_toe_winner(const TicTacToeBoard& b) {
  for (const auto& l : kTttLines) {
    const char c = b[static_cast<std::size_t>(l[0])];
    if (c != '.' && c == b[static_cast<std::size_t>(l[1])] &&
        c == b[static_cast<std::size_t>(l[2])])
      return c;
  }
  return 0;
}

bool tic_tac_toe_full(const TicTacToeBoard& b) {
  return std::none_of(b.begin(), b.end(), [](char c) { return c == '.'; });
}

char tic_tac_toe_to_move(const TicTacToeBoard& b) {
  const auto nx = std::count(b.begin(), b.end(), 'x');
  const auto no = std::count(b.begin(), b.end(), 'o');
  return nx == no ? 'x' : 'o';
}

int tic_tac_toe_minimax(const TicTacToeBoard& b) {
  return ttt_memo()[static_cast<std::size_t>(ttt_code(b))];
}

std::vector<std::pair<std::string, std::vector<std::pair<int, double>>>> read_tic_tac_toe_policy(
    const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InvalidArgument("tic-tac-toe: cannot read the opponent's policy file '" + path + "'");
  std::map<std::string, std::vector<std::pair<int, double>>> table;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = ttt_trim(line);
    if (t.empty()) continue;
    std::istringstream words(t);
    std::string board_text, move;
    words >> board_text;
    TicTacToeBoard b;
    try {
      b = tic_tac_toe_parse(board_text);
    } catch (const InvalidArgument&) {
      throw ParseError(path, number,
                       "expected a board of 9 characters x, o, ., got '" + board_text + "'");
    }
    if (tic_tac_toe_winner(b) || tic_tac_toe_full(b))
      throw ParseError(path, number, "board " + board_text + " is over: nobody moves there");
    std::vector<std::pair<int, double>> moves;
    double total = 0.0;
    while (words >> move) {
      const auto colon = move.find(':');
      const std::string cell = move.substr(0, colon);
      double weight = 1.0;
      if (cell.size() != 1 || cell[0] < '1' || cell[0] > '9')
        throw ParseError(path, number, "expected a cell 1-9, got '" + move + "'");
      if (colon != std::string::npos) {
        try {
          std::size_t used = 0;
          weight = std::stod(move.substr(colon + 1), &used);
          if (used != move.size() - colon - 1) throw std::invalid_argument("trailing");
        } catch (const std::exception&) {
          throw ParseError(path, number, "expected a weight after ':' in '" + move + "'");
        }
        if (!(weight > 0.0) || !std::isfinite(weight))
          throw ParseError(path, number, "a weight must be positive, got '" + move + "'");
      }
      const int c = cell[0] - '1';
      if (b[static_cast<std::size_t>(c)] != '.')
        throw ParseError(path, number, "cell " + cell + " of " + board_text + " is taken");
      for (const auto& [other, w] : moves)
        if (other == c) throw ParseError(path, number, "cell " + cell + " is given twice");
      moves.emplace_back(c, weight);
      total += weight;
    }
    if (moves.empty()) throw ParseError(path, number, "board " + board_text + " has no move");
    for (auto& [c, w] : moves) w /= total;
    if (!table.emplace(tic_tac_toe_text(b), std::move(moves)).second)
      throw ParseError(path, number, "board " + board_text + " is given twice");
  }
  return {table.begin(), table.end()};
}

TicTacToeOpponent::TicTacToeOpponent(const std::string& spec) : spec_(spec) {
  if (spec == "random")
    kind_ = Kind::random;
  else if (spec == "first-free")
    kind_ = Kind::first_free;
  else if (spec == "minimax")
    kind_ = Kind::minimax;
  else if (spec.empty())
    throw InvalidArgument("tic-tac-toe: the opponent is random, first-free, minimax or a file");
  else {
    kind_ = Kind::file;
    table_ = read_tic_tac_toe_policy(spec);
  }
}

std::vector<std::pair<int, double>> TicTacToeOpponent::moves(const TicTacToeBoard& b) const {
  std::vector<int> free;
  for (int c = 0; c < 9; ++c)
    if (b[static_cast<std::size_t>(c)] == '.') free.push_back(c);
  std::vector<std::pair<int, double>> out;
  switch (kind_) {
    case Kind::random:
      for (int c : free) out.emplace_back(c, 1.0 / static_cast<double>(free.size()));
      break;
    case Kind::first_free:
      out.emplace_back(free.front(), 1.0);
      break;
    case Kind::minimax: {
      const char p = tic_tac_toe_to_move(b);
      const int sign = p == 'x' ? 1 : -1;
      int best = -2;
      std::vector<int> best_moves;
      for (int c : free) {
        TicTacToeBoard n = b;
        n[static_cast<std::size_t>(c)] = p;
        const int v = sign * tic_tac_toe_minimax(n);
        if (v > best) best = v, best_moves.clear();
        if (v == best) best_moves.push_back(c);
      }
      for (int c : best_moves) out.emplace_back(c, 1.0 / static_cast<double>(best_moves.size()));
      break;
    }
    case Kind::file: {
      const std::string key = tic_tac_toe_text(b);
      const auto it =
          std::lower_bound(table_.begin(), table_.end(), key,
                           [](const auto& e, const std::string& k) { return e.first < k; });
      if (it == table_.end() || it->first != key)
        throw InvalidArgument("tic-tac-toe: the opponent's policy file '" + spec_ +
                              "' has no move for board " + key + ", which the game reaches");
      out = it->second;
      break;
    }
  }
  return out;
}

Problem tic_tac_toe(const TicTacToeOptions& o) {
  if (o.player != 'x' && o.player != 'o')
    throw InvalidArgument("tic-tac-toe: player must be x or o");
  if (!(o.draw >= 0.0 && o.draw <= 1.0))
    throw InvalidArgument("tic-tac-toe: draw must be in [0, 1], got " + to_text(o.draw));
  const TicTacToeOpponent opponent(o.opponent);
  const char me = o.player, them = ttt_other(o.player);

  MdpBuilder b;
  const StateIndex win = b.add_state("win"), draw = b.add_state("draw"), loss = b.add_state("loss");
  b.set_terminal(win);
  b.set_terminal(draw);
  b.set_terminal(loss);
  for (int c = 1; c <= 9; ++c) b.add_action("c" + std::to_string(c));

  std::unordered_map<int, StateIndex> index;  // board code -> state
  std::deque<TicTacToeBoard> queue;
  auto state_of = [&](const TicTacToeBoard& board) {
    const auto [it, fresh] = index.emplace(ttt_code(board), 0);
    if (fresh) {
      it->second = b.add_state(tic_tac_toe_name(board));
      queue.push_back(board);
    }
    return it->second;
  };
  // Where the opponent's reply to `after` leads, with its probability and reward.
  struct Outcome {
    StateIndex next;
    double p;
    double r;
  };
  auto replies = [&](const TicTacToeBoard& after) {
    std::vector<Outcome> out;
    for (const auto& [c, p] : opponent.moves(after)) {
      TicTacToeBoard n = after;
      n[static_cast<std::size_t>(c)] = them;
      if (tic_tac_toe_winner(n))
        out.push_back({loss, p, 0.0});
      else if (tic_tac_toe_full(n))
        out.push_back({draw, p, o.draw});
      else
        out.push_back({state_of(n), p, 0.0});
    }
    return out;
  };

  std::vector<double> start_weights;  // by state index, grown as states are added
  std::vector<std::pair<StateIndex, double>> start;
  if (me == 'x')
    start.emplace_back(state_of(tic_tac_toe_empty()), 1.0);
  else
    for (const Outcome& r : replies(tic_tac_toe_empty())) start.emplace_back(r.next, r.p);

  auto map = std::make_shared<AfterstateMap>();
  std::unordered_map<int, std::int64_t> after_index;
  // Rows are built in the order (state, free cell) — the builder's row order — so the map's
  // entries are appended in the same order as the model's rows.
  std::vector<std::pair<StateIndex, std::int64_t>> row_after;  // (state, afterstate) per row
  while (!queue.empty()) {
    const TicTacToeBoard board = queue.front();
    queue.pop_front();
    const StateIndex s = index.at(ttt_code(board));
    for (int c = 0; c < 9; ++c) {
      if (board[static_cast<std::size_t>(c)] != '.') continue;
      const auto a = static_cast<ActionIndex>(c);
      TicTacToeBoard after = board;
      after[static_cast<std::size_t>(c)] = me;
      const auto [it, fresh] =
          after_index.emplace(ttt_code(after), static_cast<std::int64_t>(map->names.size()));
      if (fresh) map->names.push_back(tic_tac_toe_name(after));
      row_after.emplace_back(s, it->second);
      if (tic_tac_toe_winner(after))
        b.add_transition(s, a, win, 1.0, 1.0);
      else if (tic_tac_toe_full(after))
        b.add_transition(s, a, draw, 1.0, o.draw);
      else
        for (const Outcome& r : replies(after)) b.add_transition(s, a, r.next, r.p, r.r);
    }
  }
  std::vector<double> start_distribution(static_cast<std::size_t>(b.num_states()), 0.0);
  for (const auto& [s, p] : start) start_distribution[static_cast<std::size_t>(s)] += p;
  b.set_start(std::move(start_distribution));
  b.set_discount(1.0);
  b.set_name("tic-tac-toe (" + std::string(1, me) + " against " + opponent.name() + ")");
  // The model's rows are sorted by state, then action (cell): the order rows were added in
  // within a state, but states were processed in index order too, so row_after already is in
  // row order; it is checked below rather than assumed.
  Mdp m = b.build();
  map->row_afterstate.resize(static_cast<std::size_t>(m.num_rows()));
  if (row_after.size() != static_cast<std::size_t>(m.num_rows()))
    throw ModelError("tic-tac-toe: afterstate map and model disagree on the number of rows");
  std::stable_sort(row_after.begin(), row_after.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t k = 0; k < row_after.size(); ++k) {
    if (m.row_state(static_cast<RowIndex>(k)) != row_after[k].first)
      throw ModelError("tic-tac-toe: afterstate map out of step with the model's rows");
    map->row_afterstate[k] = row_after[k].second;
  }
  Problem p{std::move(m), std::nullopt};
  p.afterstates = std::move(map);
  return p;
}

std::optional<TicTacToeBoard> tic_tac_toe_state_board(const Mdp& m, StateIndex s) {
  const std::string& name = m.state_name(s);
  if (name.size() != 10 || name[0] != 'b') return std::nullopt;
  try {
    return tic_tac_toe_parse(name);
  } catch (const InvalidArgument&) {
    return std::nullopt;
  }
}

void register_tic_tac_toe() {
  register_problem(
      {"tic-tac-toe",
       "Sutton & Barto §1.5: tic-tac-toe against a fixed opponent; V is the probability of "
       "winning (draw=0)",
       {choice_parameter("player", "x", "the agent's mark: x (moves first) or o", {"x", "o"}),
        {"opponent", "random",
         "random (uniform), first-free (first free cell), minimax (perfect, ties uniform) or a "
         "policy file (lines: BOARD CELL[:WEIGHT] ...)"},
        real_parameter("draw", "0", "the reward of a draw (0: V is the win probability)", 0.0,
                       1.0)}},
      [](const Parameters& q) {
        TicTacToeOptions o;
        o.player = q.text("player")[0];
        o.opponent = q.text("opponent");
        o.draw = q.real("draw");
        return tic_tac_toe(o);
      });
}

}  // namespace mdp::problems
