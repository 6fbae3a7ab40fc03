// The per-step interface of the learners (start_episode, act, observe, end_episode): a loop
// owned by the test gives exactly what `run_episode` gives, for every algorithm; a caller may
// advance several learners in lockstep; and the protocol's misuse is refused.

#include <catch2/catch.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/learn/learner.hpp"
#include "mdp/model/error.hpp"
#include "mdp/model/policy.hpp"

namespace {

mdp::LearnerConfig config_for(const std::string& algorithm, const mdp::Mdp& m) {
  mdp::LearnerConfig c;
  c.algorithm = algorithm;
  if (mdp::algorithm_info(algorithm).kind == mdp::LearnerKind::prediction)
    c.policy = mdp::uniform_policy(m);
  c.n = 3;
  c.planning_steps = 3;
  return c;
}

// The loop a Python user or a game would write, with its own budget of `limit` steps.
mdp::EpisodeStats by_hand(mdp::Learner& l, mdp::Environment& env, mdp::Rng& rng,
                          std::int64_t limit) {
  mdp::EpisodeStats stats;
  const auto start = l.exploring_start(rng);
  mdp::StateIndex s = start ? env.reset_to(*start, rng) : env.reset(rng);
  l.start_episode(s);
  for (;;) {
    const int a = l.act(rng);
    const mdp::StepResult r = env.step(a, rng);
    stats.total_reward += r.reward;
    ++stats.length;
    const bool cut = !r.terminated && (r.truncated || stats.length >= limit);
    l.observe({s, a, r.reward, r.next, r.terminated, cut}, rng);
    if (r.terminated || cut) {
      stats.terminated = r.terminated;
      stats.truncated = cut;
      break;
    }
    s = r.next;
  }
  l.end_episode();
  return stats;
}

}  // namespace

TEST_CASE("a loop owned by the caller gives what run_episode gives, for every learner",
          "[learn][steps]") {
  const mdp::Mdp m = mdptest::problem("gridworld:map=sb-4.1");
  for (const auto& info : mdp::algorithms()) {
    INFO(info.name);
    if (info.needs_afterstates) continue;  // a game's learner: tests/learn/test_td_afterstate.cpp
    mdp::MdpEnvironment env1(m), env2(m);
    const mdp::LearnerConfig c = config_for(info.name, m);
    auto a = mdp::make_learner(c, env1), b = mdp::make_learner(c, env2);
    mdp::Rng r1(5, 1), r2(5, 1);
    for (int e = 0; e < 6; ++e) {
      // A limit of 15 steps cuts some episodes, so the truncated tails are exercised too.
      const mdp::EpisodeStats x = mdp::run_episode(*a, env1, r1, 15);
      const mdp::EpisodeStats y = by_hand(*b, env2, r2, 15);
      CHECK(x.total_reward == y.total_reward);
      CHECK(x.length == y.length);
      CHECK(x.terminated == y.terminated);
      CHECK(x.truncated == y.truncated);
    }
    CHECK(a->state_values() == b->state_values());
    CHECK(a->action_values() == b->action_values());
    CHECK(a->episodes() == b->episodes());
    CHECK(a->steps() == b->steps());
    CHECK(r1() == r2());  // the same draws, in the same order
  }
}

TEST_CASE("learners advanced in lockstep equal learners run one after the other",
          "[learn][steps]") {
  // An interleaved runner: K runs, one step of each in turn, each with its own stream.
  const mdp::Mdp m = mdptest::problem("cliff-walk");
  const int K = 3;
  for (const char* algorithm : {"sarsa", "q-learning", "sarsa-n", "q-lambda", "dyna-q"}) {
    INFO(algorithm);
    const mdp::LearnerConfig c = config_for(algorithm, m);
    std::vector<std::unique_ptr<mdp::Environment>> envs;
    std::vector<std::unique_ptr<mdp::Learner>> learners;
    std::vector<mdp::Rng> rngs;
    std::vector<mdp::StateIndex> state(K);
    std::vector<int> done(K, 0);
    for (int k = 0; k < K; ++k) {
      envs.push_back(std::make_unique<mdp::MdpEnvironment>(m, 200));
      learners.push_back(mdp::make_learner(c, *envs.back()));
      rngs.emplace_back(11, static_cast<std::uint64_t>(k));
      state[k] = envs[k]->reset(rngs[k]);
      learners[k]->start_episode(state[k]);
    }
    for (int left = K; left > 0;) {
      for (int k = 0; k < K; ++k) {
        if (done[k]) continue;
        const int a = learners[k]->act(rngs[k]);
        const mdp::StepResult r = envs[k]->step(a, rngs[k]);
        learners[k]->observe({state[k], a, r.reward, r.next, r.terminated, r.truncated}, rngs[k]);
        if (r.terminated || r.truncated) {
          learners[k]->end_episode();
          done[k] = 1;
          --left;
        }
        state[k] = r.next;
      }
    }
    for (int k = 0; k < K; ++k) {
      mdp::MdpEnvironment env(m, 200);
      auto alone = mdp::make_learner(c, env);
      mdp::Rng rng(11, static_cast<std::uint64_t>(k));
      mdp::run_episode(*alone, env, rng);
      CHECK(alone->action_values() == learners[k]->action_values());
      CHECK(alone->steps() == learners[k]->steps());
    }
  }
}

TEST_CASE("mc-es starts where its exploring start says", "[learn][steps]") {
  const mdp::Mdp m = mdptest::problem("gridworld:map=sb-4.1");
  mdp::MdpEnvironment env(m, 50);
  auto l = mdp::make_learner(config_for("mc-es", m), env);
  mdp::Rng rng(3);
  const auto start = l->exploring_start(rng);
  REQUIRE(start);
  const mdp::StateIndex s = env.reset_to(*start, rng);
  CHECK(s == *start);
  l->start_episode(s);
  CHECK(l->state() == s);
  const int a = l->act(rng);
  CHECK(a >= 0);
  CHECK(a < m.num_actions_in(s));
  // Learners without exploring starts leave the start to the environment.
  auto q = mdp::make_learner(config_for("q-learning", m), env);
  CHECK_FALSE(q->exploring_start(rng));
}

TEST_CASE("the step protocol refuses misuse", "[learn][steps]") {
  const mdp::Mdp m = mdptest::problem("cliff-walk");
  mdp::MdpEnvironment env(m);
  auto l = mdp::make_learner(config_for("q-learning", m), env);
  mdp::Rng rng(1);
  CHECK_THROWS_AS(l->act(rng), std::logic_error);  // no episode
  const mdp::StateIndex s = env.reset(rng);
  l->start_episode(s);
  CHECK(l->in_episode());
  CHECK_THROWS_AS(l->start_episode(s), std::logic_error);
  const int a = l->act(rng);
  CHECK_THROWS_AS(l->act(rng), std::logic_error);  // twice without observe
  const mdp::StepResult r = env.step(a, rng);
  CHECK_THROWS_AS(l->observe({s, (a + 1) % 4, r.reward, r.next, false, false}, rng),
                  mdp::InvalidArgument);  // not the action taken
  l->observe({s, a, r.reward, r.next, r.terminated, true}, rng);
  CHECK_THROWS_AS(l->act(rng), std::logic_error);  // the episode was cut
  l->end_episode();
  CHECK_FALSE(l->in_episode());
  CHECK(l->episodes() == 1);
  CHECK(l->steps() == 1);
}
