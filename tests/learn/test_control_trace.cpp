// One Sarsa and one Q-learning episode on the cliff written out step by step: the recorded
// experience chains, every target is rebuilt from the values it read, and the traced run is
// the experiment runner's run with the same seed.

#include <catch2/catch.hpp>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/learn/control_trace.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/solver.hpp"

using namespace mdp;

namespace {

LearnerConfig cliff_config(const std::string& algo) {
  LearnerConfig c;
  c.algorithm = algo;
  c.alpha = StepSize::constant(0.5);
  c.exploration = Exploration::epsilon_greedy(Schedule::constant(0.1));
  return c;
}

}  // namespace

TEST_CASE("control trace records every step of a cliff episode and its targets",
          "[learn][trace][cliff]") {
  const Mdp m = mdptest::problem("cliff-walk");
  for (const std::string algo : {"sarsa", "q-learning"}) {
    MdpEnvironment env(m);
    auto learner = make_learner(cliff_config(algo), env);
    Rng rng(7, 0);
    // A few episodes first, so that the values differ and exploration shows.
    for (int e = 0; e < 20; ++e) run_episode(*learner, env, rng);
    const std::vector<double> before = learner->action_values();
    const ControlEpisodeTrace t = trace_control_episode(*learner, env, rng);
    INFO(algo);
    REQUIRE(static_cast<std::int64_t>(t.steps.size()) == t.stats.length);
    CHECK(t.stats.terminated);
    CHECK(t.steps.back().terminated);
    CHECK(m.state_name(t.steps.front().state) == "r3c0");
    // Replaying the recorded updates on the old table gives the learner's new one.
    std::vector<double> q = before;
    double total = 0.0;
    int exploratory = 0;
    for (std::size_t i = 0; i < t.steps.size(); ++i) {
      const ControlStep& s = t.steps[i];
      CHECK(s.t == static_cast<std::int64_t>(i));
      if (i + 1 < t.steps.size()) {
        CHECK(s.next == t.steps[i + 1].state);
        CHECK(s.next_action == t.steps[i + 1].action);
      }
      const auto k = static_cast<std::size_t>(m.row_begin(s.state) + s.action);
      CHECK(s.update.old_value == q[k]);
      // The targets by the book: R + γQ(S', A') and R + γ max_a Q(S', a), γ = 1.
      if (!s.terminated) {
        double mx = s.q_next[0];
        for (double x : s.q_next) mx = std::max(mx, x);
        CHECK(s.q_learning_target == s.reward + mx);
        CHECK(s.sarsa_target == s.reward + s.q_next[static_cast<std::size_t>(s.next_action)]);
      } else {
        CHECK(s.sarsa_target == s.reward);
        CHECK(s.q_learning_target == s.reward);
      }
      CHECK(s.update.new_value == Approx(q[k] + 0.5 * (s.update.target - q[k])));
      q[k] = s.update.new_value;
      total += s.reward;
      exploratory += !s.greedy;
    }
    CHECK(q == learner->action_values());
    CHECK(total == t.stats.total_reward);
    CHECK(exploratory > 0);  // ε = 0.1 over an episode of dozens of steps (seeded)
  }
  auto td = make_learner(cliff_config("expected-sarsa"), MdpEnvironment(m));
  MdpEnvironment env(m);
  Rng rng(1);
  CHECK_THROWS_AS(trace_control_episode(*td, env, rng), InvalidArgument);
}

TEST_CASE("the traced run is the experiment runner's run with the same seed",
          "[learn][trace][cliff]") {
  const Mdp m = mdptest::problem("cliff-walk");
  const MdpEnvironment proto(m);
  ExperimentOptions o;
  o.runs = 1;
  o.seed = 66;
  o.episodes = 100;
  for (const std::string algo : {"sarsa", "q-learning"}) {
    const auto ref = run_experiment(proto, cliff_config(algo), o);
    auto env = proto.clone();
    auto learner = make_learner(cliff_config(algo), *env);
    Rng rng(66, 0);
    const ControlEpisodeTrace t = trace_control_episode(*learner, *env, rng);
    CHECK(t.stats.total_reward == ref.runs[0].episode_return[0]);
    while (learner->episodes() < 100) run_episode(*learner, *env, rng);
    CHECK(learner->action_values() == ref.runs[0].q);
  }
}

TEST_CASE("greedy path follows a policy through the cliff walk", "[learn][trace][cliff]") {
  const Mdp m = mdptest::problem("cliff-walk");
  const StateIndex start = *m.find_state("r3c0");
  // The optimal policy's path: up, 11 × right, down; its return is V*(start) = −13.
  const Solution sol = solve(m, SolveMethod::policy_iteration);
  std::vector<int> greedy(static_cast<std::size_t>(m.num_states()), -1);
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (!m.is_terminal(s))
      greedy[s] = static_cast<int>(sol.policy[static_cast<std::size_t>(s)] - m.row_begin(s));
  const GreedyPath p = greedy_path(m, greedy, start);
  CHECK(p.reaches_terminal);
  CHECK_FALSE(p.loops);
  CHECK(p.rows.size() == 13);
  CHECK(p.total_reward == sol.value[static_cast<std::size_t>(start)]);
  CHECK(p.total_reward == -13.0);
  // "left" everywhere runs into the wall at the start: a loop.
  std::vector<int> left(greedy.size(), -1);
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (!m.is_terminal(s))
      left[s] = static_cast<int>(*m.find_row(s, *m.find_action("left")) - m.row_begin(s));
  const GreedyPath l = greedy_path(m, left, start);
  CHECK(l.loops);
  CHECK_FALSE(l.reaches_terminal);
  CHECK(l.states.size() == 2);
}
