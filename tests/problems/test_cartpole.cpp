// The tabular cart-pole: Gymnasium's dynamics against the Lagrangian, termination, the
// discretisation, the environment, and the Q-learning experiment.

#include <catch2/catch.hpp>

#include <cmath>

#include "mdp/problems/cartpole.hpp"
#include "mdp/problems/cartpole_environment.hpp"

using namespace mdp::problems;

TEST_CASE("cartpole step is Gymnasium's explicit Euler on the Lagrangian dynamics",
          "[problems][cartpole]") {
  // Lagrange's equations of the frictionless cart-pole (cart M, pole m with centre of mass at
  // l and inertia (4/3) m l² about the pivot, θ from upright, force F on the cart):
  //   (M + m) ẍ + m l cos θ · θ̈ = F + m l θ̇² sin θ
  //   cos θ · ẍ + (4/3) l θ̈ = g sin θ
  // solved for (ẍ, θ̈) by Cramer's rule; Gymnasium then advances every variable by τ.
  const CartPolePlant p;
  mdp::Rng rng(2, 0);
  for (int k = 0; k < 200; ++k) {
    const CartPoleState s{rng.uniform(-2, 2), rng.uniform(-3, 3), rng.uniform(-0.3, 0.3),
                          rng.uniform(-3, 3)};
    for (int action : {0, 1}) {
      const double F = action == 1 ? 10.0 : -10.0;
      const double a11 = p.masscart + p.masspole, a12 = p.masspole * p.length * std::cos(s.theta);
      const double a21 = std::cos(s.theta), a22 = 4.0 / 3.0 * p.length;
      const double b1 = F + p.masspole * p.length * s.theta_dot * s.theta_dot * std::sin(s.theta);
      const double b2 = p.gravity * std::sin(s.theta);
      const double det = a11 * a22 - a12 * a21;
      const double xacc = (b1 * a22 - a12 * b2) / det, thacc = (a11 * b2 - a21 * b1) / det;
      const CartPoleState n = cartpole_step(p, s, action);
      REQUIRE(n.x == Approx(s.x + 0.02 * s.x_dot).margin(1e-14));
      REQUIRE(n.theta == Approx(s.theta + 0.02 * s.theta_dot).margin(1e-14));
      REQUIRE(n.x_dot == Approx(s.x_dot + 0.02 * xacc).margin(1e-12));
      REQUIRE(n.theta_dot == Approx(s.theta_dot + 0.02 * thacc).margin(1e-12));
    }
  }
}

TEST_CASE("cartpole terminates beyond 2.4 m and 12 degrees", "[problems][cartpole]") {
  const CartPolePlant p;
  CHECK_FALSE(cartpole_terminated(p, {2.4, 0, 0, 0}));
  CHECK(cartpole_terminated(p, {2.4000001, 0, 0, 0}));
  CHECK(cartpole_terminated(p, {-2.41, 0, 0, 0}));
  CHECK_FALSE(cartpole_terminated(p, {0, 0, 0.2094, 0}));
  CHECK(cartpole_terminated(p, {0, 0, 0.2095, 0}));
  CHECK(cartpole_terminated(p, {0, 0, -0.2095, 0}));
  CHECK(p.theta_threshold == Approx(0.20944).epsilon(1e-5));
}

TEST_CASE("cartpole random policy lasts about 22 steps", "[problems][cartpole]") {
  // A uniformly random policy on CartPole survives 22 steps on average (the figure widely
  // reported for Gymnasium's CartPole). Over 4000 episodes the standard error of the mean is
  // about 0.2 steps (episode lengths have a standard deviation near 12); the window 20–25
  // allows for the spread of the reported figure itself.
  CartPoleEnvironment env;
  mdp::Rng rng(5, 0);
  double total = 0.0;
  for (int e = 0; e < 4000; ++e) {
    env.reset(rng);
    for (;;) {
      const mdp::StepResult r = env.step(static_cast<int>(rng.below(2)), rng);
      total += r.reward;  // +1 on every step, the terminating one included
      if (r.terminated || r.truncated) break;
    }
  }
  const double mean = total / 4000;
  CHECK(mean > 20.0);
  CHECK(mean < 25.0);
}

TEST_CASE("cartpole discretisation and environment", "[problems][cartpole]") {
  CartPoleDiscretisation d;
  d.bins = 6;
  CHECK(d.num_states() == 6 * 6 * 6 * 6 + 1);
  const auto names = d.state_names();
  CHECK(names.back() == "END");
  CHECK(names[d.cell_of({-2.4, -2.0, -0.2094, -3.0})] == "x0_v0_t0_w0");
  CHECK(names[d.cell_of({2.4, 2.0, 0.2094, 3.0})] == "x5_v5_t5_w5");
  CHECK(names[d.cell_of({0.0, 0.0, 0.0, 0.0})] == "x3_v3_t3_w3");  // 0 is the lower edge of bin 3
  CHECK(names[d.cell_of({-1e-9, -1e-9, -1e-9, -1e-9})] == "x2_v2_t2_w2");
  CHECK(names[d.cell_of({0.0, 50.0, 0.0, -50.0})] == "x3_v5_t3_w0");  // velocities clip
  d.bins = 0;
  CHECK_THROWS(d.validate());

  CartPoleEnvironment env;
  CHECK(env.max_episode_steps() == 200);
  CHECK(env.actions(0).size() == 2);
  CHECK(env.is_terminal(env.num_states() - 1));
  // Pushing right forever drops the pole to the left (θ < −12°) well before 200 steps.
  mdp::Rng rng(1, 0);
  env.reset(rng);
  mdp::StepResult r;
  int steps = 0;
  do {
    r = env.step(1, rng);
    ++steps;
  } while (!r.terminated && !r.truncated);
  CHECK(r.terminated);
  CHECK(r.reward == 1.0);
  CHECK(r.next == env.num_states() - 1);
  CHECK(env.continuous_state().theta < -0.2094);
  CHECK(steps < 60);
  // A simple feedback law — push towards where the pole is falling — keeps it up for 200 steps
  // (the sign convention: θ̇ > 0 is caught by pushing right).
  for (int e = 0; e < 10; ++e) {
    env.reset(rng);
    steps = 0;
    do {
      const auto& x = env.continuous_state();
      r = env.step(x.theta + 0.5 * x.theta_dot > 0 ? 1 : 0, rng);
      ++steps;
    } while (!r.terminated && !r.truncated);
    CHECK(r.truncated);
    CHECK(steps == 200);
  }
}
