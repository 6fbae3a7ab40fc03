// evaluate_greedy's termination and success rates, read by each task's termination_meaning():
// fixed policies flown on cart-pole, mountain car and the pendulum swing-up, the episodes
// counted again here with the task's own reset and step.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <span>

#include "mdp/experiment/vector_run.hpp"
#include "mdp/learn/vector_learner.hpp"
#include "mdp/problems/cartpole_task.hpp"
#include "mdp/problems/mountain_car.hpp"
#include "mdp/problems/pendulum_vector_task.hpp"

namespace {

// A fixed policy as a learner: its greedy action is policy(observation).
class PolicyLearner final : public mdp::VectorLearner {
 public:
  PolicyLearner(int actions, std::function<int(std::span<const double>)> policy)
      : actions_(actions), policy_(std::move(policy)) {}
  std::string algorithm() const override { return "fixed policy"; }
  void start_episode(std::span<const double>) override {}
  int act(mdp::Rng&) override { return 0; }
  void observe(const mdp::VectorTransition&, mdp::Rng&) override {}
  void end_episode() override {}
  void action_values(std::span<const double> s, std::span<double> q) const override {
    for (double& x : q) x = 0.0;
    q[static_cast<std::size_t>(policy_(s))] = 1.0;
  }
  int num_actions() const noexcept override { return actions_; }

 private:
  int actions_;
  std::function<int(std::span<const double>)> policy_;
};

// The episodes evaluate_greedy flies, counted again: how many terminated.
int count_terminations(mdp::VectorEnvironment& env, const PolicyLearner& l, int episodes,
                       std::uint64_t seed, std::int64_t max_steps) {
  mdp::Rng rng(seed);
  int terminated = 0;
  std::vector<double> q(static_cast<std::size_t>(l.num_actions()));
  for (int k = 0; k < episodes; ++k) {
    std::span<const double> s = env.reset(rng);
    for (std::int64_t len = 1;; ++len) {
      l.action_values(s, q);
      const int a = static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
      const mdp::VectorStepResult r = env.step(a, rng);
      s = env.observation();
      if (r.terminated) ++terminated;
      if (r.terminated || r.truncated || (max_steps > 0 && len >= max_steps)) break;
    }
  }
  return terminated;
}

}  // namespace

TEST_CASE("cart-pole: a success is an episode that lasted, so success = 1 - terminated",
          "[experiment][vector]") {
  mdp::problems::CartPoleTask task;  // CartPole-v1, 500 steps
  REQUIRE(task.termination_meaning() == mdp::TerminationMeaning::failure);
  // Pushing right whenever the pole leans right (θ > 0) keeps it up for the whole episode in
  // most starts; always pushing left drops it within a few dozen steps.
  const PolicyLearner lean(2, [](std::span<const double> s) { return s[2] > 0.0 ? 1 : 0; });
  const PolicyLearner left(2, [](std::span<const double>) { return 0; });
  for (const auto* l : {&lean, &left}) {
    for (const std::int64_t max_steps : {std::int64_t{0}, std::int64_t{5}}) {
      mdp::Rng rng(11);
      mdp::problems::CartPoleTask env;
      const mdp::GreedyEvaluation g = mdp::evaluate_greedy(*l, env, 20, rng, max_steps);
      mdp::problems::CartPoleTask again;
      const int terminated = count_terminations(again, *l, 20, 11, max_steps);
      CHECK(g.terminated_rate == terminated / 20.0);
      CHECK(g.success_rate == (20 - terminated) / 20.0);
      // Cut at 5 steps, no start falls: every episode is a success.
      if (max_steps == 5) CHECK(g.success_rate == 1.0);
      if (l == &left && max_steps == 0) CHECK(g.success_rate == 0.0);
    }
  }
}

TEST_CASE("mountain car: a success is reaching the flag, so success = terminated",
          "[experiment][vector]") {
  mdp::problems::MountainCarTask task(1.0, 500);
  REQUIRE(task.termination_meaning() == mdp::TerminationMeaning::goal);
  // Pushing with the velocity pumps energy in and reaches the flag; pushing right only never
  // climbs out of the valley.
  const PolicyLearner pump(3, [](std::span<const double> s) { return s[1] >= 0.0 ? 2 : 0; });
  const PolicyLearner right(3, [](std::span<const double>) { return 2; });
  for (const auto* l : {&pump, &right}) {
    mdp::Rng rng(5);
    mdp::problems::MountainCarTask env(1.0, 500);
    const mdp::GreedyEvaluation g = mdp::evaluate_greedy(*l, env, 10, rng);
    mdp::problems::MountainCarTask again(1.0, 500);
    const int terminated = count_terminations(again, *l, 10, 5, 0);
    CHECK(g.terminated_rate == terminated / 10.0);
    CHECK(g.success_rate == g.terminated_rate);
    CHECK(g.success_rate == (l == &pump ? 1.0 : 0.0));
  }
}

TEST_CASE("the pendulum swing-up has no success notion: its success rate is NaN",
          "[experiment][vector]") {
  mdp::problems::PendulumVectorTask env(mdp::problems::PendulumTask::swingup());
  CHECK(env.termination_meaning() == mdp::TerminationMeaning::neutral);
  CHECK(mdp::problems::PendulumVectorTask(mdp::problems::PendulumTask::balance())
            .termination_meaning() == mdp::TerminationMeaning::failure);
  const PolicyLearner zero(env.num_actions(), [](std::span<const double>) { return 0; });
  mdp::Rng rng(3);
  const mdp::GreedyEvaluation g = mdp::evaluate_greedy(zero, env, 2, rng, 50);
  CHECK(g.terminated_rate == 0.0);
  CHECK(std::isnan(g.success_rate));
}
