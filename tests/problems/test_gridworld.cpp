// The gridworld presets against Sutton & Barto's published figures and an independent
// re-implementation of Gymnasium's FrozenLake, and the map parser's error messages.

#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "mdp/model/error.hpp"
#include "mdp/model/policy.hpp"
#include "mdp/problems/gridworld.hpp"
#include "mdp/problems/registry.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;
using mdptest::state_named;

namespace {

// Values printed to one decimal in the book agree with ours to half a unit in the last place.
// (The book prints −1.75 as −1.7, so a value exactly halfway counts as agreeing.)
constexpr double kOneDecimal = 0.05 + 1e-9;

double value_at(const Mdp& m, const std::vector<double>& v, int r, int c) {
  return v[state_named(m, "r" + std::to_string(r) + "c" + std::to_string(c))];
}

void check_grid(const Mdp& m, const std::vector<double>& v,
                const std::vector<std::vector<double>>& expected, double tol) {
  for (int r = 0; r < static_cast<int>(expected.size()); ++r)
    for (int c = 0; c < static_cast<int>(expected[r].size()); ++c) {
      INFO("cell r" << r << "c" << c);
      CHECK(value_at(m, v, r, c) == Approx(expected[r][c]).margin(tol));
    }
}

}  // namespace

TEST_CASE("gridworld sb-3.5 reproduces Figure 3.2 (the equiprobable random policy)",
          "[problems][gridworld]") {
  const auto p = problems::make_problem("gridworld:map=sb-3.5");
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 25);
  CHECK(m.discount() == 0.9);
  CHECK(m.num_terminal_states() == 0);
  const auto v = mdptest::evaluate_policy_iteratively(m, uniform_policy(m));
  // Sutton & Barto (2nd ed.), Figure 3.2 (right).
  check_grid(m, v,
             {{3.3, 8.8, 4.4, 5.3, 1.5},
              {1.5, 3.0, 2.3, 1.9, 0.5},
              {0.1, 0.7, 0.7, 0.4, -0.4},
              {-1.0, -0.4, -0.4, -0.6, -1.2},
              {-1.9, -1.3, -1.2, -1.4, -2.0}},
             kOneDecimal);
}

TEST_CASE("gridworld sb-3.5 reproduces Figure 3.5 (V* and every optimal action)",
          "[problems][gridworld]") {
  const auto p = problems::make_problem("gridworld:map=sb-3.5");
  const Mdp& m = p.mdp;
  const auto v = mdptest::value_iteration_reference(m, 1e-13);
  // Figure 3.5 (middle): V*.
  check_grid(m, v,
             {{22.0, 24.4, 22.0, 19.4, 17.5},
              {19.8, 22.0, 19.8, 17.8, 16.0},
              {17.8, 19.8, 17.8, 16.0, 14.4},
              {16.0, 17.8, 16.0, 14.4, 13.0},
              {14.4, 16.0, 14.4, 13.0, 11.7}},
             kOneDecimal);
  // A and B are jumps worth exactly 10 + γ V*(A') and 5 + γ V*(B').
  CHECK(value_at(m, v, 0, 1) == Approx(10 + 0.9 * value_at(m, v, 4, 1)).margin(1e-9));
  CHECK(value_at(m, v, 0, 3) == Approx(5 + 0.9 * value_at(m, v, 2, 3)).margin(1e-9));
  // Figure 3.5 (right): π*, with every arrow of a tie.
  using A = std::vector<std::string>;
  const A all{"down", "left", "right", "up"}, ur{"right", "up"}, u{"up"}, ul{"left", "up"},
      l{"left"}, r{"right"};
  const std::vector<std::vector<A>> pi{{r, all, l, all, l},
                                       {ur, u, ul, l, l},
                                       {ur, u, ul, ul, ul},
                                       {ur, u, ul, ul, ul},
                                       {ur, u, ul, ul, ul}};
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 5; ++col) {
      INFO("cell r" << row << "c" << col);
      const auto s = state_named(m, "r" + std::to_string(row) + "c" + std::to_string(col));
      CHECK(mdptest::best_actions(m, v, s, 1e-9) == pi[row][col]);
    }
}

TEST_CASE("gridworld sb-4.1 reproduces Figure 4.1 sweep by sweep", "[problems][gridworld]") {
  const auto p = problems::make_problem("gridworld:map=sb-4.1");
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 16);
  CHECK(m.num_terminal_states() == 2);
  CHECK(m.discount() == 1.0);
  const auto pi = uniform_policy(m);
  // Figure 4.1 (left column): v_k of iterative policy evaluation for the random policy.
  const std::vector<std::pair<int, std::vector<std::vector<double>>>> figure{
      {1, {{0, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, 0}}},
      {2,
       {{0.0, -1.7, -2.0, -2.0},
        {-1.7, -2.0, -2.0, -2.0},
        {-2.0, -2.0, -2.0, -1.7},
        {-2.0, -2.0, -1.7, 0.0}}},
      {3,
       {{0.0, -2.4, -2.9, -3.0},
        {-2.4, -2.9, -3.0, -2.9},
        {-2.9, -3.0, -2.9, -2.4},
        {-3.0, -2.9, -2.4, 0.0}}},
      {10,
       {{0.0, -6.1, -8.4, -9.0},
        {-6.1, -7.7, -8.4, -8.4},
        {-8.4, -8.4, -7.7, -6.1},
        {-9.0, -8.4, -6.1, 0.0}}}};
  std::vector<double> v(m.num_states(), 0.0);
  int k = 0;
  for (const auto& [sweeps, expected] : figure) {
    while (k < sweeps) v = mdptest::evaluation_sweep(m, pi, v), ++k;
    INFO("k = " << k);
    check_grid(m, v, expected, kOneDecimal);
  }
  // k = ∞: the exact values are whole numbers.
  const auto v_inf = mdptest::evaluate_policy_iteratively(m, pi, 1e-12);
  check_grid(m, v_inf,
             {{0, -14, -20, -22}, {-14, -18, -20, -20}, {-20, -20, -18, -14}, {-22, -20, -14, 0}},
             1e-8);
  // The greedy policy for v_∞ (Figure 4.1, bottom right) is optimal: e.g. both arrows at r1c1.
  CHECK(mdptest::best_actions(m, v_inf, state_named(m, "r1c1"), 1e-9) ==
        std::vector<std::string>{"left", "up"});
  CHECK(mdptest::best_actions(m, v_inf, state_named(m, "r0c3"), 1e-9) ==
        std::vector<std::string>{"down", "left"});
  CHECK(mdptest::best_actions(m, v_inf, state_named(m, "r0c1"), 1e-9) ==
        std::vector<std::string>{"left"});
}

namespace {

// Gymnasium's FrozenLake-v1 written out again (gymnasium/envs/toy_text/frozen_lake.py):
// actions 0 left, 1 down, 2 right, 3 up; slippery moves go to (a-1)%4, a, (a+1)%4 with 1/3
// each; reward 1 on entering G; G and H end the episode. Value iteration on that table.
std::vector<double> frozenlake_reference(const std::vector<std::string>& desc, double gamma) {
  const int nrow = static_cast<int>(desc.size()), ncol = static_cast<int>(desc[0].size());
  auto inc = [&](int row, int col, int a) {
    if (a == 0) col = std::max(col - 1, 0);
    if (a == 1) row = std::min(row + 1, nrow - 1);
    if (a == 2) col = std::min(col + 1, ncol - 1);
    if (a == 3) row = std::max(row - 1, 0);
    return std::pair{row, col};
  };
  std::vector<double> v(static_cast<std::size_t>(nrow * ncol), 0.0);
  for (int it = 0; it < 100000; ++it) {
    std::vector<double> next(v.size(), 0.0);
    double change = 0.0;
    for (int row = 0; row < nrow; ++row)
      for (int col = 0; col < ncol; ++col) {
        if (desc[row][col] == 'G' || desc[row][col] == 'H') continue;
        double best = -1e300;
        for (int a = 0; a < 4; ++a) {
          double q = 0.0;
          for (int b : {(a + 3) % 4, a, (a + 1) % 4}) {
            const auto [nr, nc] = inc(row, col, b);
            const char letter = desc[nr][nc];
            const double reward = letter == 'G' ? 1.0 : 0.0;
            const bool terminated = letter == 'G' || letter == 'H';
            q += (1.0 / 3.0) * (reward + (terminated ? 0.0 : gamma * v[nr * ncol + nc]));
          }
          best = std::max(best, q);
        }
        next[row * ncol + col] = best;
        change = std::max(change, std::abs(best - v[row * ncol + col]));
      }
    v = std::move(next);
    if (change < 1e-14) break;
  }
  return v;
}

}  // namespace

TEST_CASE("gridworld frozenlake presets match an independent FrozenLake dynamic program",
          "[problems][gridworld][frozenlake]") {
  const std::vector<std::string> map4{"SFFF", "FHFH", "FFFH", "HFFG"};
  const std::vector<std::string> map8{"SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF",
                                      "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG"};
  for (const auto& [name, map] :
       {std::pair{"frozenlake-4x4", map4}, std::pair{"frozenlake-8x8", map8}})
    for (double gamma : {0.9, 0.99}) {
      INFO(name << " gamma " << gamma);
      const auto p = problems::make_problem(std::string("gridworld:map=") + name +
                                            ",gamma=" + problems::to_text(gamma));
      const Mdp& m = p.mdp;
      REQUIRE(m.num_states() == static_cast<StateIndex>(map.size() * map.size()));
      // State i is Gymnasium's state i (row-major), and the start is S = state 0.
      CHECK(m.state_name(0) == "r0c0");
      CHECK(m.start_distribution()[0] == 1.0);
      CHECK(m.action_names() == std::vector<std::string>{"left", "down", "right", "up"});
      const auto ref = frozenlake_reference(map, gamma);
      const auto v = mdptest::value_iteration_reference(m, 1e-14);
      for (StateIndex s = 0; s < m.num_states(); ++s) CHECK(v[s] == Approx(ref[s]).margin(1e-10));
    }
  // The often-quoted value of the start of FrozenLake 4×4 under γ = 0.99 is 0.542.
  const auto p = problems::make_problem("gridworld:map=frozenlake-4x4");
  CHECK(p.mdp.discount() == 0.99);
  CHECK(mdptest::value_iteration_reference(p.mdp, 1e-14)[0] == Approx(0.542).margin(5e-4));
}

TEST_CASE("gridworld dyna-maze is Example 8.1's maze", "[problems][gridworld]") {
  const auto p = problems::make_problem("gridworld:map=dyna-maze");
  const Mdp& m = p.mdp;
  REQUIRE(p.grid);
  CHECK(p.grid->rows == 6);
  CHECK(p.grid->cols == 9);
  CHECK(m.num_states() == 6 * 9 - 7);  // seven wall cells
  CHECK(m.discount() == 0.95);
  CHECK(m.start_distribution()[state_named(m, "r2c0")] == 1.0);
  CHECK(m.is_terminal(state_named(m, "r0c8")));
  // The shortest path from S to G takes 14 moves (Figure 8.2's floor), so V*(S) = γ^13.
  const auto v = mdptest::value_iteration_reference(m, 1e-14);
  CHECK(v[state_named(m, "r2c0")] == Approx(std::pow(0.95, 13)).epsilon(1e-12));
}

TEST_CASE("gridworld layouts mark every cell", "[problems][gridworld]") {
  for (const auto& name : problems::grid_preset_names()) {
    INFO(name);
    const auto p = problems::make_problem("gridworld:map=" + name);
    REQUIRE(p.grid);
    const auto& g = *p.grid;
    REQUIRE(g.cell_state.size() == static_cast<std::size_t>(g.rows * g.cols));
    REQUIRE(g.cell_kind.size() == g.cell_state.size());
    for (std::size_t i = 0; i < g.cell_state.size(); ++i) {
      const StateIndex s = g.cell_state[i];
      if (g.cell_kind[i] == '#') {
        CHECK(s == -1);
        continue;
      }
      REQUIRE(s >= 0);
      const int r = static_cast<int>(i) / g.cols, c = static_cast<int>(i) % g.cols;
      CHECK(p.mdp.state_name(s) == "r" + std::to_string(r) + "c" + std::to_string(c));
      CHECK(p.mdp.is_terminal(s) ==
            (g.cell_kind[i] == 'G' || g.cell_kind[i] == 'H' || g.cell_kind[i] == 'T'));
    }
    CHECK(g.action_moves.size() == 4);
  }
}

TEST_CASE("gridworld maps: slip, bump, holes, cliffs and teleports", "[problems][gridworld]") {
  // Row 0: start, hole, goal. Row 1: a cliff and a teleport.
  const auto g = problems::parse_grid_map(R"(
gamma = 0.5
step = -1
bump = -3
slip = 1/2
goal = 10
hole = -5
cliff = -50
teleport = A a 7
SHG
CAa
)",
                                          "test-map");
  const auto p = problems::gridworld(g);
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 5);  // the cliff cell is not a state
  const StateIndex s = state_named(m, "r0c0");
  // From S, "right" goes right with 1/2 (into the hole, −5) and slips up (bump, −3: stays) or
  // down (the cliff: −50, back to S) with 1/4 each. Expected reward −2.5 − 0.75 − 12.5.
  const auto k = *m.find_row(s, *m.find_action("right"));
  CHECK(m.expected_rewards()[k] == Approx(0.5 * -5 + 0.25 * -3 + 0.25 * -50));
  double p_self = 0.0, p_hole = 0.0;
  for (auto j = m.nz_begin(k); j < m.nz_end(k); ++j) {
    if (m.next_states()[j] == s) p_self += m.probabilities()[j];
    if (m.next_states()[j] == state_named(m, "r0c1")) p_hole += m.probabilities()[j];
  }
  CHECK(p_self == Approx(0.5));  // the bump and the fall both end in S
  CHECK(p_hole == Approx(0.5));
  // The teleport ignores slip: every action from A goes to a with reward 7.
  const StateIndex a_cell = state_named(m, "r1c1");
  for (auto kk = m.row_begin(a_cell); kk < m.row_end(a_cell); ++kk) {
    REQUIRE(m.nz_end(kk) - m.nz_begin(kk) == 1);
    CHECK(m.next_states()[m.nz_begin(kk)] == state_named(m, "r1c2"));
    CHECK(m.rewards()[m.nz_begin(kk)] == 7.0);
  }
  CHECK(m.is_terminal(state_named(m, "r0c1")));
  CHECK(m.is_terminal(state_named(m, "r0c2")));
  // Parameters override the map's directives.
  CHECK(problems::make_problem("gridworld:map=sb-4.1,gamma=0.5").mdp.discount() == 0.5);
}

namespace {

struct TempFile {
  std::string path;
  explicit TempFile(const std::string& text) {
    path =
        "/tmp/mdplab-map-" + std::to_string(getpid()) + "-" + std::to_string(counter()++) + ".txt";
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

// Loads a map file through the registry and returns the ParseError it must raise.
ParseError map_error(const std::string& text, std::string& path) {
  TempFile f(text);
  path = f.path;
  try {
    problems::make_problem("gridworld:map=" + f.path);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError for map:\n" << text);
  throw;
}

}  // namespace

TEST_CASE("gridworld map files: errors name the file and line", "[problems][gridworld][errors]") {
  struct Case {
    std::string text;
    std::size_t line;
    std::string message;
  };
  const std::vector<Case> cases{
      {"gamma = 0.9\nS...\n....x\n", 3, "unknown map character 'x' at column 5"},
      {"; comment\nS...\n.%..\n", 3, "unknown map character '%' at column 2"},
      {"S...\n...\n", 2, "this row has 3 cells but the first row (line 1) has 4"},
      {"....\n..G.\n", 0, "no start cell 'S'"},
      {"S..\n...\ngamma = 0.9\n", 3, "directive after the grid"},
      {"gamma = 1.5\nS..\n", 1, "gamma must be in (0, 1]"},
      {"slip = abc\nS..\n", 1, "'slip' must be a number"},
      {"slip = 2\nS..\n", 1, "slip must be a probability"},
      {"speed = 3\nS..\n", 1, "unknown directive 'speed'"},
      {"S.Q\n", 1, "unknown map character 'Q' at column 3 (legend: "},
      {"S.Q\n", 1, "another capital must be declared a teleport source"},
      {"S.q\n", 1, "a lower-case letter must be declared a teleport target"},
      {"teleport = A a 1\nS.A\n", 0, "teleport letter 'a' must mark exactly one cell, found 0"},
      {"teleport = S a 1\nS.a\n", 1, "teleport source 'S' must be a capital letter"},
      {"S..\n\n...\n", 3, "blank line inside the grid"},
      {"gamma = 0.9\n", 0, "the map has no grid rows"},
  };
  for (const auto& c : cases) {
    INFO("map:\n" << c.text);
    std::string path;
    const ParseError e = map_error(c.text, path);
    CHECK(e.file() == path);
    CHECK(e.line() == c.line);
    CHECK(e.message().find(c.message) != std::string::npos);
    // what() is FILE:LINE: MESSAGE (FILE: MESSAGE for whole-file errors).
    const std::string where = c.line ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
    CHECK(std::string(e.what()).rfind(where, 0) == 0);
  }
  // A missing file is a ParseError too, and lists the presets.
  try {
    problems::make_problem("gridworld:map=/no/such/map.txt");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(std::string(e.what()).find("/no/such/map.txt: cannot open the map file") == 0);
    CHECK(std::string(e.what()).find("frozenlake-4x4") != std::string::npos);
  }
}

TEST_CASE("a user map file builds a gridworld", "[problems][gridworld]") {
  TempFile f(
      "; Russell & Norvig's 4x3 world\ngamma = 1\nstep = -0.04\nslip = 0.2\n"
      "goal = 1\nhole = -1\n...G\n.#.H\nS...\n");
  const auto p = problems::make_problem("gridworld:map=" + f.path);
  CHECK(p.mdp.num_states() == 11);
  CHECK(p.mdp.num_terminal_states() == 2);
  REQUIRE(p.grid);
  CHECK(p.grid->cell_kind[5] == '#');
  CHECK(p.grid->cell_state[5] == -1);
}
