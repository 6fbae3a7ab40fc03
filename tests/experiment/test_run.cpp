#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <mutex>
#include <set>
#include <vector>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/model/policy.hpp"

namespace {

bool same(const mdp::RunRecord& a, const mdp::RunRecord& b) {
  return a.episode_return == b.episode_return && a.episode_length == b.episode_length &&
         a.v == b.v && a.q == b.q && a.greedy == b.greedy && a.steps == b.steps &&
         a.truncated_episodes == b.truncated_episodes;
}

}  // namespace

TEST_CASE("results are bit-identical for any thread count", "[experiment]") {
  const mdp::Mdp m = mdptest::stochastic_grid();
  mdp::MdpEnvironment env(m, 200);
  for (const char* algo : {"q-learning", "sarsa-lambda", "mc-on-policy", "dyna-q"}) {
    mdp::LearnerConfig c;
    c.algorithm = algo;
    mdp::ExperimentOptions o;
    o.runs = 5;
    o.seed = 99;
    o.episodes = 300;
    o.threads = 1;
    const auto one = mdp::run_experiment(env, c, o);
    o.threads = 2;
    const auto two = mdp::run_experiment(env, c, o);
    o.threads = 5;
    const auto five = mdp::run_experiment(env, c, o);
    CHECK(one.threads == 1);
    CHECK(two.threads == 2);
    for (int i = 0; i < o.runs; ++i) {
      CHECK(same(one.runs[i], two.runs[i]));
      CHECK(same(one.runs[i], five.runs[i]));
    }
    // Different runs draw from different streams.
    CHECK(one.runs[0].q != one.runs[1].q);
    // A run depends on its own stream only: run 3 of a 5-run experiment is run 3 of a 4-run one.
    o.runs = 4;
    CHECK(same(mdp::run_experiment(env, c, o).runs[3], one.runs[3]));
  }
}

TEST_CASE("checkpoints and episode callbacks fire on every run", "[experiment]") {
  const mdp::Mdp m = mdptest::problem("random-walk:states=5");
  mdp::MdpEnvironment env(m);
  mdp::LearnerConfig c;
  c.algorithm = "td0";
  c.policy = mdp::uniform_policy(m);
  mdp::ExperimentOptions o;
  o.runs = 3;
  o.episodes = 50;
  o.checkpoints = {0, 10, 50};
  std::mutex mutex;
  std::vector<std::vector<std::int64_t>> seen(3);
  std::vector<std::vector<double>> v_at_zero(3);
  std::atomic<int> episodes{0};
  o.on_checkpoint = [&](const mdp::CheckpointEvent& e, const mdp::Learner& l) {
    std::lock_guard<std::mutex> lock(mutex);
    seen[e.run].push_back(e.episodes);
    if (e.checkpoint == 0) v_at_zero[e.run] = l.state_values();
  };
  o.on_episode = [&](std::size_t, const mdp::EpisodeStats&, const mdp::Learner&) { ++episodes; };
  const auto r = mdp::run_experiment(env, c, o);
  CHECK(episodes == 150);
  for (int i = 0; i < 3; ++i) {
    CHECK(seen[i] == std::vector<std::int64_t>{0, 10, 50});
    CHECK(v_at_zero[i] == std::vector<double>(7, 0.0));  // before any training
    CHECK(r.runs[i].complete);
    CHECK(r.runs[i].episode_return.size() == 50);
  }
  CHECK_FALSE(r.partial);
  CHECK(r.common_episodes() == 50);
  CHECK(r.mean_episode_length().size() == 50);
}

TEST_CASE("step budgets truncate the last episode exactly", "[experiment]") {
  // The recycling-robot-like continuing chain of the environment tests, cut every 7 steps.
  mdp::MdpBuilder b;
  b.add_state("x");
  b.add_state("y");
  const auto a = b.add_action("a");
  b.add_transition(0, a, 1, 1.0, 1.0);
  b.add_transition(1, a, 0, 1.0, 2.0);
  b.set_start_state(0);
  const mdp::Mdp m = b.build();
  mdp::MdpEnvironment env(m, 7);
  mdp::LearnerConfig c;
  c.algorithm = "q-learning";
  mdp::ExperimentOptions o;
  o.runs = 2;
  o.steps = 100;
  o.checkpoints = {50};
  std::vector<std::int64_t> at(2, -1);
  o.on_checkpoint = [&](const mdp::CheckpointEvent& e, const mdp::Learner&) {
    at[e.run] = e.steps;
  };
  const auto r = mdp::run_experiment(env, c, o);
  for (const auto& run : r.runs) {
    CHECK(run.steps == 100);
    REQUIRE(run.episode_length.size() == 15);  // 14 × 7 + 2
    CHECK(run.episode_length.back() == 2);
    CHECK(run.truncated_episodes == 15);
    CHECK(run.episode_return[0] == 1 + 2 + 1 + 2 + 1 + 2 + 1);
  }
  CHECK(at == std::vector<std::int64_t>{56, 56});  // the first episode boundary after step 50
  // Monte Carlo cannot learn from a continuing task without episodes; with a step limit it can,
  // and bad options are refused before any run starts.
  o.steps = 0;
  CHECK_THROWS_AS(mdp::run_experiment(env, c, o), mdp::InvalidArgument);
  o.episodes = 10;
  o.checkpoints = {5, 5};
  CHECK_THROWS_AS(mdp::run_experiment(env, c, o), mdp::InvalidArgument);
}

TEST_CASE("a progress observer can stop an experiment and the result is partial", "[experiment]") {
  const mdp::Mdp m = mdptest::problem("gridworld:map=sb-4.1");
  mdp::MdpEnvironment env(m, 1000);
  mdp::LearnerConfig c;
  c.algorithm = "sarsa";
  mdp::ExperimentOptions o;
  o.runs = 4;
  o.threads = 2;
  o.episodes = 1'000'000'000;  // far more than can run before the first progress call
  int calls = 0;
  std::int64_t seen = 0;
  // Stop once some episodes are done (however slowly the threads get going).
  o.on_progress = [&](std::int64_t done, std::int64_t total) {
    ++calls;
    CHECK(done < total);
    seen = done;
    return done < 20;
  };
  const auto r = mdp::run_experiment(env, c, o);
  CHECK(calls >= 1);
  CHECK(r.partial);
  CHECK(r.started_runs() >= 1);
  CHECK(r.started_runs() <= 2);  // the two threads stopped; the other runs never began
  std::int64_t episodes = 0;
  for (const auto& run : r.runs) {
    CHECK_FALSE(run.complete);
    episodes += static_cast<std::int64_t>(run.episode_return.size());
    if (!run.started) CHECK(run.episode_return.empty());
  }
  CHECK(episodes >= seen);
  CHECK(episodes >= 20);
  CHECK(r.mean_episode_return().size() == static_cast<std::size_t>(r.common_episodes()));
  CHECK(mdp::mean_action_values(r).size() == static_cast<std::size_t>(m.num_rows()));
}

TEST_CASE("an exception in a run reaches the caller", "[experiment]") {
  const mdp::Mdp m = mdptest::problem("random-walk:states=5");
  mdp::MdpEnvironment env(m);
  mdp::LearnerConfig c;
  c.algorithm = "q-learning";
  mdp::ExperimentOptions o;
  o.runs = 3;
  o.episodes = 10;
  o.on_episode = [](std::size_t run, const mdp::EpisodeStats&, const mdp::Learner&) {
    if (run == 1) throw mdp::InvalidArgument("run 1 failed");
  };
  CHECK_THROWS_WITH(mdp::run_experiment(env, c, o), "run 1 failed");
  c.algorithm = "td0";  // prediction without a policy: refused up front
  o.on_episode = nullptr;
  CHECK_THROWS_WITH(mdp::run_experiment(env, c, o), Catch::Contains("none was given"));
}

TEST_CASE("metrics compare against the exact solution", "[experiment][metrics]") {
  // The cliff: Q* is known in closed form along the optimal path, V*(start) = −13.
  const mdp::Mdp m = mdptest::problem("cliff-walk");
  mdp::MdpEnvironment env(m);
  const auto ref = mdp::control_reference(m, env.sampler()->start_distribution());
  const auto start = *m.find_state("r3c0");
  CHECK(ref.v[start] == Approx(-13.0));
  CHECK(ref.start_value == Approx(-13.0));
  mdp::MetricsEvaluator eval(m, ref);
  // Q = Q* exactly: no error, optimal everywhere, no gap.
  std::vector<int> greedy(static_cast<std::size_t>(m.num_states()), -1);
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    if (!m.is_terminal(s)) greedy[s] = static_cast<int>(ref.optimal_rows[s][0] - m.row_begin(s));
  auto x = eval.control(ref.q, greedy);
  CHECK(x.rms_error == 0.0);
  CHECK(x.greedy_optimal);
  CHECK(x.optimal_action_fraction == 1.0);
  CHECK(x.greedy_value_gap == Approx(0.0).margin(1e-9));
  // Going up first from the start and then along the top row is 17 steps: a gap of 4. States off
  // that path keep their optimal actions.
  auto set = [&](const std::string& state, const char* action) {
    const auto s = *m.find_state(state);
    greedy[s] = static_cast<int>(*m.find_row(s, *m.find_action(action)) - m.row_begin(s));
  };
  set("r3c0", "up");
  set("r2c0", "up");
  set("r1c0", "up");
  for (int c = 0; c < 11; ++c) set("r0c" + std::to_string(c), "right");
  set("r0c11", "down");
  set("r1c11", "down");
  set("r2c11", "down");
  x = eval.control(ref.q, greedy);
  CHECK(x.greedy_value == Approx(-17.0));
  CHECK(x.greedy_value_gap == Approx(4.0));
  CHECK_FALSE(x.greedy_optimal);
  // A loop on the path from the start makes the policy improper: an infinite gap.
  set("r0c5", "left");  // back to r0c4, which goes right
  x = eval.control(ref.q, greedy);
  CHECK_FALSE(x.greedy_proper);
  CHECK(x.greedy_value_gap == std::numeric_limits<double>::infinity());
}

TEST_CASE("summaries use the Student t interval", "[experiment][metrics]") {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0};
  const auto s = mdp::summarize(x);
  CHECK(s.mean == 2.5);
  CHECK(s.stddev == Approx(std::sqrt(5.0 / 3.0)));
  CHECK(s.ci95 == Approx(3.1824 * std::sqrt(5.0 / 3.0) / 2.0));
  CHECK(mdp::student_t95(1) == Approx(12.7062));
  CHECK(mdp::student_t95(1000) == Approx(1.9623).margin(1e-3));
  CHECK(mdp::student_t95(31) == Approx(2.0395).margin(1e-3));
  CHECK(mdp::summarize(std::vector<double>{5.0}).ci95 == 0.0);
}

TEST_CASE("checkpoint metrics trace a learning curve from every thread", "[experiment][metrics]") {
  const mdp::Mdp m = mdptest::stochastic_grid();
  mdp::MdpEnvironment env(m, 1000);
  const auto ref = mdp::control_reference(m, env.sampler()->start_distribution());
  mdp::MetricsEvaluator eval(m, ref);  // shared by the runs' callbacks
  mdp::LearnerConfig c;
  c.algorithm = "q-learning";
  c.alpha = mdp::StepSize::power(0.6);
  mdp::ExperimentOptions o;
  o.runs = 6;
  o.threads = 2;
  o.episodes = 4000;
  o.checkpoints = {0, 40, 400, 4000};
  std::vector<std::vector<double>> rms(6, std::vector<double>(4, -1.0));
  o.on_checkpoint = [&](const mdp::CheckpointEvent& e, const mdp::Learner& l) {
    rms[e.run][e.checkpoint] = eval.of(l).rms_error;
  };
  mdp::run_experiment(env, c, o);
  // Before training Q = 0, so the error is the RMS of Q* over the rows of non-terminal states.
  double sq = 0.0;
  int rows = 0;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    for (auto k = m.row_begin(s); k < m.row_end(s); ++k) sq += ref.q[k] * ref.q[k], ++rows;
  std::vector<double> mean(4, 0.0);
  for (const auto& r : rms) {
    CHECK(r[0] == Approx(std::sqrt(sq / rows)));
    for (int i = 0; i < 4; ++i) mean[i] += r[i] / 6;
  }
  // Each tenfold increase in training shrinks the mean error.
  CHECK(mean[1] < mean[0]);
  CHECK(mean[2] < mean[1]);
  CHECK(mean[3] < mean[2]);
  CHECK(mean[3] < 0.1);
}

TEST_CASE("run summaries do not depend on the threads that evaluate them",
          "[experiment][metrics]") {
  // summarize_runs evaluates the runs' greedy policies on the experiment's threads; the summary
  // must equal, field for field, one built from each run's metrics computed here one at a time.
  const mdp::Mdp m = mdptest::problem("cliff-walk");
  mdp::MdpEnvironment env(m, 500);
  const auto ref = mdp::control_reference(m, env.sampler()->start_distribution());
  mdp::LearnerConfig c;
  c.algorithm = "q-learning";
  mdp::ExperimentOptions o;
  o.runs = 6;
  o.seed = 3;
  o.episodes = 40;  // short: the greedy policies still differ from run to run
  for (int threads : {1, 2, 6}) {
    o.threads = threads;
    const auto result = mdp::run_experiment(env, c, o);
    const auto summary = mdp::summarize_runs(m, ref, result);
    mdp::MetricsEvaluator eval(m, ref);
    REQUIRE(summary.per_run.size() == result.runs.size());
    std::vector<double> rms;
    for (std::size_t i = 0; i < result.runs.size(); ++i) {
      const auto x = eval.of(result.runs[i]);
      CHECK(summary.per_run[i].rms_error == x.rms_error);
      CHECK(summary.per_run[i].max_error == x.max_error);
      CHECK(summary.per_run[i].greedy_proper == x.greedy_proper);
      CHECK(summary.per_run[i].greedy_value == x.greedy_value);
      CHECK(summary.per_run[i].optimal_action_fraction == x.optimal_action_fraction);
      rms.push_back(x.rms_error);
    }
    CHECK(summary.rms_error.mean == mdp::summarize(rms).mean);
  }
}
