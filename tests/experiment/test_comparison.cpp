#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/comparison.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/model/policy.hpp"

namespace {

// One decision, γ = 1: from A, `good` ends with +1, `bad` ends with 0, and `stay` costs 1 and
// returns to A. So V*(A) = 1 and Q*(A, ·) = (1, 0, 0): staying costs 1 and then the best is 1.
// A greedy policy that stays never terminates.
mdp::Mdp one_decision() {
  mdp::MdpBuilder b;
  const auto a = b.add_state("A"), t = b.add_state("T");
  b.add_transition(a, b.action("good"), t, 1.0, 1.0);
  b.add_transition(a, b.action("bad"), t, 1.0, 0.0);
  b.add_transition(a, b.action("stay"), a, 1.0, -1.0);
  b.set_terminal(t);
  b.set_discount(1.0);
  b.set_start_state(a);
  return b.build();
}

// A → T with reward +1 (a single action): V^π(A) = 1.
mdp::Mdp one_step() {
  mdp::MdpBuilder b;
  const auto a = b.add_state("A"), t = b.add_state("T");
  b.add_transition(a, b.action("go"), t, 1.0, 1.0);
  b.set_terminal(t);
  b.set_discount(1.0);
  b.set_start_state(a);
  return b.build();
}

bool same(const mdp::Summary& a, const mdp::Summary& b) {
  auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return eq(a.mean, b.mean) && eq(a.stddev, b.stddev) && eq(a.ci95, b.ci95) && a.n == b.n;
}

}  // namespace

TEST_CASE("default checkpoints are 1 2 5 per decade up to the end of training",
          "[experiment][comparison]") {
  using V = std::vector<std::int64_t>;
  CHECK(mdp::log_checkpoints(500) == V{1, 2, 5, 10, 20, 50, 100, 200, 500});
  CHECK(mdp::log_checkpoints(1000) == V{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000});
  // 200 is within a factor 1.5 of 300: the end stands apart.
  CHECK(mdp::log_checkpoints(300) == V{1, 2, 5, 10, 20, 50, 100, 300});
  CHECK(mdp::log_checkpoints(1) == V{1});
  CHECK(mdp::log_checkpoints(7) == V{1, 2, 7});
  // Step mode on a continuing task: multiples of the episode limit.
  CHECK(mdp::log_checkpoints(100000, 1000) == V{1000, 2000, 5000, 10000, 20000, 50000, 100000});
  CHECK_THROWS_AS(mdp::log_checkpoints(0), mdp::InvalidArgument);
}

TEST_CASE("checkpoint summaries of hand-made runs match hand-computed means and t intervals",
          "[experiment][comparison]") {
  const mdp::Mdp m = one_decision();
  const mdp::ExactReference ref = mdp::control_reference(m, {1.0, 0.0});
  REQUIRE(ref.q[0] == Approx(1.0));
  REQUIRE(ref.q[1] == Approx(0.0).margin(1e-12));
  REQUIRE(ref.q[2] == Approx(0.0).margin(1e-12));
  mdp::MetricsEvaluator eval(m, ref);
  // Three runs' Q tables (rows good, bad, stay of A) and greedy actions; T is terminal (-1).
  std::vector<mdp::RunCheckpoint> runs(4);
  const std::vector<std::vector<double>> q{{0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}};
  const std::vector<int> greedy{0, 1, 2};
  for (int i = 0; i < 3; ++i) {
    runs[i].reached = true;
    runs[i].episodes = 4;
    runs[i].steps = 4 + i;
    runs[i].metrics = eval.control(q[i], std::vector<int>{greedy[i], -1});
  }
  runs[0].window_reward = 3.0, runs[0].window_episodes = 4, runs[0].window_steps = 4;
  runs[1].window_reward = 1.0, runs[1].window_episodes = 4, runs[1].window_steps = 5;
  runs[2].window_episodes = 0;  // an empty window: left out
  runs[3].reached = false;      // stopped early: left out

  const mdp::CheckpointSummary s =
      mdp::summarize_checkpoint(4, runs, mdp::LearnerKind::control, false);
  CHECK(s.checkpoint == 4);
  CHECK(s.runs == 3);
  CHECK(s.mean_steps == Approx(5.0));
  // Errors |Q − Q*| per row: run 0 (0.5, 0, 0); runs 1 and 2 (1, 0.5, 0) and (1, 0, 0.5).
  const double a = std::sqrt(0.25 / 3), b = std::sqrt(1.25 / 3);
  // Mean (a + 2b)/3; deviations 2(a − b)/3 and (b − a)/3 give s = |a − b|/√3, and the 95%
  // half-width is t(0.975, 2 dof) · s/√3 with t = 4.30265.
  CHECK(s.rms_error.mean == Approx((a + 2 * b) / 3));
  CHECK(s.rms_error.stddev == Approx((b - a) / std::sqrt(3.0)));
  CHECK(s.rms_error.ci95 == Approx(4.30265 * (b - a) / 3).epsilon(1e-4));
  CHECK(s.max_error.mean == Approx((0.5 + 1 + 1) / 3));
  // Optimal in run 0 only; run 2 stays forever (improper), so its greedy value is undefined.
  CHECK(s.optimal_action_fraction.mean == Approx(1.0 / 3));
  CHECK(s.optimal_runs == 1);
  CHECK(s.improper_runs == 1);
  // V^greedy(start) over the two proper runs: 1 and 0 → mean 0.5, s = 1/√2, half-width
  // t(0.975, 1 dof) · s/√2 = 12.7062 / 2.
  CHECK(s.greedy_value.n == 2);
  CHECK(s.greedy_value.mean == Approx(0.5));
  CHECK(s.greedy_value.ci95 == Approx(12.7062 / 2).epsilon(1e-4));
  CHECK(s.greedy_value_gap.mean == Approx(0.5));
  // Online: 3/4 = 0.75 and 1/4 = 0.25 per episode → 0.5 ± 12.7062 · (0.25·√2)/√2.
  CHECK(s.online_return.n == 2);
  CHECK(s.online_return.mean == Approx(0.5));
  CHECK(s.online_return.ci95 == Approx(12.7062 * 0.25).epsilon(1e-4));
  // Per step instead: 3/4 and 1/5.
  const auto per_step = mdp::summarize_checkpoint(4, runs, mdp::LearnerKind::control, true);
  CHECK(per_step.online_return.mean == Approx((0.75 + 0.2) / 2));
  // Prediction ignores the greedy-policy measures.
  const auto pred = mdp::summarize_checkpoint(4, runs, mdp::LearnerKind::prediction, false);
  CHECK(pred.greedy_value.n == 0);
  CHECK(pred.optimal_action_fraction.n == 0);
  CHECK(same(pred.rms_error, s.rms_error));
}

TEST_CASE("a deterministic task gives exact errors and online returns at every checkpoint",
          "[experiment][comparison]") {
  // TD(0) with α = 1 on A → T (+1): V(A) = 0 before training, exactly 1 after one episode.
  const mdp::Mdp m = one_step();
  mdp::MdpEnvironment env(m);
  const auto pi = mdp::uniform_policy(m);
  const mdp::ExactReference ref = mdp::prediction_reference(m, pi, {1.0, 0.0});
  mdp::ComparedLearner td{"td0", {}};
  td.config.algorithm = "td0";
  td.config.alpha = mdp::StepSize::constant(1.0);
  td.config.policy = pi;
  mdp::ComparisonOptions o;
  o.runs = 3;
  o.episodes = 3;
  o.checkpoints = {0, 1};  // the end of training (3) is added
  const mdp::Comparison c = mdp::compare_learners(m, env, ref, {td}, o);
  REQUIRE(c.checkpoints == std::vector<std::int64_t>{0, 1, 3});
  REQUIRE(c.learners.size() == 1);
  const auto& cps = c.learners[0].checkpoints;
  REQUIRE(cps.size() == 3);
  CHECK(cps[0].rms_error.mean == 1.0);
  CHECK(cps[0].max_error.mean == 1.0);
  CHECK(cps[0].online_return.n == 0);  // no episode before checkpoint 0
  CHECK(cps[1].rms_error.mean == 0.0);
  CHECK(cps[1].online_return.mean == 1.0);
  CHECK(cps[1].online_return.ci95 == 0.0);
  CHECK(cps[2].mean_episodes == 3.0);
  CHECK(cps[2].mean_steps == 3.0);
  CHECK(cps[2].online_return.mean == 1.0);  // the two episodes after checkpoint 1
  for (const auto& run : c.learners[0].runs) CHECK(run[2].window_episodes == 2);
  CHECK_FALSE(c.partial);
}

TEST_CASE("comparisons are bit-identical for any thread count and equal single experiments",
          "[experiment][comparison]") {
  const mdp::Mdp m = mdptest::problem("cliff-walk");
  mdp::MdpEnvironment env(m, 10'000);
  const auto start = env.sampler()->start_distribution();
  const mdp::ExactReference ref = mdp::control_reference(m, start);
  std::vector<mdp::ComparedLearner> learners;
  for (const char* algo : {"q-learning", "sarsa"}) {
    mdp::ComparedLearner l{algo, {}};
    l.config.algorithm = algo;
    l.config.alpha = mdp::StepSize::constant(0.5);
    learners.push_back(l);
  }
  mdp::ComparisonOptions o;
  o.runs = 5;
  o.seed = 11;
  o.episodes = 80;
  auto run = [&](int threads) {
    o.threads = threads;
    return mdp::compare_learners(m, env, ref, learners, o);
  };
  const auto one = run(1), two = run(2), three = run(3);
  CHECK(two.threads == 2);
  for (const auto* other : {&two, &three})
    for (std::size_t j = 0; j < learners.size(); ++j) {
      const auto& a = one.learners[j];
      const auto& b = other->learners[j];
      REQUIRE(a.checkpoints.size() == b.checkpoints.size());
      for (std::size_t k = 0; k < a.checkpoints.size(); ++k) {
        const auto &x = a.checkpoints[k], &y = b.checkpoints[k];
        CHECK(same(x.rms_error, y.rms_error));
        CHECK(same(x.max_error, y.max_error));
        CHECK(same(x.optimal_action_fraction, y.optimal_action_fraction));
        CHECK(same(x.greedy_value, y.greedy_value));
        CHECK(same(x.online_return, y.online_return));
        CHECK(x.improper_runs == y.improper_runs);
      }
      for (std::size_t i = 0; i < a.runs.size(); ++i)
        CHECK(a.result.runs[i].q == b.result.runs[i].q);
    }
  // A learner in a comparison is the experiment `run_experiment` gives with the same seed.
  mdp::ExperimentOptions eo;
  eo.runs = o.runs;
  eo.seed = o.seed;
  eo.episodes = o.episodes;
  const auto alone = mdp::run_experiment(env, learners[1].config, eo);
  for (std::size_t i = 0; i < alone.runs.size(); ++i) {
    CHECK(alone.runs[i].q == one.learners[1].result.runs[i].q);
    CHECK(alone.runs[i].episode_return == one.learners[1].result.runs[i].episode_return);
  }
  // And its final checkpoint is what summarize_runs says of those runs.
  const auto summary = mdp::summarize_runs(m, ref, alone);
  CHECK(summary.rms_error.mean == one.learners[1].checkpoints.back().rms_error.mean);
  CHECK(summary.optimal_runs == one.learners[1].checkpoints.back().optimal_runs);
}

TEST_CASE("a comparison refuses bad input before any learning", "[experiment][comparison]") {
  const mdp::Mdp m = one_step();
  mdp::MdpEnvironment env(m);
  const auto pi = mdp::uniform_policy(m);
  const auto ref = mdp::prediction_reference(m, pi, {1.0, 0.0});
  mdp::ComparedLearner td{"td0", {}};
  td.config.algorithm = "td0";
  td.config.policy = pi;
  mdp::ComparisonOptions o;
  o.episodes = 10;
  o.checkpoints = {5, 20};
  CHECK_THROWS_WITH(mdp::compare_learners(m, env, ref, {td}, o),
                    Catch::Contains("beyond the end of training"));
  o.checkpoints = {5, 5};
  CHECK_THROWS_WITH(mdp::compare_learners(m, env, ref, {td}, o),
                    Catch::Contains("strictly increasing"));
  o.checkpoints = {};
  CHECK_THROWS_WITH(mdp::compare_learners(m, env, ref, {td, td}, o),
                    Catch::Contains("listed twice"));
  CHECK_THROWS_AS(mdp::compare_learners(m, env, ref, {}, o), mdp::InvalidArgument);
  mdp::ComparedLearner q{"q-learning", {}};
  CHECK_THROWS_WITH(mdp::compare_learners(m, env, ref, {td, q}, o),
                    Catch::Contains("control method but the reference is for prediction"));
  o.episodes = 0;
  CHECK_THROWS_AS(mdp::compare_learners(m, env, ref, {td}, o), mdp::InvalidArgument);
}

TEST_CASE("a comparison stopped early is partial and later learners do not run",
          "[experiment][comparison]") {
  const mdp::Mdp m = mdptest::problem("random:states=50");
  mdp::MdpEnvironment env(m, 1000);
  const auto ref = mdp::control_reference(m, env.sampler()->start_distribution());
  std::vector<mdp::ComparedLearner> learners(2);
  learners[0].label = "q-learning";
  learners[1].label = "sarsa";
  learners[1].config.algorithm = "sarsa";
  mdp::ComparisonOptions o;
  o.runs = 2;
  o.threads = 2;
  o.steps = 4'000'000'000;  // far more than the test waits for: stopped at the first report
  o.on_progress = [](std::int64_t, std::int64_t) { return false; };
  const auto c = mdp::compare_learners(m, env, ref, learners, o);
  CHECK(c.partial);
  CHECK(c.learners[0].ran);
  CHECK_FALSE(c.learners[1].ran);
  CHECK(c.learners[1].checkpoints.empty());
  // The last checkpoint (the end of training) was reached by no run.
  CHECK(c.learners[0].checkpoints.back().runs == 0);
}
