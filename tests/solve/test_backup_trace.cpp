// The written-out backups of value and policy iteration: hand-computed sweeps of the recycling
// robot, a hand-solved 2×2 evaluation system, and agreement with the solvers themselves.

#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/model/error.hpp"
#include "mdp/problems/recycling_robot.hpp"
#include "mdp/solve/backup_trace.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

namespace {

// The defaults α 0.9, β 0.6, r_search 2, r_wait 1, r_rescue −3, γ 0.9. States high = 0,
// low = 1; rows: high {search, wait}, low {search, wait, recharge}.
constexpr StateIndex kHigh = 0, kLow = 1;

double q_of(const StateBackup& b, const Mdp& m, const std::string& action) {
  for (const auto& a : b.actions)
    if (m.row_action_name(a.row) == action) return a.q;
  FAIL("no action " << action);
  return 0.0;
}

// Σ p·(r + γV(s')) from the written-out terms: the form the walkthrough prints.
double sum_of_terms(const ActionBackup& a, double gamma) {
  double s = 0.0;
  for (const auto& t : a.terms) s += t.probability * (t.reward + gamma * t.next_value);
  return s;
}

}  // namespace

TEST_CASE("value iteration trace of the recycling robot matches hand-computed sweeps",
          "[solve][trace]") {
  const Mdp m = problems::recycling_robot();
  const ValueIterationTrace t = trace_value_iteration(m);
  REQUIRE(t.sweeps.size() >= 3);

  // Sweep 1 from V = 0: Q(high, search) = 0.9·(2 + 0) + 0.1·(2 + 0) = 2, Q(high, wait) = 1;
  // Q(low, search) = 0.4·(−3 + 0) + 0.6·(2 + 0) = 0, Q(low, wait) = 1, Q(low, recharge) = 0.
  const auto& s1 = t.sweeps[0];
  CHECK(s1.before == std::vector<double>{0.0, 0.0});
  CHECK(q_of(s1.backups[kHigh], m, "search") == Approx(2.0));
  CHECK(q_of(s1.backups[kHigh], m, "wait") == Approx(1.0));
  CHECK(q_of(s1.backups[kLow], m, "search") == Approx(0.0).margin(1e-15));
  CHECK(q_of(s1.backups[kLow], m, "wait") == Approx(1.0));
  CHECK(q_of(s1.backups[kLow], m, "recharge") == Approx(0.0).margin(1e-15));
  CHECK(s1.after[kHigh] == Approx(2.0));
  CHECK(s1.after[kLow] == Approx(1.0));
  CHECK(m.row_action_name(s1.backups[kHigh].best_row) == "search");
  CHECK(m.row_action_name(s1.backups[kLow].best_row) == "wait");
  // The terms of Q(low, search): to high with p 0.4 and reward −3, to low with 0.6 and 2.
  const auto& low_search = s1.backups[kLow].actions[0];
  REQUIRE(low_search.terms.size() == 2);
  CHECK(low_search.terms[0].next == kHigh);
  CHECK(low_search.terms[0].probability == Approx(0.4));
  CHECK(low_search.terms[0].reward == -3.0);
  CHECK(low_search.terms[1].probability == Approx(0.6));
  CHECK(low_search.terms[1].reward == 2.0);
  // Δ = (2, 1): span 1.
  CHECK(s1.delta_min == Approx(1.0));
  CHECK(s1.delta_max == Approx(2.0));

  // Sweep 2 from (2, 1): Q(high, search) = 2 + 0.9·(0.9·2 + 0.1·1) = 3.71,
  // Q(high, wait) = 1 + 0.9·2 = 2.8; Q(low, search) = 0 + 0.9·(0.4·2 + 0.6·1) = 1.26,
  // Q(low, wait) = 1 + 0.9·1 = 1.9, Q(low, recharge) = 0.9·2 = 1.8.
  const auto& s2 = t.sweeps[1];
  CHECK(q_of(s2.backups[kHigh], m, "search") == Approx(3.71));
  CHECK(q_of(s2.backups[kHigh], m, "wait") == Approx(2.8));
  CHECK(q_of(s2.backups[kLow], m, "search") == Approx(1.26));
  CHECK(q_of(s2.backups[kLow], m, "wait") == Approx(1.9));
  CHECK(q_of(s2.backups[kLow], m, "recharge") == Approx(1.8));
  CHECK(s2.after == std::vector<double>{s2.backups[0].value, s2.backups[1].value});

  // Sweep 3 from (3.71, 1.9): recharging takes over in low, 0.9·3.71 = 3.339 against
  // wait 1 + 0.9·1.9 = 2.71 and search 0.9·(0.4·3.71 + 0.6·1.9) = 2.3616.
  const auto& s3 = t.sweeps[2];
  CHECK(q_of(s3.backups[kHigh], m, "search") == Approx(2 + 0.9 * (0.9 * 3.71 + 0.1 * 1.9)));
  CHECK(q_of(s3.backups[kLow], m, "recharge") == Approx(3.339));
  CHECK(q_of(s3.backups[kLow], m, "search") == Approx(2.3616));
  CHECK(m.row_action_name(s3.backups[kLow].best_row) == "recharge");

  // The certified end: V* = (2/0.109, 1.8/0.109) solves v(high) = 2 + 0.9(0.9 v(high) +
  // 0.1 v(low)), v(low) = 0.9 v(high) (search in high, recharge in low).
  const double vh = 2.0 / 0.109, vl = 1.8 / 0.109;
  const Solution& sol = t.solution;
  CHECK(std::abs(sol.value[kHigh] - vh) <= sol.error_bound + 1e-12);
  CHECK(std::abs(sol.value[kLow] - vl) <= sol.error_bound + 1e-12);
  CHECK(sol.lower[kHigh] <= vh);
  CHECK(vh <= sol.upper[kHigh]);
  CHECK(sol.error_bound <= t.epsilon);
  CHECK(t.threshold == Approx(1e-6 * 0.1 / 0.9));
  CHECK(t.sweeps.back().stops);
  for (std::size_t n = 0; n + 1 < t.sweeps.size(); ++n) CHECK_FALSE(t.sweeps[n].stops);
  // The bounds as the walkthrough states them: v_N + γ/(1−γ)·min Δ − allowance, etc.
  const auto& last = t.sweeps.back();
  const double c = 0.9 / 0.1;
  CHECK(sol.lower[kHigh] == Approx(last.after[kHigh] + c * last.delta_min - t.rounding_allowance));
  CHECK(sol.upper[kLow] == Approx(last.after[kLow] + c * last.delta_max + t.rounding_allowance));
  CHECK(t.rounding_allowance > 0.0);
  CHECK(t.rounding_allowance < 1e-12);
}

TEST_CASE("value iteration trace replays the solver exactly", "[solve][trace]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    mdptest::RandomMdpSpec spec;
    spec.states = 12;
    spec.successors = 4;
    spec.discount = 0.95;
    spec.seed = seed;
    const Mdp m = mdptest::random_mdp(spec);
    SolveOptions o;
    o.epsilon = 1e-4;
    const Solution ref = value_iteration(m, o);
    const ValueIterationTrace t = trace_value_iteration(m, o);
    REQUIRE(static_cast<std::int64_t>(t.sweeps.size()) == ref.iterations);
    CHECK(t.solution.value == ref.value);
    CHECK(t.solution.error_bound == ref.error_bound);
    CHECK(t.solution.policy == ref.policy);
    for (const auto& sw : t.sweeps) {
      CHECK(sw.record.span == sw.delta_max - sw.delta_min);
      for (StateIndex s = 0; s < m.num_states(); ++s) {
        const StateBackup& b = sw.backups[static_cast<std::size_t>(s)];
        CHECK(b.value == sw.after[static_cast<std::size_t>(s)]);  // bit for bit
        for (const auto& a : b.actions) CHECK(sum_of_terms(a, m.discount()) == Approx(a.q));
      }
    }
    // The greedy policy of the last sweep is the solver's.
    for (StateIndex s = 0; s < m.num_states(); ++s)
      CHECK(t.sweeps.back().backups[static_cast<std::size_t>(s)].best_row ==
            ref.policy[static_cast<std::size_t>(s)]);
  }
}

TEST_CASE("policy iteration trace solves the hand-written 2x2 system first", "[solve][trace]") {
  const Mdp m = problems::recycling_robot();
  const PolicyIterationTrace t = trace_policy_iteration(m);
  // The initial policy is greedy for v = 0: search in high (2 > 1), wait in low (1 > 0).
  REQUIRE(t.steps.size() == 2);
  const auto& e1 = t.steps[0];
  CHECK(m.row_action_name(e1.policy[kHigh]) == "search");
  CHECK(m.row_action_name(e1.policy[kLow]) == "wait");
  // (I − γP_π)v = r_π:  0.19 v(high) − 0.09 v(low) = 2,  0.1 v(low) = 1.
  REQUIRE(e1.system.size() == 2);
  REQUIRE(e1.system[kHigh].coefficients.size() == 2);
  CHECK(e1.system[kHigh].coefficients[0].first == kHigh);
  CHECK(e1.system[kHigh].coefficients[0].second == Approx(0.19));
  CHECK(e1.system[kHigh].coefficients[1].first == kLow);
  CHECK(e1.system[kHigh].coefficients[1].second == Approx(-0.09));
  CHECK(e1.system[kHigh].rhs == 2.0);
  REQUIRE(e1.system[kLow].coefficients.size() == 1);
  CHECK(e1.system[kLow].coefficients[0].second == Approx(0.1));
  CHECK(e1.system[kLow].rhs == 1.0);
  // By hand: v(low) = 1/0.1 = 10, v(high) = (2 + 0.09·10)/0.19 = 2.9/0.19.
  CHECK(e1.evaluation.value[kLow] == Approx(10.0).epsilon(1e-14));
  CHECK(e1.evaluation.value[kHigh] == Approx(2.9 / 0.19).epsilon(1e-14));
  CHECK(e1.evaluation.error_bound < 1e-12);
  // Improvement: in low, recharge 0.9·15.263 = 13.737 beats wait 1 + 0.9·10 = 10 and search
  // 0.9·(0.4·15.263 + 0.6·10) = 10.894; high keeps search (15.263 > 1 + 0.9·15.263 = 14.737).
  CHECK(q_of(e1.backups[kLow], m, "recharge") == Approx(0.9 * 2.9 / 0.19));
  CHECK(q_of(e1.backups[kLow], m, "wait") == Approx(10.0));
  CHECK(q_of(e1.backups[kLow], m, "search") == Approx(0.9 * (0.4 * 2.9 / 0.19 + 6.0)));
  CHECK(q_of(e1.backups[kHigh], m, "wait") == Approx(1.0 + 0.9 * 2.9 / 0.19));
  CHECK(e1.changed == std::vector<StateIndex>{kLow});
  CHECK(m.row_action_name(e1.improved[kLow]) == "recharge");

  // Step 2: v = (2/0.109, 1.8/0.109), and nothing changes.
  const auto& e2 = t.steps[1];
  CHECK(e2.evaluation.value[kHigh] == Approx(2.0 / 0.109).epsilon(1e-14));
  CHECK(e2.evaluation.value[kLow] == Approx(1.8 / 0.109).epsilon(1e-14));
  CHECK(e2.changed.empty());
  CHECK(t.solution.value == e2.evaluation.value);
  CHECK(t.solution.error_bound < 1e-10);
}

TEST_CASE("policy iteration trace replays the solver exactly", "[solve][trace]") {
  for (std::uint64_t seed : {4u, 5u, 6u}) {
    mdptest::RandomMdpSpec spec;
    spec.states = 15;
    spec.max_actions = 4;
    spec.seed = seed;
    const Mdp m = mdptest::random_mdp(spec);
    SolveOptions o;
    o.evaluation = EvaluationMethod::direct;
    const Solution ref = policy_iteration(m, o);
    const PolicyIterationTrace t = trace_policy_iteration(m, o);
    REQUIRE(static_cast<std::int64_t>(t.steps.size()) == ref.iterations);
    CHECK(t.solution.value == ref.value);
    CHECK(t.steps.back().policy == ref.policy);
    CHECK(t.steps.back().changed.empty());
    for (std::size_t n = 0; n + 1 < t.steps.size(); ++n) {
      CHECK_FALSE(t.steps[n].changed.empty());
      CHECK(t.steps[n + 1].policy == t.steps[n].improved);
    }
    // Each written-out system is the policy's: its solution satisfies every equation.
    for (const auto& st : t.steps)
      for (const auto& eq : st.system) {
        double lhs = 0.0;
        for (const auto& [col, c] : eq.coefficients)
          lhs += c * st.evaluation.value[static_cast<std::size_t>(col)];
        CHECK(lhs == Approx(eq.rhs).margin(1e-9));
      }
  }
}

TEST_CASE("policy iteration trace refuses discount 1", "[solve][trace]") {
  problems::RecyclingRobotParams p;
  p.gamma = 1.0;
  CHECK_THROWS_AS(trace_policy_iteration(problems::recycling_robot(p)), InvalidArgument);
  CHECK_THROWS_AS(trace_value_iteration(problems::recycling_robot(p)), SolverError);
}
