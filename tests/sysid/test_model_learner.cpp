// ModelLearner against hand-computed counts, the unvisited-pair policies, and the two sampling
// designs (uniform in cell, trajectories).

#include <omp.h>
#include <catch2/catch.hpp>

#include <cmath>

#include "mdp/model/error.hpp"
#include "mdp/sysid/cell_sampling.hpp"
#include "mdp/sysid/model_learner.hpp"

using namespace mdp;

namespace {

// States A, B and terminal T; A offers {left, right}, B offers {right} only.
ModelSpace small_space() {
  ModelSpace sp;
  sp.state_names = {"A", "B", "T"};
  sp.action_names = {"left", "right"};
  sp.actions = {{0, 1}, {1}, {}};
  sp.discount = 0.9;
  sp.name = "hand";
  return sp;
}

double prob(const Mdp& m, RowIndex k, StateIndex next) {
  for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
    if (m.next_states()[j] == next) return m.probabilities()[j];
  return 0.0;
}

double reward(const Mdp& m, RowIndex k, StateIndex next) {
  for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
    if (m.next_states()[j] == next) return m.rewards()[j];
  return std::nan("");
}

}  // namespace

TEST_CASE("ModelLearner estimates counts and mean rewards", "[sysid][model-learner]") {
  ModelLearner L(small_space());
  // (A, left): 4 observations: → B twice (rewards 1, 3), → A once (0), → T once (−2).
  L.observe(0, 0, 1.0, 1);
  L.observe(0, 0, 0.0, 0);
  L.observe(0, 0, 3.0, 1);
  L.observe(0, 0, -2.0, 2);
  // (B, right): 2 observations, both → T with rewards 5 and 7.
  L.observe(1, 0, 5.0, 2);
  L.observe(1, 0, 7.0, 2);
  CHECK(L.transitions() == 6);
  CHECK(L.count(0, 0) == 4);
  CHECK(L.count(0, 0, 1) == 2);
  CHECK(L.count(0, 1) == 0);
  CHECK(L.unvisited_pairs() == 1);  // (A, right)

  const LearnedModel lm = L.build();
  const Mdp& m = lm.mdp;
  REQUIRE(m.num_states() == 3);
  REQUIRE(m.num_rows() == 3);
  CHECK(m.is_terminal(2));
  CHECK(m.discount() == 0.9);
  CHECK(m.name() == "hand");
  // Rows follow the position order: A-left, A-right, B-right.
  CHECK(m.row_action_name(0) == "left");
  CHECK(m.row_action_name(1) == "right");
  CHECK(m.row_action_name(2) == "right");
  CHECK(prob(m, 0, 1) == 0.5);
  CHECK(prob(m, 0, 0) == 0.25);
  CHECK(prob(m, 0, 2) == 0.25);
  CHECK(reward(m, 0, 1) == 2.0);  // (1 + 3)/2
  CHECK(reward(m, 0, 0) == 0.0);
  CHECK(reward(m, 0, 2) == -2.0);
  CHECK(m.expected_rewards()[0] == Approx(0.5));  // (1 + 0 + 3 − 2)/4, the plain mean
  CHECK(prob(m, 2, 2) == 1.0);
  CHECK(reward(m, 2, 2) == 6.0);
  CHECK(lm.row_samples == std::vector<std::int64_t>{4, 0, 2});
  CHECK(lm.transitions == 6);
  CHECK(lm.unvisited_rows == 1);
  CHECK(lm.min_row_samples == 2);
  CHECK(lm.max_row_samples == 4);
  // The default (pessimistic) fills (A, right) with a self-loop at the smallest reward seen.
  CHECK(prob(m, 1, 0) == 1.0);
  CHECK(reward(m, 1, 0) == -2.0);
  CHECK(lm.unvisited_reward == -2.0);
}

TEST_CASE("ModelLearner unvisited-pair policies", "[sysid][model-learner]") {
  ModelLearner L(small_space());
  L.observe(0, 0, 1.0, 1);
  L.observe(1, 0, 4.0, 2);
  {
    const auto lm = L.build(UnvisitedPolicy::to_state(2, -10.0));
    CHECK(prob(lm.mdp, 1, 2) == 1.0);
    CHECK(reward(lm.mdp, 1, 2) == -10.0);
  }
  {
    const auto lm = L.build(UnvisitedPolicy::optimistic());
    CHECK(prob(lm.mdp, 1, 0) == 1.0);
    CHECK(reward(lm.mdp, 1, 0) == 4.0);  // the largest reward seen
  }
  {
    const auto lm = L.build(UnvisitedPolicy::optimistic(100.0));
    CHECK(reward(lm.mdp, 1, 0) == 100.0);
  }
  // With no data at all every row is filled, with reward 0 unless one is given.
  ModelLearner empty(small_space());
  const auto lm = empty.build();
  CHECK(lm.unvisited_rows == 3);
  CHECK(lm.mdp.expected_rewards()[0] == 0.0);
  CHECK_THROWS_AS(L.build(UnvisitedPolicy::to_state(3, 0.0)), InvalidArgument);
  CHECK_THAT(UnvisitedPolicy::to_state(2, -10).describe(small_space()),
             Catch::Contains("-> T") && Catch::Contains("pessimistic"));
}

TEST_CASE("ModelLearner does not depend on the order of the data", "[sysid][model-learner]") {
  std::vector<ObservedTransition> data;
  Rng rng(3, 0);
  for (int i = 0; i < 500; ++i) {
    const StateIndex s = static_cast<StateIndex>(rng.below(2));
    const int a = s == 0 ? static_cast<int>(rng.below(2)) : 0;
    // Rewards are integers so that every order of summation is exact.
    data.push_back(
        {s, a, static_cast<double>(rng.below(7)), static_cast<StateIndex>(rng.below(3))});
  }
  ModelLearner forward(small_space()), backward(small_space());
  forward.observe(data);
  for (auto it = data.rbegin(); it != data.rend(); ++it) backward.observe(*it);
  const auto a = forward.build(), b = backward.build();
  CHECK(a.mdp.data().next_state == b.mdp.data().next_state);
  CHECK(a.mdp.data().probability == b.mdp.data().probability);
  CHECK(a.mdp.data().reward == b.mdp.data().reward);
}

TEST_CASE("ModelLearner rejects bad observations", "[sysid][model-learner]") {
  ModelLearner L(small_space());
  CHECK_THROWS_WITH(L.observe(2, 0, 0.0, 0), Catch::Contains("terminal"));
  CHECK_THROWS_WITH(L.observe(1, 1, 0.0, 0), Catch::Contains("position 1"));
  CHECK_THROWS_AS(L.observe(3, 0, 0.0, 0), InvalidArgument);
  CHECK_THROWS_AS(L.observe(0, 0, 0.0, 5), InvalidArgument);
  CHECK_THROWS_AS(L.observe(0, 0, std::nan(""), 0), InvalidArgument);
  const StateIndex states[] = {0, 1};
  const int actions[] = {0, 0};
  const double rewards[] = {1.0};
  CHECK_THROWS_AS(L.observe_episode(states, actions, rewards), InvalidArgument);
  ModelSpace bad = small_space();
  bad.actions[0] = {1, 1};
  CHECK_THROWS_WITH(ModelLearner(bad), Catch::Contains("twice"));
  bad = small_space();
  bad.discount = 0.0;
  CHECK_THROWS_AS(ModelLearner(bad), InvalidArgument);
}

TEST_CASE("ModelLearner counts recorded trajectories", "[sysid][model-learner]") {
  // Two episodes: A -left-> B -right-> T and A -left-> A -right-> ... cut short at A.
  CellTrajectory e1{{0, 1, 2}, {0, 0}, {1.0, 2.0}};
  CellTrajectory e2{{0, 0, 1}, {0, 1}, {0.5, 3.0}};
  ModelLearner L(small_space());
  const std::vector<CellTrajectory> eps{e1, e2};
  CHECK(observe_trajectories(L, eps) == 4);
  CHECK(L.count(0, 0) == 2);
  CHECK(L.count(0, 0, 1) == 1);
  CHECK(L.count(0, 0, 0) == 1);
  CHECK(L.count(0, 1, 1) == 1);
  CHECK(L.count(1, 0, 2) == 1);
  CHECK(L.unvisited_pairs() == 0);
}

namespace {

// A line of cells [c, c+1), c = 0..K−1, and a last absorbing cell K; action 0 moves by +0.3,
// action 1 by +0.5, both plus U(−0.1, 0.1) noise. For x uniform in [c, c+1) the exact
// probability of reaching cell c+1 is P(x + d + e ≥ c+1) = E[clip(d + e, 0, 1)] = d (the
// shifts stay inside (0, 1)).
ModelSpace line_space(int K) {
  std::vector<std::string> names;
  for (int c = 0; c <= K; ++c) names.push_back("c" + std::to_string(c));
  ModelSpace sp = ModelSpace::uniform(names, {"short", "long"}, {K});
  sp.discount = 0.9;
  return sp;
}

CellSampler line_sampler(int K) {
  CellSampler cs;
  cs.dimension = 1;
  cs.sample_state = [](StateIndex c, Rng& rng, std::span<double> x) { x[0] = c + rng.uniform(); };
  cs.step = [K](std::span<const double> x, int a, Rng& rng) {
    const double next = x[0] + (a == 0 ? 0.3 : 0.5) + rng.uniform(-0.1, 0.1);
    const auto cell = static_cast<StateIndex>(std::min<double>(K, std::floor(next)));
    return SampledStep{-next, cell};
  };
  return cs;
}

}  // namespace

TEST_CASE("uniform-in-cell sampling estimates the cell-averaged transition probabilities",
          "[sysid][cell-sampling]") {
  const int K = 4;
  ModelLearner L(line_space(K));
  CellSamplingOptions o;
  o.samples_per_pair = 20000;
  o.seed = 11;
  const auto rep = sample_uniform_in_cells(L, line_sampler(K), o);
  CHECK(rep.pairs == K * 2);
  CHECK(rep.transitions == K * 2 * 20000);
  CHECK_FALSE(rep.partial);
  const auto lm = L.build();
  // Binomial standard error sqrt(p(1−p)/N) ≤ 0.0036 at N = 20000; 5 standard errors.
  const double tol = 5 * std::sqrt(0.25 / 20000);
  for (int c = 0; c < K; ++c) {
    const RowIndex k0 = lm.mdp.row_begin(c), k1 = k0 + 1;
    CHECK(prob(lm.mdp, k0, c + 1) == Approx(0.3).margin(tol));
    CHECK(prob(lm.mdp, k1, c + 1) == Approx(0.5).margin(tol));
    CHECK(lm.row_samples[static_cast<std::size_t>(k0)] == 20000);
  }
}

TEST_CASE("uniform-in-cell sampling does not depend on the thread count",
          "[sysid][cell-sampling]") {
  const int K = 50;
  auto run = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    ModelLearner L(line_space(K));
    CellSamplingOptions o;
    o.samples_per_pair = 300;
    o.seed = 5;
    sample_uniform_in_cells(L, line_sampler(K), o);
    omp_set_num_threads(before);
    return L.build();
  };
  const auto a = run(1), b = run(3);
  CHECK(a.mdp.data().next_state == b.mdp.data().next_state);
  CHECK(a.mdp.data().probability == b.mdp.data().probability);
  CHECK(a.mdp.data().reward == b.mdp.data().reward);
}

TEST_CASE("uniform-in-cell sampling stops when the observer says so", "[sysid][cell-sampling]") {
  const int K = 2000;
  ModelLearner L(line_space(K));
  CellSamplingOptions o;
  o.samples_per_pair = 1000;  // chunks of ~1000 pairs: the stop comes after the first
  o.observer = [](std::int64_t, std::int64_t) { return false; };
  const auto rep = sample_uniform_in_cells(L, line_sampler(K), o);
  CHECK(rep.partial);
  CHECK(rep.pairs < 2 * K);
  CHECK(L.transitions() == rep.transitions);
  o.samples_per_pair = 0;
  CHECK_THROWS_AS(sample_uniform_in_cells(L, line_sampler(K), o), InvalidArgument);
  // A callback that throws inside the parallel region is reported, not lost.
  CellSampler bad = line_sampler(K);
  bad.step = [](std::span<const double>, int, Rng&) -> SampledStep {
    throw InvalidArgument("callback failed");
  };
  o.samples_per_pair = 1;
  o.observer = {};
  CHECK_THROWS_WITH(sample_uniform_in_cells(L, bad, o), "callback failed");
}
