// The continuous tasks (cart-pole, mountain car, the pendulum tasks as vector environments),
// their registry, and the discretiser adapter that the tabular cart-pole and pendulum now are.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "mdp/env/discretised_environment.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/cartpole_environment.hpp"
#include "mdp/problems/cartpole_task.hpp"
#include "mdp/problems/continuous.hpp"
#include "mdp/problems/mountain_car.hpp"
#include "mdp/problems/pendulum_environment.hpp"

using namespace mdp::problems;

TEST_CASE("tabular cart-pole is the bare simulator through its grid", "[problems][cartpole][env]") {
  // The adapter must reproduce, draw for draw, what the tabular environment computed before it
  // became an adapter: reset from the same stream, cartpole_step, the cell of
  // CartPoleDiscretisation::cell_of, END on termination, truncation at the limit.
  for (int bins : {1, 3, 6, 10}) {
    CartPoleDiscretisation d;
    d.bins = bins;
    CartPoleEnvironment env(d, 0.99, 200);
    CHECK(env.num_states() == d.num_states());
    CHECK(env.state_names() == d.state_names());
    mdp::Rng a(11, static_cast<std::uint64_t>(bins)), b(11, static_cast<std::uint64_t>(bins));
    mdp::Rng policy(2, 0);
    for (int e = 0; e < 30; ++e) {
      mdp::StateIndex s = env.reset(a);
      CartPoleState x = cartpole_reset(b);
      REQUIRE(s == d.cell_of(x));
      for (int t = 1;; ++t) {
        const int action = static_cast<int>(policy.below(2));
        const mdp::StepResult r = env.step(action, a);
        x = cartpole_step(d.plant, x, action);
        const bool done = cartpole_terminated(d.plant, x);
        REQUIRE(r.terminated == done);
        REQUIRE(r.next == (done ? d.terminal() : d.cell_of(x)));
        REQUIRE(r.reward == 1.0);
        REQUIRE(r.truncated == (!done && t >= 200));
        REQUIRE(env.continuous_state().theta == x.theta);
        if (r.terminated || r.truncated) break;
      }
    }
    // The clone is independent and starts fresh.
    auto c = env.clone();
    CHECK(c->num_states() == env.num_states());
    CHECK(c->name() == "cartpole (bins " + std::to_string(bins) + ")");
  }
}

TEST_CASE("swing-up pendulum environment is its simulator through the cells",
          "[problems][pendulum][env]") {
  // The swing-up never terminates (no FAIL cell); the observation is the wrapped angle and the
  // cell is the task's, so the tabular view sees what it saw before.
  const PendulumTask task = PendulumTask::swingup();
  PendulumEnvironment env(task);
  CHECK(env.num_states() == task.num_states());
  CHECK(env.state_names() == task.state_names());
  mdp::Rng a(4, 0), b(4, 0);
  CHECK(env.reset(a) == task.cell_of(task.sample_start(b)));
  PendulumState x = task.sample_start(b);
  mdp::Rng policy(9, 0);
  for (int t = 1; t <= 200; ++t) {
    const int action = static_cast<int>(policy.below(5));
    const mdp::StepResult r = env.step(action, a);
    x = task.simulator.step(x, task.forces[static_cast<std::size_t>(action)], b);
    REQUIRE(r.next == task.cell_of(x));
    REQUIRE(r.reward == task.reward(x, r.next));
    REQUIRE_FALSE(r.terminated);
    REQUIRE(r.truncated == (t == 200));
  }
}

TEST_CASE("cartpole task: CartPole-v1 limits, truncation is not termination",
          "[problems][cartpole][continuous]") {
  CartPoleTask task;
  CHECK(task.max_episode_steps() == 500);
  CHECK(task.observation_size() == 4);
  CHECK(task.num_actions() == 2);
  mdp::Rng rng(1, 0);
  const auto s0 = task.reset(rng);
  for (double v : s0) CHECK(std::abs(v) <= 0.05);
  // The balancing feedback law of test_cartpole.cpp lasts the 500 steps and is truncated.
  mdp::VectorStepResult r;
  int steps = 0;
  do {
    const auto s = task.observation();
    r = task.step(s[2] + 0.5 * s[3] > 0 ? 1 : 0, rng);
    ++steps;
  } while (!r.terminated && !r.truncated);
  CHECK(steps == 500);
  CHECK(r.truncated);
  CHECK_FALSE(r.terminated);
  // Pushing right forever terminates at |θ| > 12°, with the +1 of that step.
  task.reset(rng);
  do r = task.step(1, rng);
  while (!r.terminated && !r.truncated);
  CHECK(r.terminated);
  CHECK(r.reward == 1.0);
  CHECK(task.observation()[2] < -12.0 * std::numbers::pi / 180.0);
}

TEST_CASE("mountain car follows Example 10.1", "[problems][mountain-car][continuous]") {
  MountainCarDynamics dyn;
  // By hand: v' = 0 + 0.001·(+1) − 0.0025·cos(3·(−0.5)) = 0.001 − 0.0025·0.0707372017 =
  // 0.000823157; x' = −0.5 + v'.
  MountainCarState s = dyn.step({-0.5, 0.0}, 2);
  CHECK(s.v == Approx(0.000823157).epsilon(1e-6));
  CHECK(s.x == Approx(-0.5 + 0.000823157).epsilon(1e-9));
  // The velocity is bounded by 0.07.
  CHECK(dyn.step({-std::numbers::pi / 6, 0.0699}, 2).v == 0.07);  // cos(3x) = 0: 0.0709 → 0.07
  // The inelastic left wall: x = −1.2 and v = 0.
  s = dyn.step({-1.19, -0.05}, 0);
  CHECK(s.x == -1.2);
  CHECK(s.v == 0.0);
  // Reaching 0.5 is the goal.
  CHECK(dyn.at_goal(dyn.step({0.49, 0.05}, 2)));

  MountainCarTask task;
  mdp::Rng rng(3, 0);
  for (int e = 0; e < 50; ++e) {
    const auto s0 = task.reset(rng);
    CHECK(s0[0] >= -0.6);
    CHECK(s0[0] < -0.4);
    CHECK(s0[1] == 0.0);
  }
  // Energy pumping (push in the direction of the velocity, ties forward) from (−0.5, 0) reaches
  // the goal in 124 steps: the count of an independent six-line Python simulation of the
  // equations of Example 10.1.
  task.reset_to({-0.5, 0.0});
  mdp::VectorStepResult r;
  int steps = 0;
  do {
    r = task.step(task.observation()[1] >= 0 ? 2 : 0, rng);
    ++steps;
    CHECK(r.reward == -1.0);
  } while (!r.terminated && steps < 1000);
  CHECK(r.terminated);
  CHECK(steps == 124);
}

TEST_CASE("continuous task registry", "[problems][continuous]") {
  std::vector<std::string> names;
  for (const auto& p : continuous_problems()) names.push_back(p.name);
  CHECK(names == std::vector<std::string>{"cartpole", "mountain-car", "pendulum-balance",
                                          "pendulum-swingup"});
  auto cp = make_vector_environment("cartpole:max_steps=200,gamma=0.9");
  CHECK(cp->max_episode_steps() == 200);
  CHECK(cp->discount() == 0.9);
  auto mc = make_vector_environment("mountain-car");
  CHECK(mc->num_actions() == 3);
  CHECK(mc->discount() == 1.0);
  auto pb = make_vector_environment("pendulum-balance:reward=lspi,noise=0");
  CHECK(pb->num_actions() == 5);
  CHECK(is_continuous_problem("pendulum-swingup:noise=1"));
  CHECK_FALSE(is_continuous_problem("cliff-walk"));
  CHECK_THROWS_WITH(
      make_vector_environment("cart-pole"),
      Catch::Contains("unknown continuous task 'cart-pole'") && Catch::Contains("mountain-car"));
  CHECK_THROWS_WITH(make_vector_environment("cartpole:bins=3"),
                    Catch::Contains("bins") && Catch::Contains("max_steps"));
  CHECK_THROWS_AS(make_vector_environment("cartpole:gamma=0"), mdp::InvalidArgument);
  CHECK_THROWS_AS(make_vector_environment("pendulum-balance:reward=huge"), mdp::InvalidArgument);
}

TEST_CASE("grid discretiser cells by hand", "[env][discretiser]") {
  // x over [0, 1] in 4 bins, y over [−1, 1] in 2 bins; x outermost.
  mdp::GridDiscretiser g({0.0, -1.0}, {1.0, 1.0}, {4, 2}, {"x", "y"});
  CHECK(g.num_cells() == 8);
  const double a[] = {0.3, 0.5}, b[] = {-5.0, -5.0}, c[] = {0.99, 7.0}, d[] = {0.25, 0.0};
  CHECK(g.cell_of(a) == 1 * 2 + 1);  // x bin 1, y bin 1
  CHECK(g.cell_of(b) == 0);          // clipped low
  CHECK(g.cell_of(c) == 3 * 2 + 1);  // clipped high
  CHECK(g.cell_of(d) == 1 * 2 + 1);  // lower edges belong to the upper bin
  CHECK(g.cell_names()[7] == "x3_y1");
  CHECK(g.centre(0) == std::vector<double>{0.125, -0.5});
  CHECK_THROWS_AS(mdp::GridDiscretiser({0.0}, {0.0}, {3}), mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::GridDiscretiser({0.0}, {1.0}, {0}), mdp::InvalidArgument);

  // Mountain car through a 5×5 grid: the tabular view keeps the task's rewards and ends in END.
  mdp::DiscretisedEnvironment env(
      std::make_unique<MountainCarTask>(1.0, 0),
      std::make_shared<mdp::GridDiscretiser>(
          std::vector<double>{-1.2, -0.07}, std::vector<double>{0.5, 0.07}, std::vector<int>{5, 5}),
      "END");
  CHECK(env.num_states() == 26);
  CHECK(env.is_terminal(25));
  mdp::Rng rng(1, 0);
  env.reset(rng);
  mdp::StepResult r;
  int steps = 0;
  do {
    const auto& v = env.continuous().observation();
    r = env.step(v[1] >= 0 ? 2 : 0, rng);
    ++steps;
  } while (!r.terminated && steps < 1000);
  CHECK(r.terminated);
  CHECK(r.next == 25);
  CHECK(r.reward == -1.0);
}
