#pragma once
/// @file
/// The inverted pendulum on a cart of Wang, Tanaka & Griffin (1996), as used by Lagoudakis &
/// Parr (LSPI, JMLR 2003, §9.1): the continuous plant, its RK4 integrator, and the noisy
/// simulator that both pendulum tasks fly on (see docs/pendulum.md and
/// ../shared/notes/pendulum.md §1).
///
/// The state is (θ, ω): θ = 0 upright, positive clockwise; a force u > 0 pushes the cart right
/// and drives θ negative. The cart's position and velocity are not part of the state (the
/// track is unbounded). The equation of motion is
///
///     θ̈ = (g sin θ − a m l ω² sin(2θ)/2 − a cos θ · u) / (4l/3 − a m l cos² θ),  a = 1/(m+M)
///
/// with l the pivot-to-centre-of-mass distance (half the pole's length: the 4l/3 term is the
/// moment of inertia 4/3·m·l² of a uniform rod about its end).

#include <cmath>
#include <numbers>

#include "mdp/util/random.hpp"

namespace mdp::problems {

/// The plant's physical parameters (what system identification fits).
struct PendulumPlant {
  double g = 9.8;  ///< gravity (m/s²)
  double m = 2.0;  ///< pole mass (kg)
  double M = 8.0;  ///< cart mass (kg)
  double l = 0.5;  ///< pivot to the pole's centre of mass (m): half the pole's length

  /// The angular acceleration θ̈ at (θ, ω) under force u (N): the equation in the file notes.
  double acceleration(double theta, double omega, double u) const noexcept {
    const double a = 1.0 / (m + M);
    const double c = std::cos(theta), s = std::sin(theta);
    // sin(2θ)/2 = sin θ cos θ.
    return (g * s - a * m * l * omega * omega * s * c - a * c * u) /
           (4.0 * l / 3.0 - a * m * l * c * c);
  }

  /// The growth rate at the top (= small-oscillation frequency at the bottom),
  /// sqrt(g / (4l/3 − a m l)): 4.16 rad/s for the default plant.
  double natural_frequency() const noexcept {
    return std::sqrt(g / (4.0 * l / 3.0 - m * l / (m + M)));
  }
  /// dθ̈/du at θ = 0: −a / (4l/3 − a m l), −0.176 rad/s² per N for the default plant.
  double force_gain() const noexcept {
    const double a = 1.0 / (m + M);
    return -a / (4.0 * l / 3.0 - a * m * l);
  }
};

/// A point of the pendulum's continuous state space.
struct PendulumState {
  double theta = 0.0;  ///< angle from upright (rad), positive clockwise
  double omega = 0.0;  ///< angular velocity (rad/s)
};

/// θ wrapped into [−π, π).
inline double wrap_angle(double theta) noexcept {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double t = std::fmod(theta + std::numbers::pi, two_pi);
  if (t < 0.0) t += two_pi;
  const double w = t - std::numbers::pi;
  return w < std::numbers::pi ? w : -std::numbers::pi;
}

/// Integrates the plant for `duration` seconds under the constant force `u` (zero-order hold)
/// with `substeps` steps of classical fourth-order Runge–Kutta. With 10 sub-steps over 0.1 s
/// the one-step error is about 4e-8 rad (notes §1; tested against a much finer RK4).
PendulumState integrate_rk4(const PendulumPlant& plant, PendulumState x, double u, double duration,
                            int substeps) noexcept;

/// The noisy simulator both tasks fly on: every control period `dt` the commanded force plus
/// uniform noise U(−noise, noise) is held while the plant is integrated with RK4.
struct PendulumSimulator {
  PendulumPlant plant;  ///< the physical parameters
  double dt = 0.1;      ///< control period (s)
  int substeps = 10;    ///< RK4 sub-steps per control period
  double noise = 10.0;  ///< half-width of the uniform actuator noise (N)

  /// One control period from `x` under commanded force `u`; draws the noise from `rng`
  /// (exactly one uniform draw, even when `noise` is 0, so streams stay aligned).
  PendulumState step(PendulumState x, double u, Rng& rng) const noexcept {
    const double applied = u + noise * (2.0 * rng.uniform() - 1.0);
    return integrate_rk4(plant, x, applied, dt, substeps);
  }
  /// One control period without noise (the force is applied exactly).
  PendulumState step_exact(PendulumState x, double u) const noexcept {
    return integrate_rk4(plant, x, u, dt, substeps);
  }
  /// Throws `InvalidArgument` unless every parameter is physical (positive masses, length,
  /// period, at least one sub-step, non-negative noise).
  void validate() const;
};

}  // namespace mdp::problems
