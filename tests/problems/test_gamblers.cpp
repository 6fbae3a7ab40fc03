// The gambler's problem (Sutton & Barto Example 4.3) against bold play, which Dubins and
// Savage proved optimal for a subfair coin, computed here by its own recursion.

#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "mdp/problems/gamblers.hpp"
#include "mdp/problems/registry.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;
using mdptest::state_named;

namespace {

// The probability that bold play (stake min(s, goal − s)) reaches the goal, as the fixed point
// of f(s) = p f(2s) for 2s ≤ goal and f(s) = p + (1 − p) f(2s − goal) above, f(0) = 0,
// f(goal) = 1 — iterated to convergence in long double; no MDP involved.
std::vector<long double> bold_play(int goal, long double p) {
  std::vector<long double> f(static_cast<std::size_t>(goal) + 1, 0.0L);
  f[goal] = 1.0L;
  for (int it = 0; it < 100000; ++it) {
    long double change = 0.0L;
    for (int s = 1; s < goal; ++s) {
      const long double next = 2 * s <= goal ? p * f[2 * s] : p + (1 - p) * f[2 * s - goal];
      change = std::max(change, std::fabs(next - f[s]));
      f[s] = next;
    }
    if (change < 1e-18L) break;
  }
  return f;
}

}  // namespace

TEST_CASE("gamblers: V* is bold play's success probability, V*(50) = 0.4", "[problems][gamblers]") {
  const Mdp m = problems::gamblers();
  CHECK(m.num_states() == 101);
  CHECK(m.num_terminal_states() == 2);
  CHECK(m.discount() == 1.0);
  // min(s, 100 − s) stakes in state s: 2 · (1 + ... + 49) + 50 rows.
  CHECK(m.num_rows() == 2 * (49 * 50 / 2) + 50);
  const auto v = mdptest::value_iteration_reference(m, 1e-15);
  const auto bold = bold_play(100, 0.4L);
  for (int s = 1; s < 100; ++s)
    CHECK(v[state_named(m, "capital" + std::to_string(s))] ==
          Approx(static_cast<double>(bold[s])).margin(1e-12));
  CHECK(v[state_named(m, "capital50")] == Approx(0.4).margin(1e-12));
  CHECK(v[state_named(m, "capital25")] == Approx(0.16).margin(1e-12));
  CHECK(v[state_named(m, "capital75")] == Approx(0.4 + 0.6 * 0.4).margin(1e-12));
}

TEST_CASE("gamblers: the set of optimal stakes, checked against bold play's values",
          "[problems][gamblers]") {
  const Mdp m = problems::gamblers();
  const auto v = mdptest::value_iteration_reference(m, 1e-15);
  const auto bold = bold_play(100, 0.4L);
  // Ties are exact in real arithmetic; 1e-9 separates them from the next-best stake (the
  // smallest real gap here is far larger, as the test of the sizes below shows).
  const double tol = 1e-9;
  std::size_t states_with_ties = 0;
  for (int s = 1; s < 100; ++s) {
    INFO("capital " << s);
    // The optimal stakes from bold play's values alone: argmax_a p f(s+a) + (1-p) f(s-a).
    std::vector<std::string> from_bold;
    long double best = -1;
    for (int a = 1; a <= std::min(s, 100 - s); ++a)
      best = std::max(best, 0.4L * bold[s + a] + 0.6L * bold[s - a]);
    long double runner_up_gap = 1;
    for (int a = 1; a <= std::min(s, 100 - s); ++a) {
      const long double q = 0.4L * bold[s + a] + 0.6L * bold[s - a];
      if (best - q <= 1e-15L)
        from_bold.push_back("stake" + std::to_string(a));
      else
        runner_up_gap = std::min(runner_up_gap, best - q);
    }
    std::sort(from_bold.begin(), from_bold.end());
    CHECK(runner_up_gap > 100 * tol);  // the tolerance cannot merge a real gap
    const auto from_model =
        mdptest::best_actions(m, v, state_named(m, "capital" + std::to_string(s)), tol);
    CHECK(from_model == from_bold);
    // Bold play is always optimal (Dubins & Savage), and at 50 it is the only optimal stake.
    const std::string bold_stake = "stake" + std::to_string(std::min(s, 100 - s));
    CHECK(std::find(from_model.begin(), from_model.end(), bold_stake) != from_model.end());
    states_with_ties += from_model.size() > 1;
  }
  CHECK(mdptest::best_actions(m, v, state_named(m, "capital50"), tol) ==
        std::vector<std::string>{"stake50"});
  // Figure 4.3's policy stakes 1 at capital 51 — optimal too, beside bold play's 49.
  const auto at51 = mdptest::best_actions(m, v, state_named(m, "capital51"), tol);
  CHECK(std::find(at51.begin(), at51.end(), "stake1") != at51.end());
  CHECK(std::find(at51.begin(), at51.end(), "stake49") != at51.end());
  // Many states have several optimal stakes (why published figures differ from each other).
  CHECK(states_with_ties > 20);
}

TEST_CASE("gamblers: parameters are validated", "[problems][gamblers][errors]") {
  CHECK_THROWS_WITH(problems::make_problem("gamblers:p_heads=1.5"),
                    Catch::Contains("p_heads must be a probability in [0, 1]"));
  CHECK_THROWS_WITH(problems::make_problem("gamblers:goal=1"),
                    Catch::Contains("goal must be between 2 and"));
  CHECK_THROWS_WITH(problems::make_problem("gamblers:goal=ten"),
                    Catch::Contains("'goal' must be an integer"));
  // A small goal: with goal 4 and p 0.25, V*(2) = 0.25 (stake 2), V*(1) = 0.0625, V*(3) = 0.4375.
  const auto p = problems::make_problem("gamblers:goal=4,p_heads=0.25");
  const auto v = mdptest::value_iteration_reference(p.mdp, 1e-15);
  CHECK(v[2] == Approx(0.25));
  CHECK(v[1] == Approx(0.0625));
  CHECK(v[3] == Approx(0.25 + 0.75 * 0.25));
}
