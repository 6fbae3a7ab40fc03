#include "mdp/problems/pendulum.hpp"

#include <string>

#include "mdp/model/error.hpp"

namespace mdp::problems {

PendulumState integrate_rk4(const PendulumPlant& plant, PendulumState x, double u, double duration,
                            int substeps) noexcept {
  // Classical RK4 on y = (θ, ω), y' = (ω, θ̈(θ, ω, u)).
  const double h = duration / substeps;
  double th = x.theta, w = x.omega;
  for (int i = 0; i < substeps; ++i) {
    const double k1t = w, k1w = plant.acceleration(th, w, u);
    const double k2t = w + 0.5 * h * k1w,
                 k2w = plant.acceleration(th + 0.5 * h * k1t, w + 0.5 * h * k1w, u);
    const double k3t = w + 0.5 * h * k2w,
                 k3w = plant.acceleration(th + 0.5 * h * k2t, w + 0.5 * h * k2w, u);
    const double k4t = w + h * k3w, k4w = plant.acceleration(th + h * k3t, w + h * k3w, u);
    th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
    w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
  }
  return {th, w};
}

void PendulumSimulator::validate() const {
  auto bad = [](const std::string& what) { throw InvalidArgument("pendulum: " + what); };
  if (!(plant.g > 0.0)) bad("gravity g must be positive");
  if (!(plant.m > 0.0)) bad("the pole mass m must be positive");
  if (!(plant.M > 0.0)) bad("the cart mass M must be positive");
  if (!(plant.l > 0.0)) bad("the length l must be positive");
  if (!(dt > 0.0)) bad("the control period dt must be positive");
  if (substeps < 1) bad("the integrator needs at least one sub-step");
  if (!(noise >= 0.0)) bad("the actuator noise must be non-negative");
}

}  // namespace mdp::problems
