// Every exact solver against closed forms, against each other, and the honesty of their bounds.

#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/recycling_robot.hpp"
#include "mdp/solve/finite_horizon.hpp"
#include "mdp/solve/linear_programming.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

namespace {

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// A: stay (reward 1, back to A) or go (reward 5, to B); B: stay (reward 2, back to B).
Mdp stay_or_go(double gamma) {
  MdpBuilder b;
  b.add_state("A");
  b.add_state("B");
  const auto stay = b.add_action("stay"), go = b.add_action("go");
  b.add_transition(0, stay, 0, 1.0, 1.0);
  b.add_transition(0, go, 1, 1.0, 5.0);
  b.add_transition(1, stay, 1, 1.0, 2.0);
  b.set_discount(gamma);
  return b.build();
}

// The recycling robot's value for each deterministic policy, by Cramer's rule on the 2x2
// system (I - gamma P) v = r written out from Sutton & Barto's Example 3.3 table.
std::pair<double, double> robot_value(const problems::RecyclingRobotParams& p, int high, int low) {
  const double g = p.gamma;
  double r_h, phh, phl, r_l, plh, pll;
  if (high == 0)
    r_h = p.r_search, phh = p.alpha, phl = 1 - p.alpha;
  else
    r_h = p.r_wait, phh = 1, phl = 0;
  if (low == 0)
    r_l = p.beta * p.r_search + (1 - p.beta) * p.r_rescue, plh = 1 - p.beta, pll = p.beta;
  else if (low == 1)
    r_l = p.r_wait, plh = 0, pll = 1;
  else
    r_l = 0, plh = 1, pll = 0;
  const double a11 = 1 - g * phh, a12 = -g * phl, a21 = -g * plh, a22 = 1 - g * pll;
  const double det = a11 * a22 - a12 * a21;
  return {(r_h * a22 - a12 * r_l) / det, (a11 * r_l - a21 * r_h) / det};
}

}  // namespace

TEST_CASE("every method finds the closed-form values of stay-or-go", "[solve][methods]") {
  for (double gamma : {0.1, 0.5, 0.7, 0.9, 0.99}) {
    const Mdp m = stay_or_go(gamma);
    // V(B) = 2/(1-g); V(A) = max(1/(1-g), 5 + g 2/(1-g)). "go" wins exactly when
    // 5 + 2g/(1-g) > 1/(1-g), i.e. 5 - 5g + 2g > 1, i.e. g < 4/3: always.
    const double vB = 2 / (1 - gamma), vA = std::max(1 / (1 - gamma), 5 + gamma * vB);
    for (const auto& method : solver_methods()) {
      SolveOptions o;
      o.epsilon = 1e-10;
      const Solution s = solve(m, method, o);
      INFO(to_string(method) << " gamma " << gamma);
      CHECK(s.method == method);
      CHECK(s.error_bound <= 1e-10);
      CHECK(std::abs(s.value[0] - vA) <= s.error_bound + 1e-14 * vA);
      CHECK(std::abs(s.value[1] - vB) <= s.error_bound + 1e-14 * vB);
      CHECK(m.row_action_name(s.policy[0]) == "go");
      CHECK(s.lower[0] <= vA * (1 + 1e-15));
      CHECK(s.upper[0] >= vA * (1 - 1e-15));
    }
  }
}

TEST_CASE("every method finds the best closed-form policy of the recycling robot",
          "[solve][methods]") {
  for (double alpha : {0.2, 0.9}) {
    for (double beta : {0.3, 0.95}) {
      for (double gamma : {0.6, 0.95}) {
        problems::RecyclingRobotParams p;
        p.alpha = alpha, p.beta = beta, p.gamma = gamma;
        const Mdp m = problems::recycling_robot(p);
        double best_h = -1e300, best_l = -1e300;
        for (int h = 0; h < 2; ++h)
          for (int l = 0; l < 3; ++l) {
            auto [vh, vl] = robot_value(p, h, l);
            best_h = std::max(best_h, vh);
            best_l = std::max(best_l, vl);
          }
        for (const auto& method : solver_methods()) {
          SolveOptions o;
          o.epsilon = 1e-10;
          const Solution s = solve(m, method, o);
          INFO(to_string(method) << " alpha " << alpha << " beta " << beta << " gamma " << gamma);
          CHECK(std::abs(s.value[0] - best_h) <= s.error_bound + 1e-13);
          CHECK(std::abs(s.value[1] - best_l) <= s.error_bound + 1e-13);
        }
      }
    }
  }
}

// The honesty test. The reference V* is policy iteration with UMFPACK; it is itself exact only
// up to its own certified round-off δ_ref (≈ 1e-13 here), so "max |V − V*| ≤ error_bound" is
// checked as max |V − V_ref| ≤ error_bound + δ_ref, which is implied by the claim.
TEST_CASE("the certified bound of every method is honest on random MDPs", "[solve][methods]") {
  int models = 0;
  for (double gamma : {0.5, 0.9, 0.99, 0.999}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      mdptest::RandomMdpSpec spec;
      spec.states = 15 + static_cast<StateIndex>(seed * 7 % 60);
      spec.max_actions = 1 + static_cast<int>(seed % 4);
      spec.successors = 1 + static_cast<int>(seed % 5);
      spec.discount = gamma;
      spec.seed = seed;
      spec.terminals = seed % 3 == 0 ? 2 : 0;
      const Mdp m = mdptest::random_mdp(spec);
      ++models;
      SolveOptions ro;
      ro.epsilon = 1e-9;
      ro.evaluation = EvaluationMethod::direct;
      const Solution ref = solve(m, SolveMethod::policy_iteration, ro);
      REQUIRE(ref.error_bound <= 1e-9);
      const double eps = gamma < 0.995 ? 1e-9 : 1e-8;
      for (const auto& method : solver_methods()) {
        SolveOptions o;
        o.epsilon = eps;
        const Solution s = solve(m, method, o);
        INFO(to_string(method) << " gamma " << gamma << " seed " << seed);
        CHECK(s.error_bound <= eps);
        CHECK(max_diff(s.value, ref.value) <= s.error_bound + ref.error_bound);
        for (StateIndex x = 0; x < m.num_states(); ++x) {
          CHECK(s.lower[x] <= ref.value[x] + ref.error_bound);
          CHECK(s.upper[x] >= ref.value[x] - ref.error_bound);
        }
        // The returned policy is eps-optimal: its exact value is within eps of V*.
        const Evaluation ev = evaluate_policy(m, s.policy);
        double loss = 0;
        for (StateIndex x = 0; x < m.num_states(); ++x)
          loss = std::max(loss, ref.value[x] - ev.value[x]);
        CHECK(loss <= eps + ev.error_bound + ref.error_bound);
      }
    }
  }
  CHECK(models == 80);
}

TEST_CASE("every method agrees at epsilon 1e-10 on models full of ties", "[solve][methods]") {
  // Every action of a state is the same distribution with the same reward: all policies tie,
  // and policy iteration must still terminate.
  mdptest::RandomMdpSpec spec;
  spec.states = 40;
  spec.max_actions = 1;
  spec.discount = 0.95;
  const Mdp base = mdptest::random_mdp(spec);
  MdpData d = base.data();
  MdpData t;
  t.state_names = d.state_names;
  t.action_names = {"left", "right", "up"};
  t.state_rows.push_back(0);
  t.row_nonzeros.push_back(0);
  for (StateIndex s = 0; s < base.num_states(); ++s) {
    for (ActionIndex a = 0; a < 3; ++a) {
      const RowIndex k = base.row_begin(s);
      for (auto j = base.nz_begin(k); j < base.nz_end(k); ++j) {
        t.next_state.push_back(d.next_state[j]);
        t.probability.push_back(d.probability[j]);
        t.reward.push_back(d.reward[j]);
      }
      t.row_action.push_back(a);
      t.row_nonzeros.push_back(static_cast<NonzeroIndex>(t.next_state.size()));
    }
    t.state_rows.push_back(static_cast<RowIndex>(t.row_action.size()));
  }
  t.discount = 0.95;
  const Mdp m(std::move(t));
  SolveOptions o;
  o.epsilon = 1e-10;
  const Solution ref = solve(m, SolveMethod::policy_iteration, o);
  CHECK(ref.iterations <= 2);
  for (const auto& method : solver_methods()) {
    const Solution s = solve(m, method, o);
    INFO(to_string(method));
    CHECK(max_diff(s.value, ref.value) <= s.error_bound + ref.error_bound);
  }
}

TEST_CASE(
    "the LP reports strong duality and an occupancy measure that satisfies the flow "
    "equations",
    "[solve][lp]") {
  for (double gamma : {0.5, 0.9, 0.99}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      mdptest::RandomMdpSpec spec;
      spec.states = 40;
      spec.discount = gamma;
      spec.seed = seed;
      spec.terminals = seed == 3 ? 4 : 0;
      const Mdp m = mdptest::random_mdp(spec);
      SolveOptions o;
      o.epsilon = 1e-10;
      const Solution s = solve(m, SolveMethod::linear_programming, o);
      REQUIRE(s.lp.has_value());
      const LpReport& lp = *s.lp;
      INFO("gamma " << gamma << " seed " << seed);
      CHECK(lp.relative_duality_gap <= 1e-9);
      CHECK(lp.flow_residual <= 1e-9);
      CHECK(lp.lp_value_deviation <= 1e-7);
      // Independent checks of the dual: x >= 0; summing the flow equations over states gives
      // (1 - gamma) sum x = sum alpha = 1 when no state is terminal; and the primal objective
      // is the alpha-average of V*.
      double total = 0, avg = 0;
      for (double x : lp.occupancy) {
        CHECK(x >= 0.0);
        total += x;
      }
      if (m.num_terminal_states() == 0) CHECK(total * (1 - gamma) == Approx(1.0).epsilon(1e-9));
      for (StateIndex x = 0; x < m.num_states(); ++x) avg += lp.weights[x] * s.value[x];
      CHECK(lp.primal_objective == Approx(avg).epsilon(1e-9).margin(1e-9));
      CHECK(lp.dual_objective == Approx(avg).epsilon(1e-9).margin(1e-9));
      // Complementary slackness: a row with positive occupancy is an optimal action.
      const auto q = q_values(m, s.value);
      for (RowIndex k = 0; k < m.num_rows(); ++k)
        if (lp.occupancy[k] > 1e-7) CHECK(q[k] >= s.value[m.row_state(k)] - 1e-8);
    }
  }
}

TEST_CASE("the LP started from any policy's basis reaches the optimum; from an optimal one at once",
          "[solve][lp]") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    mdptest::RandomMdpSpec spec;
    spec.states = 60;
    spec.discount = 0.95;
    spec.seed = seed;
    spec.terminals = seed == 2 ? 5 : 0;
    const Mdp m = mdptest::random_mdp(spec);
    SolveOptions o;
    o.epsilon = 1e-10;
    const Solution ref = solve(m, SolveMethod::policy_iteration, o);
    // Three starts: the first row of every state (an arbitrary policy), the last row, and the
    // optimal policy itself. Each basis is dual feasible, so the dual simplex must end at the
    // same optimum; from the optimal basis it is also primal feasible: no pivot is needed.
    Policy first(static_cast<std::size_t>(m.num_states()), kNoRow), last = first;
    const Policy* starts[] = {&first, &last, &ref.policy};
    for (StateIndex x = 0; x < m.num_states(); ++x)
      if (!m.is_terminal(x)) first[x] = m.row_begin(x), last[x] = m.row_end(x) - 1;
    INFO("seed " << seed);
    for (const Policy* start : starts) {
      const LpResult lp = solve_lp(m, start);
      CHECK(lp.report.warm_start);
      CHECK(max_diff(lp.value, ref.value) <= 1e-8);
      CHECK(lp.report.relative_duality_gap <= 1e-9);
      if (start == &ref.policy) CHECK(lp.report.simplex_iterations == 0);
    }
    const LpResult cold = solve_lp(m);
    CHECK_FALSE(cold.report.warm_start);
    CHECK(max_diff(cold.value, ref.value) <= 1e-8);
    // What `solve` runs: started from a value-iteration estimate's greedy policy.
    const Solution s = solve(m, SolveMethod::linear_programming, o);
    REQUIRE(s.lp.has_value());
    CHECK(s.lp->warm_start);
    CHECK(s.lp->warm_start_sweeps >= 1);
    CHECK(s.lp->simplex_iterations <= cold.report.simplex_iterations);
  }
}

TEST_CASE("choose_method picks from the model's size and discount, and says why",
          "[solve][methods]") {
  mdptest::RandomMdpSpec spec;
  spec.states = 50;
  spec.discount = 0.95;
  const Mdp small = mdptest::random_mdp(spec);
  const MethodChoice c = choose_method(small);
  CHECK(c.method == SolveMethod::policy_iteration);
  CHECK_THAT(c.reason, Catch::Contains("50 states"));
  // γ = 0.1, rewards in [−1, 1]: γ/(1−γ)·γⁿ·span(r) < 1e-6 after about 7 sweeps — fewer than
  // one MPI step's 11, so value iteration.
  spec.discount = 0.1;
  CHECK(choose_method(mdptest::random_mdp(spec)).method == SolveMethod::value_iteration);
  spec.states = 20'000;
  spec.discount = 0.99;
  const MethodChoice big = choose_method(mdptest::random_mdp(spec));
  CHECK(big.method == SolveMethod::modified_policy_iteration);
  CHECK_THAT(big.reason, Catch::Contains("20000 states"));
}

TEST_CASE("every method stops at the iteration cap with a clear error", "[solve][methods]") {
  problems::RecyclingRobotParams p;
  p.gamma = 0.999;
  const Mdp m = problems::recycling_robot(p);
  for (const SolveMethod method : {SolveMethod::value_iteration, SolveMethod::gauss_seidel,
                                   SolveMethod::modified_policy_iteration}) {
    SolveOptions o;
    o.epsilon = 1e-9;
    o.max_iterations = 3;
    o.mpi_sweeps = 1;
    INFO(to_string(method));
    REQUIRE_THROWS_WITH(solve(m, method, o), Catch::Contains("iteration cap (3 ") &&
                                                 Catch::Contains("with error bound"));
  }
  // Policy iteration needs 2 improvement steps from the myopic policy here.
  mdptest::RandomMdpSpec spec;
  spec.states = 200;
  spec.discount = 0.99;
  const Mdp r = mdptest::random_mdp(spec);
  SolveOptions o;
  o.max_iterations = 1;
  REQUIRE_THROWS_WITH(solve(r, SolveMethod::policy_iteration, o),
                      Catch::Contains("iteration cap (1 improvement steps)"));
}

TEST_CASE("an epsilon below double precision is refused rather than faked", "[solve][methods]") {
  problems::RecyclingRobotParams p;
  p.gamma = 0.999;
  const Mdp m = problems::recycling_robot(p);
  for (const auto& method : solver_methods()) {
    SolveOptions o;
    o.epsilon = 1e-16;
    INFO(to_string(method));
    REQUIRE_THROWS_WITH(solve(m, method, o), Catch::Contains("below what double precision"));
  }
}

TEST_CASE("parse_solve_method rejects unknown methods and lists the known ones",
          "[solve][methods]") {
  REQUIRE_THROWS_AS(parse_solve_method("simplex"), InvalidArgument);
  REQUIRE_THROWS_WITH(parse_solve_method("simplex"), Catch::Contains("unknown method 'simplex'") &&
                                                         Catch::Contains("vi, gs, pi, mpi, lp"));
  for (const SolveMethod method : solver_methods())
    CHECK(parse_solve_method(to_string(method)) == method);
}

TEST_CASE("solve fills Q values on request", "[solve][methods]") {
  SolveOptions o;
  o.compute_q = true;
  o.epsilon = 1e-10;
  const Mdp m = stay_or_go(0.5);
  const Solution s = solve(m, SolveMethod::policy_iteration, o);
  REQUIRE(s.q.size() == 3);
  // Q(A, stay) = 1 + 0.5 V(A) = 1 + 0.5 (5 + 0.5 * 4) = 4.5; Q(A, go) = 7; Q(B, stay) = 4.
  CHECK(s.q[0] == Approx(4.5));
  CHECK(s.q[1] == Approx(7.0));
  CHECK(s.q[2] == Approx(4.0));
}

TEST_CASE("finite-horizon backward induction matches the hand computation", "[solve][horizon]") {
  // stay-or-go at gamma 1/2. With k steps to go: V_k(B) = 2 + V_{k-1}(B)/2 and
  // V_k(A) = max(1 + V_{k-1}(A)/2, 5 + V_{k-1}(B)/2): (A, B) = (5, 2), (6, 3), (6.5, 3.5).
  const Mdp m = stay_or_go(0.5);
  const FiniteHorizonSolution fh = finite_horizon(m, 3);
  REQUIRE(fh.value.size() == 4);
  REQUIRE(fh.policy.size() == 3);
  CHECK(fh.value[3] == std::vector<double>{0.0, 0.0});
  CHECK(fh.value[2] == std::vector<double>{5.0, 2.0});
  CHECK(fh.value[1] == std::vector<double>{6.0, 3.0});
  CHECK(fh.value[0] == std::vector<double>{6.5, 3.5});
  for (int t = 0; t < 3; ++t) CHECK(m.row_action_name(fh.policy[t][0]) == "go");
  CHECK(fh.error_bound < 1e-14);
  // A long horizon approaches the infinite-horizon value: |V_H - V*| <= gamma^H max|V*|.
  const FiniteHorizonSolution longer = finite_horizon(m, 60);
  CHECK(longer.value[0][0] == Approx(6.0 + 1.0).epsilon(1e-15));  // V*(A) = 5 + 0.5 * 4 = 7
  // Discount 1 is fine over a finite horizon: the gambler's-ruin walk of length 4 from the
  // middle costs 1 per step until absorbed; with 2 steps left from x2 the walk always takes both.
  MdpBuilder b;
  for (int i = 0; i <= 4; ++i) b.add_state("x" + std::to_string(i));
  const auto walk = b.add_action("walk");
  for (int i = 1; i < 4; ++i) {
    b.add_transition(i, walk, i - 1, 0.5, -1.0);
    b.add_transition(i, walk, i + 1, 0.5, -1.0);
  }
  b.set_terminal(0);
  b.set_terminal(4);
  b.set_discount(1.0);
  const Mdp walk_model = b.build();
  const FiniteHorizonSolution w = finite_horizon(walk_model, 2);
  CHECK(w.value[0][2] == -2.0);
  CHECK(w.value[0][1] == -1.5);  // one step, then absorbed with probability 1/2
  CHECK(w.policy[0][0] == kNoRow);
  CHECK_THROWS_AS(finite_horizon(m, -1), InvalidArgument);
}
