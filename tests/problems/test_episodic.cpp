// Cliff walking, the windy gridworld and the random walks against the book's numbers and an
// independent breadth-first search; the recycling robot against its closed forms.

#include <catch2/catch.hpp>
#include <cmath>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "mdp/model/policy.hpp"
#include "mdp/problems/recycling_robot.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/problems/windy_gridworld.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;
using mdptest::state_named;

namespace {

// Follows the first optimal action of a deterministic model from the start state until a
// terminal state; returns the actions taken (stops after `cap` steps).
std::vector<std::string> greedy_path(const Mdp& m, const std::vector<double>& v, int cap = 1000) {
  StateIndex s = 0;
  for (StateIndex i = 0; i < m.num_states(); ++i)
    if (m.start_distribution()[i] == 1.0) s = i;
  std::vector<std::string> path;
  while (!m.is_terminal(s) && static_cast<int>(path.size()) < cap) {
    RowIndex best = m.row_begin(s);
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
      if (mdptest::q_value(m, v, k) > mdptest::q_value(m, v, best) + 1e-9) best = k;
    REQUIRE(m.nz_end(best) - m.nz_begin(best) == 1);  // deterministic
    path.push_back(m.row_action_name(best));
    s = m.next_states()[m.nz_begin(best)];
  }
  return path;
}

// Breadth-first search over the windy gridworld's dynamics, written from Example 6.5's text
// (7×10, S at row 3 col 0, G at row 3 col 7, wind 0 0 0 1 1 1 2 2 1 0 pushing up, clipped).
int windy_shortest_path(bool king, bool stay) {
  const int wind[10] = {0, 0, 0, 1, 1, 1, 2, 2, 1, 0};
  std::vector<std::pair<int, int>> moves{{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  if (king) moves.insert(moves.end(), {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}});
  if (stay) moves.push_back({0, 0});
  std::map<std::pair<int, int>, int> dist{{{3, 0}, 0}};
  std::deque<std::pair<int, int>> queue{{3, 0}};
  while (!queue.empty()) {
    const auto [r, c] = queue.front();
    queue.pop_front();
    if (r == 3 && c == 7) return dist[{r, c}];
    for (const auto& [dr, dc] : moves) {
      const std::pair<int, int> next{std::clamp(r + dr - wind[c], 0, 6), std::clamp(c + dc, 0, 9)};
      if (dist.emplace(next, dist[{r, c}] + 1).second) queue.push_back(next);
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("cliff-walk: the optimal path runs along the cliff with return -13",
          "[problems][cliff]") {
  const auto p = problems::make_problem("cliff-walk");
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 4 * 12 - 10);  // the ten cliff cells are not states
  CHECK(m.discount() == 1.0);
  REQUIRE(p.grid);
  CHECK(p.grid->cell_kind[3 * 12 + 5] == 'C');
  const auto v = mdptest::value_iteration_reference(m, 1e-12);
  CHECK(v[state_named(m, "r3c0")] == Approx(-13.0).margin(1e-9));
  std::vector<std::string> expected{"up"};
  for (int i = 0; i < 11; ++i) expected.push_back("right");
  expected.push_back("down");
  CHECK(greedy_path(m, v) == expected);
  // Falling in costs -100 and restarts: from r2c5 stepping down gives -100 + V*(S).
  const auto down = *m.find_row(state_named(m, "r2c5"), *m.find_action("down"));
  CHECK(m.expected_rewards()[down] == -100.0);
  CHECK(m.next_states()[m.nz_begin(down)] == state_named(m, "r3c0"));
}

TEST_CASE("windy-gridworld: 15 moves, 7 with king's moves", "[problems][windy]") {
  CHECK(windy_shortest_path(false, false) == 15);  // the book's number, by an independent BFS
  for (const auto& [spec, king, stay, length] :
       std::vector<std::tuple<std::string, bool, bool, int>>{
           {"windy-gridworld", false, false, 15},
           {"windy-gridworld:king=true", true, false, 7},
           {"windy-gridworld:king=true,stay=true", true, true, 7},
           {"windy-gridworld:stay=true", false, true, 15}}) {
    INFO(spec);
    const auto p = problems::make_problem(spec);
    const Mdp& m = p.mdp;
    CHECK(m.num_states() == 70);
    CHECK(m.num_actions() == 4 + (king ? 4 : 0) + (stay ? 1 : 0));
    const auto v = mdptest::value_iteration_reference(m, 1e-12);
    CHECK(v[state_named(m, "r3c0")] == Approx(-length).margin(1e-9));
    CHECK(static_cast<int>(greedy_path(m, v).size()) == length);
    CHECK(windy_shortest_path(king, stay) == length);
  }
}

TEST_CASE("windy-gridworld stochastic=true varies the wind by one either way",
          "[problems][windy]") {
  const auto p = problems::make_problem("windy-gridworld:stochastic=true,king=true");
  const Mdp& m = p.mdp;
  // In a calm column a move is deterministic; under wind 2 (column 6) there are three
  // outcomes with 1/3 each: shifted up by 1, 2 and 3 rows.
  const auto calm = *m.find_row(state_named(m, "r5c1"), *m.find_action("right"));
  CHECK(m.nz_end(calm) - m.nz_begin(calm) == 1);
  const auto windy = *m.find_row(state_named(m, "r5c6"), *m.find_action("right"));
  REQUIRE(m.nz_end(windy) - m.nz_begin(windy) == 3);
  std::vector<std::string> next;
  for (auto j = m.nz_begin(windy); j < m.nz_end(windy); ++j) {
    next.push_back(m.state_name(m.next_states()[j]));
    CHECK(m.probabilities()[j] == Approx(1.0 / 3.0));
  }
  CHECK(next == std::vector<std::string>{"r2c7", "r3c7", "r4c7"});
  // Reaching the goal is still certain under the optimal policy: V* is finite and below -7.
  const auto v = mdptest::value_iteration_reference(m, 1e-12);
  CHECK(v[state_named(m, "r3c0")] < -7.0);
  CHECK(v[state_named(m, "r3c0")] > -30.0);
  CHECK(p.grid->column_labels[6] == "2~");
}

TEST_CASE("random-walk: the true values of Examples 6.2 and 7.1", "[problems][random-walk]") {
  {
    const auto p = problems::make_problem("random-walk");
    const Mdp& m = p.mdp;
    CHECK(m.num_states() == 7);
    CHECK(m.num_actions() == 1);
    CHECK(m.start_distribution()[state_named(m, "C")] == 1.0);
    const auto v = mdptest::evaluate_policy_iteratively(m, uniform_policy(m), 1e-15);
    const char* names[] = {"A", "B", "C", "D", "E"};
    for (int i = 0; i < 5; ++i)
      CHECK(v[state_named(m, names[i])] == Approx((i + 1) / 6.0).margin(1e-12));
    REQUIRE(p.grid);
    CHECK(p.grid->rows == 1);
    CHECK(p.grid->cols == 7);
  }
  {
    const auto p = problems::make_problem("random-walk:states=19");
    const Mdp& m = p.mdp;
    CHECK(m.num_states() == 21);
    CHECK(m.start_distribution()[state_named(m, "s10")] == 1.0);
    const auto v = mdptest::evaluate_policy_iteratively(m, uniform_policy(m), 1e-15);
    for (int i = 1; i <= 19; ++i)
      CHECK(v[state_named(m, "s" + std::to_string(i))] == Approx(-1.0 + 0.1 * i).margin(1e-10));
  }
  // Explicit rewards: a 5-state walk with -1 on the left has values -2/3 .. 2/3.
  const auto p = problems::make_problem("random-walk:left_reward=-1");
  const auto v = mdptest::evaluate_policy_iteratively(p.mdp, uniform_policy(p.mdp), 1e-15);
  CHECK(v[state_named(p.mdp, "A")] == Approx(-2.0 / 3.0).margin(1e-12));
}

namespace {

// The value of one of the recycling robot's six deterministic policies in closed form: the
// 2×2 system (I − γ P_π) v = r_π of Example 3.3's table, solved by Cramer's rule.
std::pair<double, double> robot_value(const problems::RecyclingRobotParams& p, bool high_search,
                                      int low /*0 search, 1 wait, 2 recharge*/) {
  const double g = p.gamma;
  const double r_h = high_search ? p.r_search : p.r_wait;
  const double phh = high_search ? p.alpha : 1.0;
  const double r_l = low == 0   ? p.beta * p.r_search + (1 - p.beta) * p.r_rescue
                     : low == 1 ? p.r_wait
                                : 0.0;
  const double pll = low == 0 ? p.beta : low == 1 ? 1.0 : 0.0;
  const double a11 = 1 - g * phh, a12 = -g * (1 - phh), a21 = -g * (1 - pll), a22 = 1 - g * pll;
  const double det = a11 * a22 - a12 * a21;
  return {(r_h * a22 - a12 * r_l) / det, (a11 * r_l - a21 * r_h) / det};
}

}  // namespace

TEST_CASE("recycling-robot: V* is the best of its six deterministic policies",
          "[problems][recycling-robot]") {
  for (double alpha : {0.2, 0.9})
    for (double beta : {0.3, 0.6})
      for (double r_wait : {0.5, 1.0, 1.9})
        for (double r_rescue : {-10.0, -3.0, 0.0})
          for (double gamma : {0.5, 0.9}) {
            problems::RecyclingRobotParams p;
            p.alpha = alpha, p.beta = beta, p.r_wait = r_wait, p.r_rescue = r_rescue,
            p.gamma = gamma;
            const Mdp m = problems::recycling_robot(p);
            const auto v = mdptest::value_iteration_reference(m, 1e-13);
            double best_h = -1e300, best_l = -1e300;
            for (bool hs : {true, false})
              for (int low = 0; low < 3; ++low) {
                const auto [vh, vl] = robot_value(p, hs, low);
                best_h = std::max(best_h, vh), best_l = std::max(best_l, vl);
              }
            INFO("alpha " << alpha << " beta " << beta << " r_wait " << r_wait << " r_rescue "
                          << r_rescue << " gamma " << gamma);
            CHECK(v[0] == Approx(best_h).margin(1e-9));
            CHECK(v[1] == Approx(best_l).margin(1e-9));
          }
}
