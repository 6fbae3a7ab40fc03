#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mdp/learn/exploration.hpp"
#include "mdp/learn/schedule.hpp"
#include "mdp/model/error.hpp"

TEST_CASE("step sizes parse describe and evaluate", "[learn][schedule]") {
  const auto c = mdp::StepSize::parse("0.25");
  CHECK(c.kind() == mdp::StepSize::Kind::constant);
  CHECK(c(1) == 0.25);
  CHECK(c(1000) == 0.25);
  CHECK(c.describe() == "constant α = 0.25");
  CHECK_FALSE(c.needs_counts());
  const auto inv = mdp::StepSize::parse("1/n");
  CHECK(inv(4) == 0.25);
  CHECK(inv.describe() == "α = 1/n(s,a) (sample average)");
  const auto p = mdp::StepSize::parse("1/n^0.5");
  CHECK(p(16) == Approx(0.25));
  CHECK(p.describe("s") == "α = 1/n(s)^0.5");
  CHECK(p.spec() == "1/n^0.5");
  CHECK(mdp::StepSize::parse(p.spec())(9) == p(9));
  CHECK_THROWS_WITH(mdp::StepSize::parse("-0.1"), Catch::Contains("(0, 1]"));
  CHECK_THROWS_WITH(mdp::StepSize::parse("fast"), Catch::Contains("1/n^W"));
  CHECK_THROWS_AS(mdp::StepSize::parse("1/n^2"), mdp::InvalidArgument);
}

TEST_CASE("decay schedules parse describe and evaluate", "[learn][schedule]") {
  const auto g = mdp::Schedule::parse("glie:b=10,floor=0.05");
  CHECK(g(0) == 1.0);
  CHECK(g(10) == 0.5);
  CHECK(g(1000000) == 0.05);
  CHECK(g.describe("ε") == "ε_k = max(0.05, 10/(10+k)), k = episodes so far (GLIE)");
  CHECK(mdp::Schedule::parse(g.spec())(30) == g(30));
  const auto l = mdp::Schedule::parse("linear:from=1,to=0.1,over=100");
  CHECK(l(0) == 1.0);
  CHECK(l(50) == Approx(0.55));
  CHECK(l(500) == Approx(0.1));
  CHECK(mdp::Schedule::parse("0.1")(12345) == 0.1);
  CHECK_THROWS_WITH(mdp::Schedule::parse("glie:floor=0.1"), Catch::Contains("needs b="));
  CHECK_THROWS_WITH(mdp::Schedule::parse("glie:b=1,x=2"), Catch::Contains("unknown key 'x'"));
  CHECK_THROWS_AS(mdp::Schedule::parse("-1"), mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(1.5)),
                  mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::Exploration::softmax(mdp::Schedule::constant(0.0)), mdp::InvalidArgument);
}

TEST_CASE("greedy ties are broken uniformly at random", "[learn][exploration]") {
  const std::vector<double> q{1.0, 3.0, 2.0, 3.0, 3.0};
  mdp::Rng rng(9);
  std::vector<int> counts(5, 0);
  const int n = 30000;
  for (int i = 0; i < n; ++i) ++counts[mdp::greedy_action(q, rng)];
  CHECK(counts[0] == 0);
  CHECK(counts[2] == 0);
  // Each tied action has probability 1/3: a binomial standard deviation of 82 draws; 4σ.
  for (int a : {1, 3, 4}) CHECK(std::abs(counts[a] - n / 3) < 330);
  CHECK(mdp::first_greedy_action(q) == 1);
  // No tie, no draw.
  const std::vector<double> unique{0.0, 1.0};
  mdp::Rng copy = rng;
  CHECK(mdp::greedy_action(unique, rng) == 1);
  CHECK(rng() == copy());
}

TEST_CASE("greedy_action is the running argmax with random tie-breaking, draw for draw",
          "[learn][exploration]") {
  // The rule as a running argmax, written out here: a strictly larger value restarts the count,
  // an equal one adds a tie; m > 1 ties cost one below(m) draw and take the r-th tied action.
  const auto reference = [](const std::vector<double>& q, mdp::Rng& rng) {
    double best = q[0];
    int first = 0, ties = 1;
    for (int a = 1; a < static_cast<int>(q.size()); ++a) {
      if (q[a] > best)
        best = q[a], first = a, ties = 1;
      else if (q[a] == best)
        ++ties;
    }
    if (ties == 1) return first;
    auto r = static_cast<int>(rng.below(static_cast<std::uint64_t>(ties)));
    for (int a = first;; ++a)
      if (q[a] == best && r-- == 0) return a;
  };
  const double nan = std::nan("");
  std::vector<std::vector<double>> rows{
      {0.0, -0.0, 0.0, -0.0},  // signed zeros are equal: four ties
      {-0.0, 0.0},
      {nan, 1.0, 2.0},       // NaN first: nothing equals it, action 0 and no draw
      {1.0, nan, 1.0, 0.5},  // a later NaN is passed over
      {2.0},
      {-1.0, -1.0, -3.0, -1.0, -2.0}};
  // And many rows of 1-6 values from a small set, so that ties are frequent.
  mdp::Rng values(77);
  for (int i = 0; i < 5000; ++i) {
    std::vector<double> q(1 + values.below(6));
    for (double& x : q) x = static_cast<double>(values.below(4)) - 1.5;
    rows.push_back(std::move(q));
  }
  mdp::Rng rng(5), rng_ref(5);
  for (const auto& q : rows) {
    CHECK(mdp::greedy_action(q, rng) == reference(q, rng_ref));
    CHECK(rng() == rng_ref());  // the same draws were taken
  }
}

TEST_CASE("epsilon-greedy and softmax select with the probabilities they report",
          "[learn][exploration]") {
  const std::vector<double> q{0.5, 2.0, 2.0, -1.0};
  for (const auto& e : {mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(0.3)),
                        mdp::Exploration::softmax(mdp::Schedule::constant(0.7))}) {
    const double x = e.parameter(0, 0);
    double total = 0.0, expected = 0.0;
    for (int a = 0; a < 4; ++a) {
      total += e.probability(q, x, a);
      expected += e.probability(q, x, a) * q[a];
    }
    CHECK(total == Approx(1.0));
    CHECK(e.expected_value(q, x) == Approx(expected));
    mdp::Rng rng(12);
    const int n = 100000;
    std::vector<int> counts(4, 0);
    for (int i = 0; i < n; ++i) ++counts[e.select(q, x, rng)];
    // Binomial standard deviations are at most √(n/4) = 158 draws; allow 4σ.
    for (int a = 0; a < 4; ++a) CHECK(std::abs(counts[a] - n * e.probability(q, x, a)) < 640);
  }
  const auto eg = mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(0.3));
  // ε/|A| everywhere plus (1 − ε) shared by the two tied maxima.
  CHECK(eg.probability(q, 0.3, 1) == Approx(0.075 + 0.35));
  CHECK(eg.probability(q, 0.3, 0) == Approx(0.075));
  CHECK(eg.describe() == "ε-greedy, ε = 0.3, ties broken at random");
}
