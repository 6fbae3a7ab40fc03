// Discount 1: stochastic shortest paths, zero-reward end components, and the refusals.

#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/end_components.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/solve/ssp.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

namespace {

// The gambler's-ruin walk on 0..N: from 1..N-1 "walk" costs 1 and moves ±1 with probability
// 1/2; 0 and N are terminal. "wait" costs 1 and stays put (an improper action, value -inf).
Mdp ruin_walk(int N, bool with_wait) {
  MdpBuilder b;
  for (int i = 0; i <= N; ++i) b.add_state("x" + std::to_string(i));
  const auto walk = b.add_action("walk");
  const auto wait = b.add_action("wait");
  for (int i = 1; i < N; ++i) {
    b.add_transition(i, walk, i - 1, 0.5, -1.0);
    b.add_transition(i, walk, i + 1, 0.5, -1.0);
    if (with_wait) b.add_transition(i, wait, i, 1.0, -1.0);
  }
  b.set_terminal(0);
  b.set_terminal(N);
  b.set_discount(1.0);
  return b.build();
}

// concert.POMDP's underlying MDP, by hand from /work/shared/data/cassandra/concert.POMDP:
// discount 1; states interested, bored; T as in the file; R: tv -10 everywhere, radio -4 in
// state 1 (bored), nothing 0.
Mdp concert() {
  MdpBuilder b;
  b.add_state("interested");
  b.add_state("bored");
  const auto tv = b.add_action("tv"), radio = b.add_action("radio"),
             nothing = b.add_action("nothing");
  auto row = [&](StateIndex s, ActionIndex a, double p0, double r) {
    b.add_transition(s, a, 0, p0, r);
    b.add_transition(s, a, 1, 1 - p0, r);
  };
  row(0, tv, 0.9, -10);
  row(1, tv, 0.6, -10);
  row(0, radio, 0.8, 0);
  row(1, radio, 0.3, -4);
  row(0, nothing, 0.5, 0);
  row(1, nothing, 0.1, 0);
  b.set_discount(1.0);
  return b.build();
}

// A zero-reward component {a, b} (a <-> b for free) with an exit from b worth `exit_reward`,
// and a costly exit from a.
Mdp component_with_exit(double exit_reward) {
  MdpBuilder b;
  b.add_state("a");
  b.add_state("b");
  b.add_state("goal");
  const auto move = b.add_action("move"), leave = b.add_action("leave");
  b.add_transition(0, move, 1, 1.0, 0.0);
  b.add_transition(1, move, 0, 0.5, 0.0);
  b.add_transition(1, move, 1, 0.5, 0.0);
  b.add_transition(1, leave, 2, 1.0, exit_reward);
  b.add_transition(0, leave, 2, 1.0, -7.0);
  b.set_terminal(2);
  b.set_discount(1.0);
  return b.build();
}

SolveOptions tight() {
  SolveOptions o;
  o.epsilon = 1e-10;
  return o;
}

}  // namespace

TEST_CASE("discount 1: every method finds the gambler's-ruin durations", "[solve][ssp]") {
  const int N = 12;
  for (bool wait : {false, true}) {
    const Mdp m = ruin_walk(N, wait);
    for (const auto& method : solver_methods()) {
      SolveOptions o;
      o.epsilon = 1e-9;
      const Solution s = solve(m, method, o);
      INFO(to_string(method) << " wait " << wait);
      REQUIRE(s.total_reward.has_value());
      // The expected duration of the symmetric walk from i is i (N - i).
      for (int i = 0; i <= N; ++i)
        CHECK(std::abs(s.value[i] + i * (N - i)) <= s.error_bound + 1e-12);
      CHECK(s.error_bound <= 1e-9);
      for (int i = 1; i < N; ++i) CHECK(m.row_action_name(s.policy[i]) == "walk");
      // Max expected steps N^2/4 = 36 at the middle.
      CHECK(s.total_reward->max_expected_steps == Approx(36.0).epsilon(1e-3));
    }
  }
}

TEST_CASE("discount 1: concert's zero-reward component solves to V* = 0", "[solve][ssp]") {
  const Mdp m = concert();
  for (const auto& method : solver_methods()) {
    SolveOptions o;
    o.epsilon = 1e-10;
    const Solution s = solve(m, method, o);
    INFO(to_string(method));
    CHECK(s.value[0] == 0.0);
    CHECK(s.value[1] == 0.0);
    CHECK(s.error_bound <= 1e-10);
    REQUIRE(s.total_reward.has_value());
    REQUIRE(s.total_reward->zero_reward_components.size() == 1);
    CHECK(s.total_reward->zero_reward_components[0] == std::vector<StateIndex>{0, 1});
    // Staying forever at reward 0: a zero-reward row in each state (radio or nothing when
    // interested, nothing when bored).
    CHECK(m.expected_rewards()[s.policy[0]] == 0.0);
    CHECK(m.row_action_name(s.policy[1]) == "nothing");
  }
  // The optimal actions: Q(interested, radio) = Q(interested, nothing) = 0, Q(bored, nothing)
  // = 0; tv costs 10 and radio in bored costs 4.
  const auto best = optimal_actions(m, {0.0, 0.0}, 1e-12);
  CHECK(best[0].size() == 2);
  CHECK(best[1].size() == 1);
}

TEST_CASE("discount 1: leaving a zero-reward component through its best exit", "[solve][ssp]") {
  // Exit worth +3 from b: V*(a) = V*(b) = 3, a walks to b for free and b leaves.
  const Mdp m = component_with_exit(3.0);
  for (const auto& method : solver_methods()) {
    const Solution s = solve(m, method, tight());
    INFO(to_string(method));
    CHECK(s.value[0] == Approx(3.0).epsilon(1e-14));
    CHECK(s.value[1] == Approx(3.0).epsilon(1e-14));
    CHECK(m.row_action_name(s.policy[0]) == "move");
    CHECK(m.row_action_name(s.policy[1]) == "leave");
    // The lifted policy is proper in the original model, and its exact value is 3.
    const Evaluation ev = evaluate_policy(m, s.policy);
    CHECK(ev.value[0] == Approx(3.0).epsilon(1e-13));
  }
  // Exit worth -3: staying in the component forever (V* = 0) beats every exit.
  const Mdp n = component_with_exit(-3.0);
  const Solution s = solve(n, SolveMethod::policy_iteration, tight());
  CHECK(s.value[0] == 0.0);
  CHECK(s.value[1] == 0.0);
  CHECK(n.row_action_name(s.policy[0]) == "move");
  CHECK(n.row_action_name(s.policy[1]) == "move");
}

TEST_CASE("discount 1: a cycle that collects reward forever is refused", "[solve][ssp]") {
  MdpBuilder b;
  b.add_state("home");
  b.add_state("farm");
  b.add_state("end");
  const auto work = b.add_action("work"), quit = b.add_action("quit");
  b.add_transition(0, work, 1, 1.0, -1.0);
  b.add_transition(1, work, 0, 1.0, 2.0);  // the cycle home -> farm -> home gains 1 per lap
  b.add_transition(0, quit, 2, 1.0, 0.0);
  b.set_terminal(2);
  b.set_discount(1.0);
  const Mdp m = b.build();
  for (const auto& method : solver_methods()) {
    INFO(to_string(method));
    REQUIRE_THROWS_AS(solve(m, method), SolverError);
    REQUIRE_THROWS_WITH(solve(m, method),
                        Catch::Contains("state 'farm' under action 'work' can collect reward "
                                        "forever without terminating") &&
                            Catch::Contains("unbounded") && Catch::Contains("discount below 1"));
  }
}

TEST_CASE("discount 1: a mixed-sign cycle of negative average is solved, not refused",
          "[solve][ssp]") {
  // x -> y gains 1, y -> x loses 5: the lap loses 4, so the total reward is finite even though
  // a row inside the end component {x, y} has positive reward. V*(x) = 0 (quit), V*(y) = -5.
  MdpBuilder b;
  b.add_state("x");
  b.add_state("y");
  b.add_state("end");
  const auto go = b.add_action("go"), quit = b.add_action("quit");
  b.add_transition(0, go, 1, 1.0, 1.0);
  b.add_transition(1, go, 0, 1.0, -5.0);
  b.add_transition(0, quit, 2, 1.0, 0.0);
  b.set_terminal(2);
  b.set_discount(1.0);
  const Mdp m = b.build();
  for (const auto& method : solver_methods()) {
    const Solution s = solve(m, method, tight());
    INFO(to_string(method));
    CHECK(s.value[0] == Approx(0.0).margin(1e-12));
    CHECK(s.value[1] == Approx(-5.0).epsilon(1e-13));
  }
}

TEST_CASE("discount 1: a cycle whose rewards average zero but are not zero is refused",
          "[solve][ssp]") {
  MdpBuilder b;
  b.add_state("x");
  b.add_state("y");
  b.add_state("end");
  const auto go = b.add_action("go"), quit = b.add_action("quit");
  b.add_transition(0, go, 1, 1.0, 1.0);
  b.add_transition(1, go, 0, 1.0, -1.0);
  b.add_transition(0, quit, 2, 1.0, 0.0);
  b.set_terminal(2);
  b.set_discount(1.0);
  REQUIRE_THROWS_WITH(solve(b.build(), SolveMethod::policy_iteration),
                      Catch::Contains("averaging zero but not all zero"));
}

TEST_CASE("discount 1: a state that can never terminate is refused by name", "[solve][ssp]") {
  MdpBuilder b;
  b.add_state("start");
  b.add_state("trap");
  b.add_state("goal");
  const auto go = b.add_action("go"), fall = b.add_action("fall");
  b.add_transition(0, go, 2, 1.0, -1.0);
  b.add_transition(0, fall, 1, 1.0, -1.0);
  b.add_transition(1, go, 1, 1.0, -1.0);
  b.set_terminal(2);
  b.set_discount(1.0);
  const Mdp m = b.build();
  for (const auto& method : solver_methods()) {
    INFO(to_string(method));
    REQUIRE_THROWS_WITH(solve(m, method),
                        Catch::Contains("state 'trap' can never reach a terminal state"));
  }
  // No terminal state at all, negative rewards: refused, and the message says why.
  MdpBuilder c;
  c.add_state("only");
  c.add_transition(0, c.add_action("loop"), 0, 1.0, -1.0);
  c.set_discount(1.0);
  REQUIRE_THROWS_WITH(solve(c.build(), SolveMethod::value_iteration),
                      Catch::Contains("state 'only' can never reach a terminal state") &&
                          Catch::Contains("the model has no terminal state"));
}

TEST_CASE("discount 1: random models are solved by every method or refused by every method",
          "[solve][ssp]") {
  // Small models where only action 0 can exit, so end components form among the other actions;
  // most rows have reward exactly 0 (zero-reward components to collapse), and every fourth seed
  // has mostly positive rewards (positive cycles to refuse). The independent reference is the
  // discounted problem at gamma = 1 - 1e-7: V*_gamma tends to V* when the total reward is finite
  // and grows like g/(1 - gamma) when a cycle of average reward g > 0 exists.
  int solved = 0, refused = 0, collapsed = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    mdptest::RandomMdpSpec spec;
    spec.states = 6 + static_cast<StateIndex>(seed % 10);
    spec.discount = 1.0;
    spec.seed = seed;
    spec.terminals = 1;
    spec.exit_probability = 0.1;
    spec.exit_first_action_only = true;
    spec.vary_actions = false;
    spec.successors = 1 + static_cast<int>(seed % 2);
    spec.zero_reward_fraction = seed % 3 == 0 ? 0.0 : 0.7;
    spec.reward_low = seed % 4 == 1 ? -0.5 : -2.0;
    spec.reward_high = seed % 4 == 1 ? 1.0 : -0.1;
    const Mdp m = mdptest::random_mdp(spec);
    MdpData near = m.data();
    near.discount = 1.0 - 1e-7;
    const Mdp discounted(std::move(near));
    SolveOptions po;
    // The refused models' values are ~1e6 and certified only roughly; the solved ones are checked
    // against 1e-6 below.
    po.epsilon = 1e12;
    const Solution reference = solve(discounted, SolveMethod::policy_iteration, po);
    SolveOptions o;
    o.epsilon = 1e-9;
    Solution ref;
    INFO("seed " << seed);
    try {
      ref = solve(m, SolveMethod::policy_iteration, o);
    } catch (const SolverError& e) {
      ++refused;
      CHECK(std::string(e.what()).find("can collect reward forever") != std::string::npos);
      double vmax = 0;
      for (double v : reference.value) vmax = std::max(vmax, v);
      CHECK(vmax > 1e3);
      for (const auto& method : solver_methods()) CHECK_THROWS_AS(solve(m, method, o), SolverError);
      continue;
    }
    ++solved;
    CHECK(reference.error_bound <= 1e-6);
    collapsed += ref.total_reward->zero_reward_components.empty() ? 0 : 1;
    for (StateIndex x = 0; x < m.num_states(); ++x)
      CHECK(std::abs(ref.value[x] - reference.value[x]) <= 1e-3);
    for (const auto& method : solver_methods()) {
      const Solution s = solve(m, method, o);
      INFO(to_string(method));
      double d = 0;
      for (StateIndex x = 0; x < m.num_states(); ++x)
        d = std::max(d, std::abs(s.value[x] - ref.value[x]));
      CHECK(d <= s.error_bound + ref.error_bound);
      // The result satisfies the Bellman optimality equation of the original model.
      const auto q = q_values(m, s.value);
      for (StateIndex x = 0; x < m.num_states(); ++x) {
        if (m.is_terminal(x)) continue;
        double best = -1e300;
        for (RowIndex k = m.row_begin(x); k < m.row_end(x); ++k) best = std::max(best, q[k]);
        CHECK(std::abs(best - s.value[x]) <= 2 * s.error_bound + 1e-12);
      }
      // The lifted policy attains the value: evaluated in the original model (where it may
      // stay forever in a zero-reward component), each state gets V*.
      const auto steps = terminates_under(m, s.policy);
      for (StateIndex x = 0; x < m.num_states(); ++x)
        if (steps[x] && !m.is_terminal(x)) CHECK(q[s.policy[x]] == Approx(s.value[x]).margin(1e-9));
    }
  }
  // The mix the comments promise actually occurs.
  CHECK(refused >= 5);
  CHECK(solved >= 20);
  CHECK(collapsed >= 10);
}

TEST_CASE("maximal end components of a small hand-made graph", "[solve][ssp]") {
  // 0 <-> 1 (an end component), 2 -> {2, 3} and 3 -> 3 (only {3} is closed), 4 terminal.
  MdpBuilder b;
  b.add_states(5);
  const auto a = b.add_action("a"), c = b.add_action("c");
  b.add_transition(0, a, 1, 1.0, 0);
  b.add_transition(1, a, 0, 1.0, 0);
  b.add_transition(1, c, 4, 1.0, 0);
  b.add_transition(2, a, 2, 0.5, 0);
  b.add_transition(2, a, 3, 0.5, 0);
  b.add_transition(3, a, 3, 1.0, 0);
  b.set_terminal(4);
  b.set_discount(1.0);
  const Mdp m = b.build();
  const auto mecs = maximal_end_components(m, std::vector<char>(m.num_rows(), 1));
  REQUIRE(mecs.size() == 2);
  CHECK(mecs[0].states == std::vector<StateIndex>{0, 1});
  CHECK(mecs[0].rows.size() == 2);  // 1 -> 4 leaves
  CHECK(mecs[1].states == std::vector<StateIndex>{3});
  // The proper policy from the backward search: 1 leaves, 0 moves to 1; 2 and 3 cannot.
  REQUIRE_THROWS_WITH(proper_policy(m), Catch::Contains("state 's2'"));
}
