// Monte Carlo and TD(0) written out on given experience: the book-style numbers by hand.

#include <catch2/catch.hpp>
#include <numeric>

#include "mdp/learn/prediction_trace.hpp"
#include "mdp/model/error.hpp"

using namespace mdp;

namespace {
double mean(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}
}  // namespace

TEST_CASE("Monte Carlo trace of one episode gives the first-visit and every-visit returns",
          "[learn][trace]") {
  // A,-2,B,+3,A,-2,B,+3,A,-2 with γ = 1, by hand from the end: G_4 = −2 (A), G_3 = 3 − 2 = 1
  // (B), G_2 = −2 + 1 = −1 (A), G_1 = 3 − 1 = 2 (B), G_0 = −2 + 2 = 0 (A).
  const auto env = TrajectoryEnvironment::parse({"A,-2,B,+3,A,-2,B,+3,A,-2"});
  const MonteCarloTrace t = trace_monte_carlo(env, 0.5);
  REQUIRE(t.episodes.size() == 1);
  const auto& v = t.episodes[0].visits;
  REQUIRE(v.size() == 5);
  const double G[] = {0, 2, -1, 1, -2};
  const bool first[] = {true, true, false, false, false};
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(v[k].t == static_cast<std::int64_t>(k));
    CHECK(v[k].ret == G[k]);
    CHECK(v[k].first_visit == first[k]);
  }
  CHECK(t.episodes[0].unvisited.empty());
  // First visit: G(A) = 0, G(B) = 2. Every visit: A averages 0, −1, −2 → −1; B 2, 1 → 1.5.
  CHECK(t.first_visit_returns[0] == std::vector<double>{0.0});
  CHECK(t.first_visit_returns[1] == std::vector<double>{2.0});
  CHECK(t.every_visit_returns[0] == std::vector<double>{0.0, -1.0, -2.0});
  CHECK(t.every_visit_returns[1] == std::vector<double>{2.0, 1.0});
  CHECK(t.first_visit_value[0] == 0.0);
  CHECK(t.first_visit_value[1] == 2.0);
  CHECK(t.every_visit_value[0] == -1.0);
  CHECK(t.every_visit_value[1] == 1.5);
  // The learners' updates: first-visit makes 2, every-visit 5 (backwards in time, V ← V +
  // (G − V)/N), constant-α 5 (α = 0.5: A −2 → −1, −1 → −1, 0 → −0.5; B 1 → 0.5, 2 → 1.25).
  CHECK(t.episodes[0].first_visit.size() == 2);
  REQUIRE(t.episodes[0].every_visit.size() == 5);
  CHECK(t.episodes[0].every_visit[0].step == 4);
  CHECK(t.episodes[0].every_visit[4].step_size == 1.0 / 3.0);
  CHECK(t.constant_alpha_value[0] == -0.5);
  CHECK(t.constant_alpha_value[1] == 1.25);
}

TEST_CASE("Monte Carlo trace leaves a state out of the episodes that never visit it",
          "[learn][trace]") {
  // Episode 2 (B,+1,C,+2) never visits A; episode 1 never visits C.
  const auto env = TrajectoryEnvironment::parse({"A,-2,B,+3,A,-2,B,+3,A,-2", "B,+1,C,+2"});
  const MonteCarloTrace t = trace_monte_carlo(env, 0.5);
  REQUIRE(t.episodes.size() == 2);
  CHECK(t.episodes[0].unvisited == std::vector<StateIndex>{2});
  CHECK(t.episodes[1].unvisited == std::vector<StateIndex>{0});
  // B's first-visit returns: 2 from episode 1, 1 + 2 = 3 from episode 2; A keeps only its 0.
  CHECK(t.first_visit_returns[0] == std::vector<double>{0.0});
  CHECK(t.first_visit_returns[1] == std::vector<double>{2.0, 3.0});
  CHECK(t.first_visit_returns[2] == std::vector<double>{2.0});
  CHECK(t.every_visit_returns[1] == std::vector<double>{2.0, 1.0, 3.0});
  for (StateIndex s = 0; s < 3; ++s) {
    CHECK(t.first_visit_value[s] == Approx(mean(t.first_visit_returns[s])));
    CHECK(t.every_visit_value[s] == Approx(mean(t.every_visit_returns[s])));
  }
  // No update of A in episode 2, by any method.
  for (const auto* u :
       {&t.episodes[1].first_visit, &t.episodes[1].every_visit, &t.episodes[1].constant_alpha})
    for (const auto& r : *u) CHECK(r.state != 0);
  CHECK_THROWS_AS(trace_monte_carlo(env, 0.0), InvalidArgument);
}

TEST_CASE("TD(0) trace prints the book-style updates one transition at a time", "[learn][trace]") {
  // A→A (+3), A→B (−2), B→terminal (+1), α = 0.5, γ = 1, from V = 0:
  // δ = 3 + 0 − 0 = 3, V(A) = 1.5; δ = −2 + 0 − 1.5 = −3.5, V(A) = −0.25;
  // δ = 1 + 0 − 0 = 1, V(B) = 0.5.
  const std::vector<ObservedStep> steps{{0, 3.0, 0, false}, {0, -2.0, 1, false}, {1, 1.0, 0, true}};
  const TdTrace t = trace_td0({"A", "B"}, steps, 1.0, 0.5);
  REQUIRE(t.updates.size() == 3);
  CHECK(t.updates[0].update.error == 3.0);
  CHECK(t.updates[0].update.new_value == 1.5);
  CHECK(t.updates[0].next_value == 0.0);
  CHECK(t.updates[1].next_value == 0.0);  // V(B) before any update of B
  CHECK(t.updates[1].update.target == -2.0);
  CHECK(t.updates[1].update.error == -3.5);
  CHECK(t.updates[1].update.new_value == -0.25);
  CHECK(t.updates[2].update.state == 1);
  CHECK(t.updates[2].update.error == 1.0);
  CHECK(t.updates[2].update.new_value == 0.5);
  CHECK(t.updates[2].value == std::vector<double>{-0.25, 0.5, 0.0});
  CHECK(t.final_value == std::vector<double>{-0.25, 0.5, 0.0});

  // A self-transition bootstraps from the value before the update: A→A (+1) twice, γ = 0.5,
  // α = 1: V(A) = 1 + 0.5·0 = 1, then 1 + 0.5·1 = 1.5.
  const TdTrace u = trace_td0({"A"}, {{0, 1.0, 0, false}, {0, 1.0, 0, false}}, 0.5, 1.0);
  CHECK(u.updates[1].next_value == 1.0);
  CHECK(u.final_value[0] == 1.5);
  CHECK_THROWS_AS(trace_td0({"A"}, {{0, 1.0, 3, false}}, 1.0, 0.5), InvalidArgument);
  CHECK_THROWS_AS(trace_td0({"A"}, {}, 1.0, 0.5), InvalidArgument);
}
