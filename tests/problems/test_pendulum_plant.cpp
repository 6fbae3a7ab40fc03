// The pendulum plant: its equation of motion against an independent derivation, and the RK4
// integrator's one-step error against a reference (notes §1).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mdp/problems/pendulum.hpp"

using mdp::problems::integrate_rk4;
using mdp::problems::PendulumPlant;
using mdp::problems::PendulumState;
using mdp::problems::wrap_angle;

namespace {

// θ̈ from the cart-pole's Lagrangian, derived independently of the Wang–Tanaka–Griffin form.
// Cart at x (to the right), pole at θ from upright, positive clockwise (leaning right), so its
// centre of mass is at (x + l sin θ, l cos θ); a uniform rod has inertia (4/3) m l² about the
// pivot; u pushes the cart to the right. Lagrange's equations are the linear system
//   (M + m) ẍ + m l cos θ · θ̈ = u + m l ω² sin θ
//   m l cos θ · ẍ + (4/3) m l² θ̈ = m g l sin θ
// solved here for θ̈ by Cramer's rule.
double lagrangian_acceleration(const PendulumPlant& p, double th, double w, double u) {
  const double a11 = p.M + p.m, a12 = p.m * p.l * std::cos(th);
  const double a21 = a12, a22 = 4.0 / 3.0 * p.m * p.l * p.l;
  const double b1 = u + p.m * p.l * w * w * std::sin(th);
  const double b2 = p.m * p.g * p.l * std::sin(th);
  return (a11 * b2 - a21 * b1) / (a11 * a22 - a12 * a21);
}

}  // namespace

TEST_CASE("pendulum acceleration matches the Lagrangian derivation", "[problems][pendulum]") {
  const PendulumPlant plants[] = {{}, {9.8, 1.0, 3.0, 0.8}, {9.81, 0.3, 12.0, 0.2}};
  for (const auto& p : plants)
    for (double th = -3.1; th <= 3.1; th += 0.37)
      for (double w = -6.0; w <= 6.0; w += 1.7)
        for (double u : {-50.0, -7.0, 0.0, 10.0, 50.0}) {
          const double ref = lagrangian_acceleration(p, th, w, u);
          REQUIRE(p.acceleration(th, w, u) == Approx(ref).margin(1e-12).epsilon(1e-12));
        }
  // The sign convention of the notes: at upright a push to the right drives θ negative.
  CHECK(PendulumPlant{}.acceleration(0.0, 0.0, 10.0) < 0.0);
}

TEST_CASE("pendulum derived constants are those of the notes", "[problems][pendulum]") {
  const PendulumPlant p;
  // Notes §1: growth rate at the top = small-oscillation frequency at the bottom, 4.16 rad/s;
  // force gain 0.176 rad/s² per N.
  CHECK(p.natural_frequency() == Approx(4.16).margin(0.005));
  CHECK(p.force_gain() == Approx(-0.176).margin(0.0005));
  CHECK((p.acceleration(0, 0, 1.0) - p.acceleration(0, 0, 0.0)) == Approx(p.force_gain()));
  // The linearisation at the top: dθ̈/dθ = g/(4l/3 − a m l) = ω_n².
  const double h = 1e-6;
  const double slope = (p.acceleration(h, 0, 0) - p.acceleration(-h, 0, 0)) / (2 * h);
  CHECK(slope == Approx(p.natural_frequency() * p.natural_frequency()).epsilon(1e-6));
  // A constant force deflects the hanging pole by atan(a u / g): 27° for 50 N (equilibrium of
  // g sin θ = a u cos θ on the hanging branch, where sin θ and cos θ are both negative).
  const double hang = std::numbers::pi + std::atan(50.0 / 10.0 / 9.8);
  CHECK(std::atan(50.0 / 10.0 / 9.8) * 180 / std::numbers::pi == Approx(27.0).margin(0.1));
  CHECK(std::abs(p.acceleration(hang, 0.0, 50.0)) < 1e-12);
}

TEST_CASE("pendulum small oscillations at the bottom have period 1.51 s", "[problems][pendulum]") {
  // Released at 0.01 rad from hanging, the pole swings with period 2π/ω_n = 1.51 s: time the
  // zero crossings of θ − π over 15 s of noise-free flight.
  const PendulumPlant p;
  PendulumState x{std::numbers::pi + 0.01, 0.0};
  double last = x.theta - std::numbers::pi, first_cross = -1.0, last_cross = -1.0;
  int crossings = 0;
  const double dt = 0.001;
  for (int k = 1; k <= 15000; ++k) {
    x = integrate_rk4(p, x, 0.0, dt, 1);
    const double d = x.theta - std::numbers::pi;
    if ((last < 0) != (d < 0)) {
      const double t = (k - 1 + last / (last - d)) * dt;  // linear interpolation
      if (crossings == 0) first_cross = t;
      last_cross = t;
      ++crossings;
    }
    last = d;
  }
  REQUIRE(crossings >= 10);
  const double period = 2.0 * (last_cross - first_cross) / (crossings - 1);
  // Amplitude 0.01 rad lengthens the period by a factor 1 + θ0²/16 ≈ 1 + 6e-6.
  CHECK(period == Approx(2.0 * std::numbers::pi / p.natural_frequency()).epsilon(1e-4));
  CHECK(period == Approx(1.51).margin(0.005));
}

TEST_CASE("RK4 with 10 sub-steps has the one-step error of the notes", "[problems][pendulum]") {
  // Reference: the same plant integrated with RK4 at 1000 sub-steps per 0.1 s, whose own error
  // is (10/1000)^4 = 1e-8 times that of 10 sub-steps — far below what is measured here. The
  // notes' table (against DOP853 at rtol 1e-12, over θ ∈ [−π, π], ω ∈ [−6, 6],
  // u ∈ {−50, 0, 50}): RK4×10 max error 4.1e-8 rad and 2.1e-7 rad/s; RK4×4 1.6e-6 and 7.5e-6;
  // one RK4 step 4.9e-4 and 1.9e-3.
  const PendulumPlant p;
  double err10_th = 0, err10_w = 0, err4_th = 0, err4_w = 0, err1_th = 0, err1_w = 0;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 24; ++j)
      for (double u : {-50.0, 0.0, 50.0}) {
        const PendulumState x{-std::numbers::pi + i * std::numbers::pi / 20, -6.0 + j * 0.5};
        const PendulumState ref = integrate_rk4(p, x, u, 0.1, 1000);
        const PendulumState a = integrate_rk4(p, x, u, 0.1, 10);
        const PendulumState b = integrate_rk4(p, x, u, 0.1, 4);
        const PendulumState c = integrate_rk4(p, x, u, 0.1, 1);
        err10_th = std::max(err10_th, std::abs(a.theta - ref.theta));
        err10_w = std::max(err10_w, std::abs(a.omega - ref.omega));
        err4_th = std::max(err4_th, std::abs(b.theta - ref.theta));
        err4_w = std::max(err4_w, std::abs(b.omega - ref.omega));
        err1_th = std::max(err1_th, std::abs(c.theta - ref.theta));
        err1_w = std::max(err1_w, std::abs(c.omega - ref.omega));
      }
  INFO("RK4x10 " << err10_th << " " << err10_w << "; RK4x4 " << err4_th << " " << err4_w
                 << "; RK4x1 " << err1_th << " " << err1_w);
  // Our grid (41 × 25 × 3 points) is not the notes' scan, so the maxima differ somewhat; a
  // factor of 2 either way is the tolerance — an integrator bug would be off by orders.
  CHECK(err10_th < 2 * 4.1e-8);
  CHECK(err10_th > 4.1e-8 / 2);
  CHECK(err10_w < 2 * 2.1e-7);
  CHECK(err10_w > 2.1e-7 / 2);
  CHECK(err4_th < 2 * 1.6e-6);
  CHECK(err4_w < 2 * 7.5e-6);
  CHECK(err1_th < 2 * 4.9e-4);
  CHECK(err1_w < 2 * 1.9e-3);
  // Fourth order: 2.5 times the step gives about 2.5^4 = 39 times the error.
  CHECK(err4_th / err10_th == Approx(39.0).epsilon(0.35));
}

TEST_CASE("pendulum angle wrapping", "[problems][pendulum]") {
  constexpr double pi = std::numbers::pi;
  CHECK(wrap_angle(0.0) == 0.0);
  CHECK(wrap_angle(pi) == -pi);
  CHECK(wrap_angle(-pi) == -pi);
  CHECK(wrap_angle(3 * pi) == Approx(-pi));
  CHECK(wrap_angle(2 * pi + 0.5) == Approx(0.5));
  CHECK(wrap_angle(-2 * pi - 0.5) == Approx(-0.5));
  for (double th = -20.0; th < 20.0; th += 0.173) {
    const double w = wrap_angle(th);
    REQUIRE(w >= -pi);
    REQUIRE(w < pi);
    REQUIRE(std::remainder(w - th, 2 * pi) == Approx(0.0).margin(1e-12));
  }
}
