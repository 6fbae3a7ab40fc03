// Tic-tac-toe (S&B §1.5): the game's facts from an enumeration written here (its own board
// type, win test and recursion, sharing no code with the problem), and the exact values of the
// problem's MDP — from every solver — against an expectimax recursion written here too.

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mdp/model/error.hpp"
#include "mdp/model/policy.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/problems/tic_tac_toe.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/solver.hpp"

using namespace mdp;

namespace {

// The test's own board: a string of 9 characters ' ', 'X', 'O' (not the problem's x/o/.).
using TBoard = std::string;

char t_winner(const TBoard& b) {
  static const int lines[8][3] = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {0, 3, 6},
                                  {1, 4, 7}, {2, 5, 8}, {0, 4, 8}, {2, 4, 6}};
  for (const auto& l : lines)
    if (b[l[0]] != ' ' && b[l[0]] == b[l[1]] && b[l[1]] == b[l[2]]) return b[l[0]];
  return 0;
}
bool t_over(const TBoard& b) {
  return t_winner(b) || b.find(' ') == std::string::npos;
}
char t_turn(const TBoard& b) {
  return std::count(b.begin(), b.end(), 'X') == std::count(b.begin(), b.end(), 'O') ? 'X' : 'O';
}
std::string t_to_problem(const TBoard& b) {
  std::string s = b;
  for (char& c : s) c = c == 'X' ? 'x' : c == 'O' ? 'o' : '.';
  return s;
}
// The problem's state name of a board: "b" and the cells with '_' for free.
std::string t_state_name(const TBoard& b) {
  std::string s = "b" + b;
  for (char& c : s) c = c == 'X' ? 'x' : c == 'O' ? 'o' : c == ' ' ? '_' : c;
  return s;
}
// The test's board of a state name.
TBoard t_from_name(const std::string& name) {
  TBoard b = name.substr(1);
  for (char& c : b) c = c == 'x' ? 'X' : c == 'o' ? 'O' : ' ';
  return b;
}

struct Facts {
  std::set<TBoard> positions;
  std::map<char, int> terminal;  // 'X', 'O', 'D'
  long long games = 0;
  std::map<char, long long> game_outcomes;
};

void t_walk(TBoard& b, Facts& f, bool count_position) {
  if (count_position && f.positions.insert(b).second && t_over(b))
    ++f.terminal[t_winner(b) ? t_winner(b) : 'D'];
  if (t_over(b)) {
    ++f.games;
    ++f.game_outcomes[t_winner(b) ? t_winner(b) : 'D'];
    return;
  }
  const char p = t_turn(b);
  for (int c = 0; c < 9; ++c)
    if (b[c] == ' ') {
      b[c] = p;
      t_walk(b, f, count_position);
      b[c] = ' ';
    }
}

const Facts& facts() {
  static const Facts f = [] {
    Facts x;
    TBoard b(9, ' ');
    t_walk(b, x, true);
    return x;
  }();
  return f;
}

// The canonical form of a board under the 8 symmetries of the square (smallest image).
TBoard t_canonical(const TBoard& b) {
  TBoard best = b;
  for (int k = 0; k < 8; ++k) {
    TBoard img(9, ' ');
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        int rr = r, cc = c;
        for (int q = 0; q < k % 4; ++q) std::tie(rr, cc) = std::pair{cc, 2 - rr};  // rotate
        if (k >= 4) cc = 2 - cc;                                                   // reflect
        img[rr * 3 + cc] = b[r * 3 + c];
      }
    best = std::min(best, img);
  }
  return best;
}

// Plain negamax without memo: +1 X wins, 0 draw, -1 O wins.
int t_minimax(TBoard& b) {
  if (const char w = t_winner(b)) return w == 'X' ? 1 : -1;
  if (b.find(' ') == std::string::npos) return 0;
  const char p = t_turn(b);
  int best = p == 'X' ? -2 : 2;
  for (int c = 0; c < 9; ++c)
    if (b[c] == ' ') {
      b[c] = p;
      const int v = t_minimax(b);
      b[c] = ' ';
      best = p == 'X' ? std::max(best, v) : std::min(best, v);
    }
  return best;
}

// The same, memoised (for the minimax opponent's many look-ups).
int t_minimax_memo(TBoard b) {
  static std::map<TBoard, int> memo;
  if (auto it = memo.find(b); it != memo.end()) return it->second;
  TBoard c = b;
  return memo[b] = t_minimax(c);
}

// The opponent's move distribution, as the issue defines the three built-in opponents.
std::vector<std::pair<int, double>> t_opponent(const std::string& kind, TBoard b) {
  std::vector<int> free;
  for (int c = 0; c < 9; ++c)
    if (b[c] == ' ') free.push_back(c);
  std::vector<std::pair<int, double>> out;
  if (kind == "first-free") return {{free[0], 1.0}};
  std::vector<int> chosen = free;
  if (kind == "minimax") {
    const char p = t_turn(b);
    std::vector<int> value;
    for (int c : free) {
      b[c] = p;
      value.push_back((p == 'X' ? 1 : -1) * t_minimax_memo(b));
      b[c] = ' ';
    }
    const int best = *std::max_element(value.begin(), value.end());
    chosen.clear();
    for (std::size_t i = 0; i < free.size(); ++i)
      if (value[i] == best) chosen.push_back(free[i]);
  }
  for (int c : chosen) out.emplace_back(c, 1.0 / static_cast<double>(chosen.size()));
  return out;
}

// Expectimax: the agent `me` maximises (or, with `uniform`, plays uniformly at random) its
// expected score (win 1, draw `draw`, loss 0); the position has `me` to move.
double t_value(TBoard& b, char me, const std::string& opp, double draw, bool uniform,
               std::map<TBoard, double>& memo);

double t_after_agent(TBoard& b, char me, const std::string& opp, double draw, bool uniform,
                     std::map<TBoard, double>& memo) {
  if (t_winner(b)) return t_winner(b) == me ? 1.0 : 0.0;
  if (b.find(' ') == std::string::npos) return draw;
  double v = 0.0;
  for (const auto& [c, p] : t_opponent(opp, b)) {
    b[c] = me == 'X' ? 'O' : 'X';
    if (t_winner(b))
      v += p * 0.0;
    else if (b.find(' ') == std::string::npos)
      v += p * draw;
    else
      v += p * t_value(b, me, opp, draw, uniform, memo);
    b[c] = ' ';
  }
  return v;
}

double t_value(TBoard& b, char me, const std::string& opp, double draw, bool uniform,
               std::map<TBoard, double>& memo) {
  if (auto it = memo.find(b); it != memo.end()) return it->second;
  double best = uniform ? 0.0 : -1.0;
  int n = 0;
  for (int c = 0; c < 9; ++c)
    if (b[c] == ' ') {
      b[c] = me;
      const double v = t_after_agent(b, me, opp, draw, uniform, memo);
      b[c] = ' ';
      if (uniform)
        best += v, ++n;
      else
        best = std::max(best, v);
    }
  if (uniform) best /= n;
  return memo[b] = best;
}

// V at the start: the empty board for X, the opponent's first move for O.
double t_start_value(char me, const std::string& opp, double draw, bool uniform) {
  std::map<TBoard, double> memo;
  TBoard b(9, ' ');
  if (me == 'X') return t_value(b, me, opp, draw, uniform, memo);
  double v = 0.0;
  for (const auto& [c, p] : t_opponent(opp, b)) {
    b[c] = 'X';
    v += p * t_value(b, me, opp, draw, uniform, memo);
    b[c] = ' ';
  }
  return v;
}

double start_value(const Mdp& m, const std::vector<double>& v) {
  double s = 0.0;
  for (StateIndex i = 0; i < m.num_states(); ++i) s += m.start_distribution()[i] * v[i];
  return s;
}

}  // namespace

TEST_CASE("tic-tac-toe: the game's facts from an independent enumeration", "[tic-tac-toe]") {
  const Facts& f = facts();
  // The well-known counts: 5478 legal positions (empty board included), 765 up to symmetry,
  // 958 terminal ones (626 won by X, 316 by O, 16 drawn), 255168 distinct games (131184 won by
  // X, 77904 by O, 46080 drawn), and the empty board is a draw under perfect play.
  CHECK(f.positions.size() == 5478);
  std::set<TBoard> classes;
  for (const auto& b : f.positions) classes.insert(t_canonical(b));
  CHECK(classes.size() == 765);
  CHECK(f.terminal.at('X') == 626);
  CHECK(f.terminal.at('O') == 316);
  CHECK(f.terminal.at('D') == 16);
  CHECK(f.games == 255168);
  CHECK(f.game_outcomes.at('X') == 131184);
  CHECK(f.game_outcomes.at('O') == 77904);
  CHECK(f.game_outcomes.at('D') == 46080);
  TBoard empty(9, ' ');
  CHECK(t_minimax(empty) == 0);

  // The problem's game functions agree with the enumeration on every position.
  std::map<TBoard, int> memo;
  for (const TBoard& b : f.positions) {
    const auto pb = problems::tic_tac_toe_parse(t_to_problem(b));
    const char w = t_winner(b);
    CHECK(problems::tic_tac_toe_winner(pb) == (w == 'X' ? 'x' : w == 'O' ? 'o' : 0));
    CHECK(problems::tic_tac_toe_full(pb) == (b.find(' ') == std::string::npos));
  }
  CHECK(problems::tic_tac_toe_minimax(problems::tic_tac_toe_empty()) == 0);
  int checked = 0;
  for (const TBoard& b : f.positions)
    if (std::count(b.begin(), b.end(), ' ') >= 5) {  // the deeper ones are cheap to check
      TBoard c = b;
      CHECK(problems::tic_tac_toe_minimax(problems::tic_tac_toe_parse(t_to_problem(b))) ==
            t_minimax(c));
      ++checked;
    }
  CHECK(checked > 500);
}

TEST_CASE("tic-tac-toe: the MDP's states are the positions where the agent is to move",
          "[tic-tac-toe]") {
  const Facts& f = facts();
  for (const char me : {'X', 'O'}) {
    std::set<std::string> expected;
    for (const TBoard& b : f.positions)
      if (!t_over(b) && t_turn(b) == me) expected.insert(t_state_name(b));
    const auto p =
        problems::make_problem(std::string("tic-tac-toe:player=") + (me == 'X' ? "x" : "o"));
    std::set<std::string> got;
    for (StateIndex s = 0; s < p.mdp.num_states(); ++s)
      if (!p.mdp.is_terminal(s)) got.insert(p.mdp.state_name(s));
    INFO("agent " << me);
    CHECK(got == expected);  // against random, every position is reachable
    CHECK(p.mdp.num_terminal_states() == 3);
    REQUIRE(p.afterstates);
    CHECK(p.afterstates->row_afterstate.size() == static_cast<std::size_t>(p.mdp.num_rows()));
    // Every afterstate is a legal position with the opponent to move (or over).
    for (const auto& name : p.afterstates->names) {
      const TBoard b = t_from_name(name);
      CHECK(f.positions.count(b) == 1);
      if (!t_over(b)) CHECK(t_turn(b) != me);
    }
  }
}

TEST_CASE("tic-tac-toe: V* against every built-in opponent from every solver", "[tic-tac-toe]") {
  for (const char* player : {"x", "o"})
    for (const char* opp : {"random", "first-free", "minimax"})
      for (const double draw : {0.0, 0.5}) {
        const std::string spec = std::string("tic-tac-toe:player=") + player + ",opponent=" + opp +
                                 ",draw=" + (draw == 0.0 ? "0" : "0.5");
        INFO(spec);
        const auto p = problems::make_problem(spec);
        const Mdp& m = p.mdp;
        const char me = player[0] == 'x' ? 'X' : 'O';
        const double expected = t_start_value(me, opp, draw, false);
        // Every state's exact value, from the test's own recursion.
        std::vector<double> exact(static_cast<std::size_t>(m.num_states()), 0.0);
        std::map<TBoard, double> memo;
        for (StateIndex s = 0; s < m.num_states(); ++s) {
          if (m.is_terminal(s)) continue;
          TBoard b = t_from_name(m.state_name(s));
          exact[static_cast<std::size_t>(s)] = t_value(b, me, opp, draw, false, memo);
        }
        SolveOptions o;
        o.epsilon = 1e-10;
        for (const SolveMethod method : solver_methods()) {
          INFO(to_string(method));
          const Solution sol = solve(m, method, o);
          CHECK(std::abs(start_value(m, sol.value) - expected) <= sol.error_bound + 1e-12);
          double worst = 0.0;
          for (StateIndex s = 0; s < m.num_states(); ++s)
            worst = std::max(worst, std::abs(sol.value[s] - exact[static_cast<std::size_t>(s)]));
          CHECK(worst <= sol.error_bound + 1e-12);
        }
        // Against minimax nobody wins: the best is a draw from the start.
        if (std::string(opp) == "minimax") CHECK(expected == Approx(draw).margin(1e-12));
      }
}

TEST_CASE("tic-tac-toe: the uniform policy gives the random-versus-random outcome",
          "[tic-tac-toe]") {
  // Random against random: X wins with probability 0.58492, O with 0.28810, a draw 0.12698
  // (the published figures), from the test's own recursion; the three add up to 1.
  const double x_wins = t_start_value('X', "random", 0.0, true);
  const double x_score = t_start_value('X', "random", 1.0, true);  // win or draw
  const double o_wins = t_start_value('O', "random", 0.0, true);
  CHECK(x_wins == Approx(0.58492).margin(5e-6));
  CHECK(o_wins == Approx(0.28810).margin(5e-6));
  CHECK(x_score - x_wins == Approx(0.12698).margin(5e-6));
  CHECK(x_wins + o_wins + (x_score - x_wins) == Approx(1.0).margin(1e-12));
  for (const char* player : {"x", "o"}) {
    const auto p = problems::make_problem(std::string("tic-tac-toe:player=") + player);
    const Evaluation e = evaluate_policy(p.mdp, uniform_policy(p.mdp));
    CHECK(start_value(p.mdp, e.value) == Approx(player[0] == 'x' ? x_wins : o_wins).margin(1e-12));
  }
}

TEST_CASE("tic-tac-toe: bad parameters and policy files are refused", "[tic-tac-toe]") {
  CHECK_THROWS_AS(problems::make_problem("tic-tac-toe:player=z"), InvalidArgument);
  CHECK_THROWS_AS(problems::make_problem("tic-tac-toe:draw=2"), InvalidArgument);
  CHECK_THROWS_AS(problems::make_problem("tic-tac-toe:opponent=/no/such/file"), InvalidArgument);
  CHECK_THROWS_WITH(problems::tic_tac_toe_parse("xx"), Catch::Contains("9 characters"));
}
