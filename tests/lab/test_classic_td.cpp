// The prediction experiments on the random walks: Example 6.2 (td-vs-mc), Figure 7.2 (n-step)
// and Figures 12.3/12.6/12.8 (td-lambda), with reduced run counts where the book's take long.
//
// Tolerances: every statistical verdict of these experiments allows 3 standard errors of the
// difference between our mean (over the runs given here) and the book's (over its 100 runs,
// assuming the same per-run spread), plus the precision to which the figure can be read
// (±0.02 on Figures 7.2 and 12.3's axes). Three standard errors leave a 0.3% chance of a false
// alarm per row when the implementation and the reading are right; with fewer runs here the
// tolerance widens as 1/√runs, so the test stays as honest as the full run. Exact rows (true
// values, the error at α = 0, the first episode's single change) must hold to rounding.

#include <algorithm>
#include <catch2/catch.hpp>

#include "lab/classic_support.hpp"
#include "mdp/lab/classic/n_step.hpp"
#include "mdp/lab/classic/td_lambda.hpp"
#include "mdp/lab/classic/td_vs_mc.hpp"

using mdptest::require_pass;

TEST_CASE("td-vs-mc reproduces Example 6.2 with the book's 100 runs", "[experiment][classic]") {
  const auto r = mdp::classic::td_vs_mc(mdptest::runs(100, 0));
  // "Goes down, then up" for TD α = 0.15 is about 3 SE at 100 runs: it may be inconclusive
  // here, but must not be contradicted.
  mdptest::require_no_failure(r);
  for (const char* id : {"true-values", "rms-episode-0", "first-episode", "td-better-10",
                         "td-better-25", "td-better-50", "td-better-100"})
    require_pass(r, id);
  const auto* plot = r.find_plot("rms-vs-episodes");
  REQUIRE(plot != nullptr);
  REQUIRE(plot->curves.size() == 7);
  for (const auto& c : plot->curves) REQUIRE(c.y.size() == 101);
  // Constant-α MC with the smallest α learns slowest: its error stays highest at episode 25.
  const auto& mc01 = plot->curves[3];
  for (const auto& c : plot->curves) CHECK(c.y[25] <= mc01.y[25]);
}

TEST_CASE("td-vs-mc gives the same numbers for any thread count", "[experiment][classic]") {
  const auto a = mdp::classic::td_vs_mc(mdptest::runs(30, 5, 1));
  const auto b = mdp::classic::td_vs_mc(mdptest::runs(30, 5, 2));
  REQUIRE(a.checks.size() == b.checks.size());
  for (std::size_t i = 0; i < a.checks.size(); ++i)
    CHECK(a.checks[i].measured == b.checks[i].measured);
  REQUIRE(a.plots.size() == b.plots.size());
  for (std::size_t p = 0; p < a.plots.size(); ++p)
    for (std::size_t c = 0; c < a.plots[p].curves.size(); ++c)
      CHECK(a.plots[p].curves[c].y == b.plots[p].curves[c].y);
}

TEST_CASE("n-step reproduces Figure 7.2 with 50 runs per point", "[experiment][classic]") {
  const auto r = mdp::classic::n_step(mdptest::runs(50, 0));
  mdptest::require_no_failure(r);
  for (const char* id : {"true-values", "alpha-0", "lowest-error", "lowest-n", "intermediate-n"})
    require_pass(r, id);
  const auto* plot = r.find_plot("error-vs-alpha");
  REQUIRE(plot != nullptr);
  REQUIRE(plot->curves.size() == 10);
  // n = 1 is TD(0): at α = 1 every visit copies the next estimate, so after the first episode
  // only the state next to the end the walk left by has moved (to ±1); the error stays far
  // above the best n's. And large n at large α diverge from the truth (off the figure's top).
  const auto& n1 = plot->curves.front();
  const auto& n512 = plot->curves.back();
  CHECK(n1.y.back() > 0.35);
  CHECK(n512.y.back() > 0.55);
}

TEST_CASE("td-lambda reproduces Figures 12.3 12.6 and 12.8 with 40 runs per point",
          "[experiment][classic]") {
  const auto r = mdp::classic::td_lambda(mdptest::runs(40, 0));
  mdptest::require_no_failure(r);
  for (const char* id : {"alpha-0", "offline-lowest", "offline-lowest-lambda", "offline-vs-n-step",
                         "td-lambda-low-alpha", "td-lambda-high-alpha"})
    require_pass(r, id);
  // The three families and n-step TD for comparison.
  CHECK(r.find_plot("offline-lambda-return") != nullptr);
  CHECK(r.find_plot("td-lambda") != nullptr);
  CHECK(r.find_plot("true-online-td-lambda") != nullptr);
  CHECK(r.find_table("n-step") != nullptr);
  // The ends of the family are offline TD(0) (λ = 0) and constant-α MC (λ = 1); both are worse
  // at their best α than the best intermediate λ, as the figure shows.
  const auto* t = r.find_table("offline-lambda-return");
  REQUIRE(t != nullptr);
  REQUIRE(t->rows.size() == 8);
  double best = t->rows[0][2].value;
  for (const auto& row : t->rows) best = std::min(best, row[2].value);
  CHECK(t->rows.front()[2].value > best);
  CHECK(t->rows.back()[2].value > best);
}

TEST_CASE("a classic experiment stopped through its progress callback returns a partial result",
          "[experiment][classic]") {
  int calls = 0;
  mdp::classic::RunOptions o;
  o.runs = 20;
  o.on_progress = [&](double) { return ++calls < 2; };
  const auto r = mdp::classic::n_step(o);
  CHECK(r.partial);
  CHECK(r.find_check("lowest-error") == nullptr);  // not judged on incomplete data
}
