// DQN and Double DQN: the targets against a hand computation from the two networks, the
// target-network schedule, the presets, and learning on a corridor whose Q* is known in closed
// form.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mdp/learn/dqn.hpp"
#include "mdp/learn/mlp_q.hpp"
#include "mdp/model/error.hpp"
#include "support/chain_vector_environment.hpp"

namespace {

mdp::ParameterSet dqn_test_parameters(mdp::ParameterValues v) {
  return mdp::ParameterSet("learner 'dqn'", mdp::dqn_parameters(), std::move(v));
}

// Trains on the chain for `steps` environment steps, driving the per-step protocol by hand.
void dqn_test_train(mdp::Dqn& learner, mdp::VectorEnvironment& env, std::int64_t steps,
                    mdp::Rng& rng) {
  learner.start_episode(env.reset(rng));
  for (std::int64_t t = 0; t < steps; ++t) {
    const int a = learner.act(rng);
    const mdp::VectorStepResult r = env.step(a, rng);
    learner.observe({a, r.reward, env.observation(), r.terminated, r.truncated}, rng);
    if (r.terminated || r.truncated) {
      learner.end_episode();
      learner.start_episode(env.reset(rng));
    }
  }
}

}  // namespace

TEST_CASE("dqn and double dqn targets are computed from the right networks", "[learn][dqn]") {
  mdp::test::ChainVectorEnvironment env(4);
  for (const bool double_q : {false, true}) {
    CAPTURE(double_q);
    mdp::DqnSettings s;
    s.double_q = double_q;
    s.hidden = {5};
    s.gamma = 0.9;
    mdp::Rng init(3);
    mdp::Dqn learner(env, s, init);
    // Make the online and target networks differ, so that selecting with the wrong one shows.
    mdp::ReplayBatch b;
    b.states = Eigen::MatrixXd::Identity(4, 4);
    b.next_states = Eigen::MatrixXd::Identity(4, 4).rowwise().reverse();
    b.actions = {0, 1, 1, 0};
    b.rewards = Eigen::Vector4d(0.5, -1.0, 0.0, 2.0);
    b.continues = Eigen::Vector4d(1, 1, 0, 1);
    for (int k = 0; k < 5; ++k) learner.train_on(b);
    REQUIRE(learner.online().parameters() != learner.target().parameters());
    mdp::DqnStepTrace trace;
    const Eigen::VectorXd y = learner.targets(b, &trace);
    for (int j = 0; j < 4; ++j) {
      std::vector<double> q_online(2), q_target(2);
      const std::vector<double> next(b.next_states.col(j).data(), b.next_states.col(j).data() + 4);
      learner.online().predict_one(next, q_online);
      learner.target().predict_one(next, q_target);
      const int select =
          double_q ? (q_online[1] > q_online[0] ? 1 : 0) : (q_target[1] > q_target[0] ? 1 : 0);
      const double expected = b.rewards[j] + 0.9 * b.continues[j] * q_target[select];
      CHECK(y[j] == Approx(expected).epsilon(1e-12));
      CHECK(trace.next_actions[static_cast<std::size_t>(j)] == select);
    }
    CHECK(y[2] == 0.0);  // terminal successor: the reward alone
  }
}

TEST_CASE("dqn copies the target network on its schedule", "[learn][dqn]") {
  mdp::test::ChainVectorEnvironment env(5);
  mdp::DqnSettings s;
  s.hidden = {4};
  s.learning_starts = 1;
  s.train_frequency = 1;
  s.gradient_steps = 1;
  s.batch_size = 2;
  s.target_update = 7;
  mdp::Rng init(1), rng(2);
  mdp::Dqn learner(env, s, init);
  dqn_test_train(learner, env, 6, rng);
  CHECK(learner.updates() == 6);
  CHECK(learner.online().parameters() != learner.target().parameters());
  dqn_test_train(learner, env, 1, rng);  // step 7: copy after the update
  CHECK(learner.online().parameters() == learner.target().parameters());
  // Episodes as the unit: copied at the end of every 2nd episode only.
  s.target_unit = mdp::TargetUpdateUnit::episodes;
  s.target_update = 2;
  mdp::Dqn by_episode(env, s, init);
  by_episode.start_episode(env.reset(rng));
  for (int k = 0; k < 3; ++k) {
    const int a = 1;
    const auto r = env.step(a, rng);
    by_episode.observe({a, r.reward, env.observation(), r.terminated, r.truncated}, rng);
  }
  by_episode.end_episode();
  CHECK(by_episode.online().parameters() != by_episode.target().parameters());
  by_episode.end_episode();
  CHECK(by_episode.online().parameters() == by_episode.target().parameters());
}

TEST_CASE("dqn presets and parameters", "[learn][dqn]") {
  const mdp::DqnSettings standard = mdp::dqn_settings(dqn_test_parameters({}), false);
  CHECK(standard.train_frequency == 256);
  CHECK(standard.gradient_steps == 128);
  CHECK(standard.target_unit == mdp::TargetUpdateUnit::steps);
  const mdp::DqnSettings report =
      mdp::dqn_settings(dqn_test_parameters({{"preset", "report"}, {"network", "256,256"}}), true);
  CHECK(report.double_q);
  CHECK(report.draw_size == 64);
  CHECK(report.batch_size == 32);
  CHECK(report.gradient_steps == 5);
  CHECK(report.train_frequency == 1);
  CHECK(report.target_update == 50);
  CHECK(report.target_unit == mdp::TargetUpdateUnit::episodes);
  CHECK(report.epsilon_start == 0.1);
  CHECK(report.epsilon_end == 0.1);
  CHECK(report.hidden == std::vector<int>{256, 256});
  CHECK(mdp::dqn_preset_episodes("report") == 250);
  CHECK(mdp::dqn_preset_steps("standard") == 50000);
  CHECK_THROWS_WITH(
      mdp::dqn_settings(dqn_test_parameters({{"preset", "report"}, {"batch_size", "100"}}), false),
      Catch::Contains("must not exceed draw_size"));
  CHECK_THROWS_AS(dqn_test_parameters({{"network", "12,-3"}}), mdp::InvalidArgument);
  CHECK_THROWS_AS(dqn_test_parameters({{"lr", "0.1"}}), mdp::InvalidArgument);
  const mdp::VectorAlgorithmInfo info = mdp::dqn_algorithm(true);
  CHECK(info.name == "double-dqn");
  mdp::test::ChainVectorEnvironment env(3);
  mdp::Rng init(1);
  CHECK(info.make(env, dqn_test_parameters({{"network", "8"}}), init)->algorithm() == "double-dqn");
}

TEST_CASE("dqn learns the corridor's optimal action values", "[learn][dqn]") {
  // A 6-state corridor, γ = 0.9: Q* ranges from 0.59 to 1 and the two actions of a state differ
  // by at least 0.9^4·(1 − 0.81) ≈ 0.12. 3,000 steps with a 32-unit network, a training step
  // every step and the target copied every 50: for each of 3 seeds every Q(s, a) must be within
  // 0.1 of Q* and the greedy policy must go right everywhere. Bootstrapped regression on a
  // deterministic task converges to well under 0.01 here; 0.1 leaves room for the exploration
  // that still runs at the end (ε = 0.1) without admitting a wrong ordering of the actions.
  for (const bool double_q : {false, true})
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      CAPTURE(double_q, seed);
      mdp::test::ChainVectorEnvironment env(6, 0.9, 50);
      mdp::DqnSettings s;
      s.double_q = double_q;
      s.hidden = {32};
      s.gamma = 0.9;
      s.learning_starts = 100;
      s.train_frequency = 1;
      s.gradient_steps = 1;
      s.batch_size = 32;
      s.target_update = 50;
      s.epsilon_start = 1.0;
      s.epsilon_end = 0.1;
      s.epsilon_decay_steps = 1000;
      s.optimizer.learning_rate = 3e-3;
      mdp::Rng init(seed, 0), rng(seed, 1);
      mdp::Dqn learner(env, s, init);
      dqn_test_train(learner, env, 3000, rng);
      for (int st = 0; st < 5; ++st) {
        std::vector<double> q(2);
        learner.action_values(env.one_hot(st), q);
        CHECK(q[0] == Approx(mdp::test::chain_q_star(6, 0.9, st, 0)).margin(0.1));
        CHECK(q[1] == Approx(mdp::test::chain_q_star(6, 0.9, st, 1)).margin(0.1));
        CHECK(learner.greedy_action(env.one_hot(st)) == 1);
      }
    }
}

TEST_CASE("mlp-q is online semi-gradient Q-learning and learns the corridor", "[learn][dqn]") {
  // mlp-q is a Dqn with a memory of one and the target copied after every update: each
  // gradient step must use exactly the transition just observed. Checked by the memory's
  // contents, then by learning: as for DQN, every Q within 0.1 of Q* on the 6-state corridor
  // (3 seeds; online SGD needs more steps than replay, hence 6,000).
  const mdp::VectorAlgorithmInfo info = mdp::mlp_q_algorithm();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    mdp::test::ChainVectorEnvironment env(6, 0.9, 50);
    const mdp::ParameterSet p("learner 'mlp-q'", info.parameters,
                              {{"network", "32"},
                               {"gamma", "0.9"},
                               {"learning_rate", "0.05"},
                               {"epsilon_end", "0.1"},
                               {"epsilon_decay_steps", "1000"}});
    mdp::Rng init(seed, 0), rng(seed, 1);
    const mdp::DqnSettings s = mdp::mlp_q_settings(p);
    mdp::Dqn learner(env, s, init, "mlp-q");
    CHECK(learner.algorithm() == "mlp-q");
    dqn_test_train(learner, env, 6000, rng);
    CHECK(learner.memory().size() == 1);
    CHECK(learner.updates() == 6000);
    for (int st = 0; st < 5; ++st) {
      std::vector<double> q(2);
      learner.action_values(env.one_hot(st), q);
      CHECK(q[0] == Approx(mdp::test::chain_q_star(6, 0.9, st, 0)).margin(0.1));
      CHECK(q[1] == Approx(mdp::test::chain_q_star(6, 0.9, st, 1)).margin(0.1));
    }
  }
}
