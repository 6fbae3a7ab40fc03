#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/policy_system.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

namespace {

// A: x -> {A 0.5, B 0.5} reward 1, z -> B reward 0; B: y -> A reward 2.
Mdp two_state(double gamma) {
  MdpBuilder b;
  b.add_state("A");
  b.add_state("B");
  const auto x = b.add_action("x"), z = b.add_action("z"), y = b.add_action("y");
  b.add_transition(0, x, 0, 0.5, 1.0);
  b.add_transition(0, x, 1, 0.5, 1.0);
  b.add_transition(0, z, 1, 1.0, 0.0);
  b.add_transition(1, y, 0, 1.0, 2.0);
  b.set_discount(gamma);
  return b.build();
}

// s0: go -> {s1 0.5, end 0.5} reward -1; s1: go -> s0 reward -2, loop -> s1 reward -1.
Mdp episodic() {
  MdpBuilder b;
  b.add_state("s0");
  b.add_state("s1");
  b.add_state("end");
  const auto go = b.add_action("go"), loop = b.add_action("loop");
  b.add_transition(0, go, 1, 0.5, -1.0);
  b.add_transition(0, go, 2, 0.5, -1.0);
  b.add_transition(1, go, 0, 1.0, -2.0);
  b.add_transition(1, loop, 1, 1.0, -1.0);
  b.set_terminal(2);
  b.set_discount(1.0);
  return b.build();
}

// Plain Jacobi iteration v <- r_pi + gamma P_pi v, an independent reference for gamma < 1.
std::vector<double> jacobi_reference(const Mdp& m, const Policy& p, int sweeps) {
  std::vector<double> v(m.num_states(), 0.0), w(v.size());
  for (int it = 0; it < sweeps; ++it) {
    for (StateIndex s = 0; s < m.num_states(); ++s) {
      if (p[s] == kNoRow) {
        w[s] = 0;
        continue;
      }
      double acc = 0;
      for (auto j = m.nz_begin(p[s]); j < m.nz_end(p[s]); ++j)
        acc += m.probabilities()[j] * v[m.next_states()[j]];
      w[s] = m.expected_rewards()[p[s]] + m.discount() * acc;
    }
    v.swap(w);
  }
  return v;
}

}  // namespace

TEST_CASE("policy evaluation of a deterministic policy matches the hand-solved 2x2 system",
          "[solve][evaluation]") {
  const Mdp m = two_state(0.9);
  // v_A = 1 + 0.9 (v_A + v_B)/2 and v_B = 2 + 0.9 v_A give v_A = 1.9 / 0.145.
  const double vA = 1.9 / 0.145, vB = 2.0 + 0.9 * vA;
  for (auto method : {EvaluationMethod::direct, EvaluationMethod::iterative}) {
    EvaluationOptions o;
    o.method = method;
    o.tolerance = 1e-12;
    const Evaluation ev = evaluate_policy(m, Policy{0, 2}, o);
    INFO(to_string(ev.method));
    CHECK(ev.method == method);
    CHECK(ev.error_bound <= 1e-12);
    CHECK(std::abs(ev.value[0] - vA) <= ev.error_bound + 4e-15 * vA);
    CHECK(std::abs(ev.value[1] - vB) <= ev.error_bound + 4e-15 * vB);
    CHECK(ev.inverse_norm <= 10.0 * (1 + 1e-12));
  }
}

TEST_CASE("policy evaluation of a stochastic policy matches the hand-solved 2x2 system",
          "[solve][evaluation]") {
  const Mdp m = two_state(0.9);
  // pi(x|A) = 1/4, pi(z|A) = 3/4: P_pi(A) = (1/8, 7/8), r_pi(A) = 1/4, so
  // v_A = 0.25 + 0.9 (v_A/8 + 7 v_B/8) with v_B = 2 + 0.9 v_A: v_A = 1.825 / 0.17875.
  const double vA = 1.825 / 0.17875, vB = 2.0 + 0.9 * vA;
  for (auto method : {EvaluationMethod::direct, EvaluationMethod::iterative}) {
    EvaluationOptions o;
    o.method = method;
    const Evaluation ev = evaluate_policy(m, StochasticPolicy{0.25, 0.75, 1.0}, o);
    CHECK(std::abs(ev.value[0] - vA) <= ev.error_bound + 4e-15 * vA);
    CHECK(std::abs(ev.value[1] - vB) <= ev.error_bound + 4e-15 * vB);
    CHECK(ev.error_bound <= 1e-10);
  }
  // The uniform policy is the stochastic policy (1/2, 1/2) in A.
  const Evaluation u = evaluate_policy(m, uniform_policy(m));
  // v_A = 0.5 + 0.9 (v_A/4 + 3 v_B/4), v_B = 2 + 0.9 v_A: v_A (1 - 0.225 - 0.6075) = 0.5 + 1.35.
  CHECK(u.value[0] == Approx(1.85 / 0.1675).epsilon(1e-13));
}

TEST_CASE("policy evaluation with discount 1 solves a proper policy and bounds its steps",
          "[solve][evaluation][ssp]") {
  const Mdp m = episodic();
  // v0 = -1 + v1/2, v1 = -2 + v0: v0 = -4, v1 = -6. Expected steps: t0 = 3, t1 = 4.
  for (auto method : {EvaluationMethod::direct, EvaluationMethod::iterative}) {
    EvaluationOptions o;
    o.method = method;
    const Evaluation ev = evaluate_policy(m, Policy{0, 1, kNoRow}, o);
    CHECK(std::abs(ev.value[0] + 4.0) <= ev.error_bound + 1e-15);
    CHECK(std::abs(ev.value[1] + 6.0) <= ev.error_bound + 1e-15);
    CHECK(ev.value[2] == 0.0);
    CHECK(ev.inverse_norm >= 4.0);
    CHECK(ev.inverse_norm <= 4.0 * 1.002);
    CHECK(ev.error_bound <= 1e-10);
  }
}

TEST_CASE("policy evaluation with discount 1 names the state where an improper policy loops",
          "[solve][evaluation][ssp]") {
  const Mdp m = episodic();
  REQUIRE_THROWS_AS(evaluate_policy(m, Policy{0, 2, kNoRow}), SolverError);
  REQUIRE_THROWS_WITH(evaluate_policy(m, Policy{0, 2, kNoRow}),
                      Catch::Contains("never reaches a terminal state from state 's0'") ||
                          Catch::Contains("from state 's1'"));
  REQUIRE_THROWS_WITH(evaluate_policy(m, Policy{0, 2, kNoRow}),
                      Catch::Contains("discount below 1"));
  // A stochastic policy that loops with probability 1/2 still terminates.
  const Evaluation ev = evaluate_policy(m, StochasticPolicy{1.0, 0.5, 0.5});
  // v1 = 0.5(-2 + v0) + 0.5(-1 + v1) => v1 = -3 + v0; v0 = -1 + v1/2 => v0 = -5, v1 = -8.
  CHECK(ev.value[0] == Approx(-5.0).epsilon(1e-13));
  CHECK(ev.value[1] == Approx(-8.0).epsilon(1e-13));
}

TEST_CASE("policy evaluation rejects invalid policies", "[solve][evaluation]") {
  const Mdp m = two_state(0.9);
  CHECK_THROWS_AS(evaluate_policy(m, Policy{2, 2}), InvalidArgument);
  CHECK_THROWS_AS(evaluate_policy(m, Policy{0}), InvalidArgument);
  CHECK_THROWS_AS(evaluate_policy(m, StochasticPolicy{0.5, 0.6, 1.0}), InvalidArgument);
}

TEST_CASE("direct and iterative policy evaluation agree within their certified bounds",
          "[solve][evaluation]") {
  for (double gamma : {0.5, 0.9, 0.99, 0.999}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      mdptest::RandomMdpSpec spec;
      spec.states = 60;
      spec.discount = gamma;
      spec.seed = seed;
      spec.terminals = seed % 2 ? 0 : 3;
      const Mdp m = mdptest::random_mdp(spec);
      const Policy p = first_action_policy(m);
      EvaluationOptions d, it;
      d.method = EvaluationMethod::direct;
      it.method = EvaluationMethod::iterative;
      it.tolerance = 1e-9;
      const Evaluation a = evaluate_policy(m, p, d), b = evaluate_policy(m, p, it);
      INFO("gamma " << gamma << " seed " << seed);
      CHECK(b.error_bound <= 1e-9);
      double diff = 0;
      for (StateIndex s = 0; s < m.num_states(); ++s)
        diff = std::max(diff, std::abs(a.value[s] - b.value[s]));
      CHECK(diff <= a.error_bound + b.error_bound);
      // The direct solution is at double precision: its bound is tiny relative to 1/(1-γ).
      CHECK(a.error_bound <= 1e-11 / (1 - gamma));
    }
  }
}

TEST_CASE("automatic policy evaluation switches to the iterative method when LU would fill in",
          "[solve][evaluation]") {
  // A random graph with 20 000 states: UMFPACK's own estimate of the factorisation is far over
  // the direct method's budget, so the matrix-free iterative method is chosen.
  mdptest::RandomMdpSpec spec;
  spec.states = 20000;
  spec.max_actions = 2;
  spec.discount = 0.9;
  spec.seed = 7;
  const Mdp m = mdptest::random_mdp(spec);
  const Policy p = first_action_policy(m);
  const Evaluation ev = evaluate_policy(m, p);
  CHECK(ev.method == EvaluationMethod::iterative);
  CHECK(ev.error_bound <= 1e-10);
  // Independent reference: 400 Jacobi sweeps leave an error below 0.9^400 * 10 < 1e-17.
  const auto ref = jacobi_reference(m, p, 400);
  double diff = 0;
  for (StateIndex s = 0; s < m.num_states(); ++s)
    diff = std::max(diff, std::abs(ev.value[s] - ref[s]));
  CHECK(diff <= ev.error_bound + 1e-13);
  // A small model is factorised.
  spec.states = 50;
  const Mdp small = mdptest::random_mdp(spec);
  CHECK(evaluate_policy(small, first_action_policy(small)).method == EvaluationMethod::direct);
}

TEST_CASE("a NaN in a candidate solution makes its residual bound infinite",
          "[solve][evaluation]") {
  // std::max(bound, NaN) is bound: without care a NaN value would certify itself. On a
  // 1000x1000 gridworld BiCGSTAB once returned a non-finite correction that was accepted so.
  const Mdp m = two_state(0.9);
  const PolicySystem sys(m, Policy{0, 2});
  const double vA = 1.9 / 0.145, vB = 2.0 + 0.9 * vA;
  CHECK(sys.residual_bound({vA, vB}, nullptr, false) < 1e-12);
  CHECK(std::isinf(sys.residual_bound({vA, std::nan("")}, nullptr, false)));
  CHECK(std::isinf(sys.residual_bound({std::nan(""), vB}, nullptr, false)));
  // A non-finite initial guess is ignored rather than propagated.
  EvaluationOptions o;
  o.method = EvaluationMethod::iterative;
  o.tolerance = 1e-10;
  const std::vector<double> guess{std::nan(""), 1.0};
  o.initial_guess = guess;
  const Evaluation ev = evaluate_policy(m, Policy{0, 2}, o);
  CHECK(std::abs(ev.value[0] - vA) <= ev.error_bound + 4e-15 * vA);
  CHECK(ev.error_bound <= 1e-10);
}
