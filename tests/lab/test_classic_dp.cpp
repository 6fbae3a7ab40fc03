// The two exact dynamic-programming experiments: Figure 4.1 (policy evaluation sweeps on the
// 4×4 gridworld) and Figure 4.3 (value iteration on the gambler's problem). Everything here is
// exact, so every verdict must pass and the numbers are checked against hand computations.

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "lab/classic_support.hpp"
#include "mdp/lab/classic/gambler.hpp"
#include "mdp/lab/classic/policy_evaluation.hpp"
#include "mdp/model/error.hpp"

using mdptest::require_pass;

TEST_CASE("policy-evaluation reproduces Figure 4.1's tables and greedy policies",
          "[experiment][classic]") {
  const auto r = mdp::classic::policy_evaluation();
  mdptest::require_no_failure(r);
  for (const char* id : {"values-k-1", "values-k-2", "values-k-3", "values-k-10", "values-k-inf",
                         "greedy-k-3", "greedy-k-10", "greedy-k-inf"})
    require_pass(r, id);
  // k = 2 by hand: next to a corner, −1 + ¼(0 + v₁ + v₁ + v₁) = −1.75 (the book prints −1.7);
  // elsewhere −1 + ¼·4·(−1) = −2.
  const auto* k2 = r.find_table("k-2");
  REQUIRE(k2 != nullptr);
  CHECK(k2->rows[0][1].value == -1.75);
  CHECK(k2->rows[1][1].value == -2.0);
  // The converged values are the integers of the figure.
  const auto* inf = r.find_table("k-inf");
  REQUIRE(inf != nullptr);
  const double book[4][4] = {
      {0, -14, -20, -22}, {-14, -18, -20, -20}, {-20, -20, -18, -14}, {-22, -20, -14, 0}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) CHECK(inf->rows[i][j].value == Approx(book[i][j]).margin(1e-9));
  // After one sweep only the cells next to a terminal corner have a preferred move (towards it).
  const auto* k1 = r.find_table("k-1");
  REQUIRE(k1 != nullptr);
  CHECK(k1->rows[0][5].text == "←");
  CHECK(k1->rows[1][4].text == "↑");
  CHECK(k1->rows[1][5].text == "←↓→↑");
  // Before the third sweep the greedy policy is not yet optimal (the book's point).
  CHECK(mdptest::check(r, "greedy-k-2").measured != "optimal");
  CHECK_THROWS_AS(mdp::classic::policy_evaluation(mdptest::runs(5)), mdp::InvalidArgument);
}

TEST_CASE("gambler reproduces Figure 4.3 with bold play's closed-form values",
          "[experiment][classic]") {
  const auto r = mdp::classic::gambler();
  mdptest::require_no_failure(r);
  for (const char* id :
       {"v-25", "v-50", "v-75", "vi-vs-exact", "bold-value", "bold-optimal", "policy-peaks"})
    require_pass(r, id);
  // Sweep 1 in place from V = 0, by hand: below 50 every capital a stake can reach upwards is
  // still 0, and the lower ones were just swept to 0, so V = 0; from 50 on, the bold stake wins
  // (0.4) or falls to 2s − 100, already swept: V₁(s) = 0.4 + 0.6·V₁(2s − 100). (A smaller stake
  // a gives 0.6·V₁(s − a) at most, never more.)
  const std::function<double(int)> sweep1 = [&](int s) {
    return s < 50 ? 0.0 : 0.4 + 0.6 * sweep1(2 * s - 100);
  };
  const auto* t = r.find_table("values");
  REQUIRE(t != nullptr);
  for (const auto& row : t->rows) {
    const int s = static_cast<int>(row[0].value);
    INFO("capital " << s);
    CHECK(row[1].value == Approx(sweep1(s)).margin(1e-15));
  }
  // Bold play from 10: 0.4·V(20) = 0.4²·V(40) = 0.4³·V(80) = 0.4³(0.4 + 0.6·V(60)) …; the
  // solver's value must satisfy that recursion: V(10) = 0.4³·V(80).
  const auto at = [&](int s) {
    for (const auto& row : t->rows)
      if (static_cast<int>(row[0].value) == s) return row[row.size() - 2].value;
    return std::nan("");
  };
  CHECK(at(10) == Approx(0.4 * 0.4 * 0.4 * at(80)).epsilon(1e-12));
}
