// The pendulum as an Environment, and Q(λ) trained on it (the model-free side of issue 7).

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "mdp/learn/learner.hpp"
#include "mdp/problems/pendulum_environment.hpp"

using namespace mdp::problems;

TEST_CASE("pendulum environment replays the simulator", "[problems][pendulum][env]") {
  const PendulumTask task = PendulumTask::balance();
  PendulumEnvironment env(task);
  CHECK(env.num_states() == 1324);
  CHECK(env.max_episode_steps() == 3000);
  CHECK(env.actions(0).size() == 5);
  CHECK(env.is_terminal(task.fail_state()));
  CHECK(env.discount() == 0.99);
  CHECK(env.action_names()[4] == "F50");
  // The same stream drives the environment and a bare simulator identically.
  mdp::Rng a(3, 0), b(3, 0);
  const mdp::StateIndex s0 = env.reset(a);
  PendulumState x = task.sample_start(b);
  CHECK(s0 == task.cell_of(x));
  CHECK(std::abs(x.theta) <= 0.2);
  for (int t = 0; t < 50; ++t) {
    const int action = t % 5;
    const mdp::StepResult r = env.step(action, a);
    x = task.simulator.step(x, task.forces[static_cast<std::size_t>(action)], b);
    REQUIRE(env.continuous_state().theta == x.theta);
    REQUIRE(env.continuous_state().omega == x.omega);
    REQUIRE(r.next == (task.failed(x) ? task.fail_state() : task.cell_of(x)));
    REQUIRE(r.reward == task.reward(x, r.next));
    REQUIRE(r.terminated == task.failed(x));
    if (r.terminated) break;
  }
}

TEST_CASE("pendulum environment terminates past horizontal and truncates at the limit",
          "[problems][pendulum][env]") {
  PendulumTask task = PendulumTask::balance();
  PendulumEnvironment env(task);
  mdp::Rng rng(1, 0);
  // Pushing with +50 N every step knocks the pole over (θ negative) within a few seconds.
  env.reset(rng);
  int steps = 0;
  mdp::StepResult r;
  do {
    r = env.step(4, rng);
    ++steps;
  } while (!r.terminated && !r.truncated);
  CHECK(r.terminated);
  CHECK_FALSE(r.truncated);
  CHECK(r.next == task.fail_state());
  CHECK(env.continuous_state().theta <= -std::numbers::pi / 2);
  CHECK(r.reward == Approx(-100.0));
  CHECK(steps < 50);
  // A swing-up episode never terminates; it is cut at 200 steps.
  PendulumEnvironment swing(PendulumTask::swingup());
  CHECK(swing.reset(rng) == PendulumTask::swingup().cell_of({std::numbers::pi, 0.0}));
  steps = 0;
  do {
    r = swing.step(2, rng);
    ++steps;
  } while (!r.terminated && !r.truncated);
  CHECK(r.truncated);
  CHECK_FALSE(r.terminated);
  CHECK(steps == 200);
  // Clones start fresh and share nothing mutable.
  auto c = swing.clone();
  c->reset(rng);
  c->step(0, rng);
  CHECK(swing.episode_steps() == 200);
}
