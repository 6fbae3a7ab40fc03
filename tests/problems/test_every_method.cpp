// Every problem of the library solves with every method of the exact solver suite, and the
// methods agree within their certified bounds; the undiscounted problems also match the book's
// numbers through the suite (not only through the tests' own dynamic programming).

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "mdp/model/policy.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;
using mdptest::state_named;

namespace {

// Every problem at its defaults, every gridworld preset, and the options that change the
// structure (king's moves, stochastic wind, the Exercise 4.7 rental, the 19-state walk).
std::vector<std::string> specs() {
  std::vector<std::string> out;
  for (const auto& p : problems::list_problems()) out.push_back(p.name);
  for (const char* s :
       {"gridworld:map=sb-4.1", "gridworld:map=frozenlake-4x4", "gridworld:map=frozenlake-8x8",
        "gridworld:map=dyna-maze", "windy-gridworld:king=true,stay=true,stochastic=true",
        "car-rental:variant=ex4.7", "random-walk:states=19"})
    out.push_back(s);
  return out;
}

// The linear program of Jack's car rental (441 states, 2.1·10⁶ transitions) and of the default
// random MDP takes Clp 20–75 s on the 2-core test machine, too long for the suite: there the
// LP runs on a smaller instance of the same problem (and the hidden test below runs the
// defaults on request: mdplab_tests "[.lp-defaults]").
bool lp_too_slow(const std::string& spec) {
  return spec.rfind("car-rental", 0) == 0 || spec == "random" || spec == "tank-duel";
}

void solve_with_every_method(const std::string& spec, bool full_lp) {
  {
    const auto p = problems::make_problem(spec);
    const Mdp& m = p.mdp;
    SolveOptions o;
    o.epsilon = 1e-8;
    o.record_trace = false;
    std::vector<Solution> sols;
    for (const SolveMethod method : solver_methods()) {
      INFO(spec << " with " << to_string(method));
      if (method == SolveMethod::linear_programming && !full_lp && lp_too_slow(spec)) continue;
      Solution s = solve(m, method, o);
      CHECK_FALSE(s.partial);
      CHECK(s.error_bound <= o.epsilon);
      REQUIRE(s.value.size() == static_cast<std::size_t>(m.num_states()));
      validate_policy(m, s.policy);
      sols.push_back(std::move(s));
    }
    // Pairwise agreement within the two certified bounds (plus rounding).
    for (std::size_t i = 0; i < sols.size(); ++i)
      for (std::size_t j = i + 1; j < sols.size(); ++j) {
        INFO(spec << ": " << to_string(sols[i].method) << " vs " << to_string(sols[j].method));
        double diff = 0.0, scale = 1.0;
        for (StateIndex s = 0; s < m.num_states(); ++s) {
          diff = std::max(diff, std::abs(sols[i].value[s] - sols[j].value[s]));
          scale = std::max(scale, std::abs(sols[i].value[s]));
        }
        CHECK(diff <= sols[i].error_bound + sols[j].error_bound + 1e-12 * scale);
      }
    // Each method's policy is optimal: its exact value matches V* within the bounds.
    for (const auto& s : sols) {
      INFO(spec << ": the policy of " << to_string(s.method));
      const Evaluation e = evaluate_policy(m, s.policy);
      double gap = 0.0, scale = 1.0;
      for (StateIndex st = 0; st < m.num_states(); ++st) {
        gap = std::max(gap, sols[2].value[st] - e.value[st]);
        scale = std::max(scale, std::abs(e.value[st]));
      }
      CHECK(gap <= 4 * o.epsilon + e.error_bound + 1e-10 * scale);
    }
  }
}

}  // namespace

TEST_CASE("every problem solves with vi gs pi mpi and lp and they agree", "[problems][solvers]") {
  const auto methods = solver_methods();
  for (const char* m : {"vi", "gs", "pi", "mpi", "lp"})
    REQUIRE(std::find(methods.begin(), methods.end(), parse_solve_method(m)) != methods.end());
  for (const auto& spec : specs()) solve_with_every_method(spec, false);
  // The LP where the defaults are too slow: the same problems, smaller.
  for (const char* spec :
       {"car-rental:max_cars=8,max_move=3", "car-rental:variant=ex4.7,max_cars=8",
        "random:states=200", "tank-duel:hp=1"})
    solve_with_every_method(spec, true);
}

TEST_CASE("the LP solves the slow defaults too", "[.lp-defaults]") {
  for (const char* spec : {"car-rental", "car-rental:variant=ex4.7", "random"})
    solve_with_every_method(spec, true);
}

TEST_CASE("the undiscounted problems through the solver suite", "[problems][solvers]") {
  SolveOptions o;
  o.epsilon = 1e-9;
  // Figure 4.1, k = ∞, through exact policy evaluation of the random policy.
  {
    const auto p = problems::make_problem("gridworld:map=sb-4.1");
    const Evaluation e = evaluate_policy(p.mdp, uniform_policy(p.mdp));
    CHECK(e.value[state_named(p.mdp, "r0c3")] == Approx(-22.0).margin(1e-9));
    CHECK(e.value[state_named(p.mdp, "r1c1")] == Approx(-18.0).margin(1e-9));
  }
  // Figure 3.2 through the suite's evaluation.
  {
    const auto p = problems::make_problem("gridworld:map=sb-3.5");
    const Evaluation e = evaluate_policy(p.mdp, uniform_policy(p.mdp));
    CHECK(e.value[state_named(p.mdp, "r0c1")] == Approx(8.8).margin(0.05));
    CHECK(e.value[state_named(p.mdp, "r4c4")] == Approx(-2.0).margin(0.05));
  }
  {
    const auto p = problems::make_problem("cliff-walk");
    const Solution s = solve(p.mdp, SolveMethod::policy_iteration, o);
    CHECK(s.value[state_named(p.mdp, "r3c0")] == Approx(-13.0).margin(1e-8));
  }
  {
    const auto p = problems::make_problem("windy-gridworld");
    const Solution s = solve(p.mdp, SolveMethod::value_iteration, o);
    CHECK(s.value[state_named(p.mdp, "r3c0")] == Approx(-15.0).margin(1e-8));
  }
  {
    const auto p = problems::make_problem("gamblers");
    const Solution s = solve(p.mdp, SolveMethod::linear_programming, o);
    CHECK(s.value[state_named(p.mdp, "capital50")] == Approx(0.4).margin(1e-8));
    // mdp::optimal_actions with the certified tolerance finds the tie at capital 51.
    const auto opt =
        optimal_actions(p.mdp, s.value, optimal_action_tolerance(s.value, s.error_bound));
    std::vector<std::string> at51;
    for (RowIndex k : opt[state_named(p.mdp, "capital51")])
      at51.push_back(p.mdp.row_action_name(k));
    CHECK(std::find(at51.begin(), at51.end(), "stake1") != at51.end());
    CHECK(std::find(at51.begin(), at51.end(), "stake49") != at51.end());
  }
  {
    const auto p = problems::make_problem("random-walk");
    const Solution s = solve(p.mdp, SolveMethod::policy_iteration, o);
    CHECK(s.value[state_named(p.mdp, "C")] == Approx(0.5).margin(1e-8));
  }
  {
    // Blackjack's V* against the tests' own dynamic programming.
    const auto p = problems::make_problem("blackjack");
    const Solution s = solve(p.mdp, SolveMethod::policy_iteration, o);
    const auto ref = mdptest::value_iteration_reference(p.mdp, 1e-15);
    for (StateIndex st = 0; st < p.mdp.num_states(); ++st)
      CHECK(s.value[st] == Approx(ref[st]).margin(1e-8));
  }
}
