#include "mdp/problems/cartpole.hpp"

#include <cmath>

#include "mdp/model/error.hpp"

namespace mdp::problems {

CartPoleState cartpole_step(const CartPolePlant& p, const CartPoleState& s, int action) noexcept {
  const double total_mass = p.masspole + p.masscart;
  const double polemass_length = p.masspole * p.length;
  const double force = action == 1 ? p.force_mag : -p.force_mag;
  const double costheta = std::cos(s.theta), sintheta = std::sin(s.theta);
  const double temp = (force + polemass_length * s.theta_dot * s.theta_dot * sintheta) / total_mass;
  const double thetaacc = (p.gravity * sintheta - costheta * temp) /
                          (p.length * (4.0 / 3.0 - p.masspole * costheta * costheta / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  // Gymnasium's default kinematics_integrator "euler": every variable from the old values.
  return {s.x + p.tau * s.x_dot, s.x_dot + p.tau * xacc, s.theta + p.tau * s.theta_dot,
          s.theta_dot + p.tau * thetaacc};
}

bool cartpole_terminated(const CartPolePlant& p, const CartPoleState& s) noexcept {
  return s.x < -p.x_threshold || s.x > p.x_threshold || s.theta < -p.theta_threshold ||
         s.theta > p.theta_threshold;
}

CartPoleState cartpole_reset(Rng& rng) noexcept {
  CartPoleState s;
  s.x = rng.uniform(-0.05, 0.05);
  s.x_dot = rng.uniform(-0.05, 0.05);
  s.theta = rng.uniform(-0.05, 0.05);
  s.theta_dot = rng.uniform(-0.05, 0.05);
  return s;
}

namespace {

int bin(double v, double limit, int bins) noexcept {
  const double f = std::floor((v + limit) / (2.0 * limit) * bins);
  if (!(f >= 0.0)) return 0;
  if (f >= bins - 1) return bins - 1;
  return static_cast<int>(f);
}

}  // namespace

StateIndex CartPoleDiscretisation::num_states() const noexcept {
  return bins * bins * bins * bins + 1;
}

StateIndex CartPoleDiscretisation::cell_of(const CartPoleState& s) const noexcept {
  const int i = bin(s.x, plant.x_threshold, bins);
  const int j = bin(s.x_dot, x_dot_limit, bins);
  const int k = bin(s.theta, plant.theta_threshold, bins);
  const int l = bin(s.theta_dot, theta_dot_limit, bins);
  return ((i * bins + j) * bins + k) * bins + l;
}

std::vector<std::string> CartPoleDiscretisation::state_names() const {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(num_states()));
  for (int i = 0; i < bins; ++i)
    for (int j = 0; j < bins; ++j)
      for (int k = 0; k < bins; ++k)
        for (int l = 0; l < bins; ++l)
          names.push_back("x" + std::to_string(i) + "_v" + std::to_string(j) + "_t" +
                          std::to_string(k) + "_w" + std::to_string(l));
  names.push_back("END");
  return names;
}

void CartPoleDiscretisation::validate() const {
  if (bins < 1 || bins > 100)
    throw InvalidArgument("cartpole: bins must be in 1..100, got " + std::to_string(bins));
  if (!(x_dot_limit > 0.0) || !(theta_dot_limit > 0.0))
    throw InvalidArgument("cartpole: the velocity ranges must be positive");
}

}  // namespace mdp::problems
