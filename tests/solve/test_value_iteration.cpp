#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/recycling_robot.hpp"
#include "mdp/solve/value_iteration.hpp"

using namespace mdp;

namespace {

// Closed-form value of a deterministic policy of the recycling robot: a 2×2 linear system
// (I − γP)v = r solved by Cramer's rule, written out by hand from Example 3.3's table.
std::pair<double, double> robot_policy_value(const problems::RecyclingRobotParams& p,
                                             int high_action /*0 search, 1 wait*/,
                                             int low_action /*0 search, 1 wait, 2 recharge*/) {
  const double g = p.gamma;
  // Row for high: v_h = r_h + g (phh v_h + phl v_l)
  double r_h, phh, phl;
  if (high_action == 0)
    r_h = p.r_search, phh = p.alpha, phl = 1 - p.alpha;
  else
    r_h = p.r_wait, phh = 1, phl = 0;
  double r_l, plh, pll;
  if (low_action == 0)
    r_l = p.beta * p.r_search + (1 - p.beta) * p.r_rescue, plh = 1 - p.beta, pll = p.beta;
  else if (low_action == 1)
    r_l = p.r_wait, plh = 0, pll = 1;
  else
    r_l = 0, plh = 1, pll = 0;
  const double a11 = 1 - g * phh, a12 = -g * phl, a21 = -g * plh, a22 = 1 - g * pll;
  const double det = a11 * a22 - a12 * a21;
  return {(r_h * a22 - a12 * r_l) / det, (a11 * r_l - a21 * r_h) / det};
}

}  // namespace

TEST_CASE("value iteration matches the best closed-form policy of the recycling robot",
          "[solve][vi]") {
  for (double alpha : {0.1, 0.5, 0.9}) {
    for (double beta : {0.1, 0.6, 0.95}) {
      for (double gamma : {0.5, 0.9, 0.99}) {
        problems::RecyclingRobotParams p;
        p.alpha = alpha, p.beta = beta, p.gamma = gamma;
        Mdp m = problems::recycling_robot(p);
        SolveOptions o;
        o.epsilon = 1e-9;
        Solution s = value_iteration(m, o);
        double best_h = -1e300, best_l = -1e300;
        for (int ah = 0; ah < 2; ++ah)
          for (int al = 0; al < 3; ++al) {
            auto [vh, vl] = robot_policy_value(p, ah, al);
            best_h = std::max(best_h, vh);
            best_l = std::max(best_l, vl);
          }
        INFO("alpha " << alpha << " beta " << beta << " gamma " << gamma);
        CHECK(s.error_bound <= 1e-9);
        CHECK(std::abs(s.value[0] - best_h) <= s.error_bound + 1e-12);
        CHECK(std::abs(s.value[1] - best_l) <= s.error_bound + 1e-12);
        CHECK(s.lower[0] <= best_h + 1e-12);
        CHECK(s.upper[0] >= best_h - 1e-12);
        // The greedy policy is ε-optimal: its closed-form value is within ε of the best.
        const int ah = m.row_action(s.policy[0]) == 0 ? 0 : 1;
        const int al = m.row_action(s.policy[1]);
        auto [vh, vl] = robot_policy_value(p, ah, al);
        CHECK(best_h - vh <= 1e-9);
        CHECK(best_l - vl <= 1e-9);
      }
    }
  }
}

TEST_CASE("value iteration reports the iteration cap with the bound reached", "[solve][vi]") {
  problems::RecyclingRobotParams p;
  p.gamma = 0.999;
  SolveOptions o;
  o.epsilon = 1e-9;
  o.max_iterations = 10;
  REQUIRE_THROWS_WITH(value_iteration(problems::recycling_robot(p), o),
                      Catch::Contains("iteration cap (10 sweeps) with error bound"));
}

TEST_CASE("value iteration refuses discount 1", "[solve][vi]") {
  MdpBuilder b;
  b.add_state("a");
  b.add_state("end");
  b.add_action("go");
  b.add_transition(0, 0, 1, 1.0, -1.0);
  b.set_terminal(1);
  b.set_discount(1.0);
  REQUIRE_THROWS_AS(value_iteration(b.build()), SolverError);
}

TEST_CASE("a terminal state has value 0 and no action", "[solve][vi]") {
  MdpBuilder b;
  b.add_state("a");
  b.add_state("end");
  b.add_action("go");
  b.add_action("loop");
  b.add_transition(0, 0, 1, 1.0, 5.0);
  b.add_transition(0, 1, 0, 1.0, 1.0);
  b.set_terminal(1);
  b.set_discount(0.5);
  // V(a) = max(5, 1 + 0.5 V(a)) = max(5, 2) = 5.
  SolveOptions o;
  o.epsilon = 1e-10;
  Solution s = value_iteration(b.build(), o);
  CHECK(s.value[0] == Approx(5.0).margin(1e-9));
  CHECK(s.value[1] == 0.0);
  CHECK(s.policy[1] == kNoRow);
  CHECK(s.policy[0] == 0);
}
