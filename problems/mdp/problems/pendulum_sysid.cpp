#include "mdp/problems/pendulum_sysid.hpp"

#include <cmath>
#include <numbers>

#include "mdp/model/error.hpp"

namespace mdp::problems {

std::vector<PendulumRecording> record_pendulum_data(const PendulumSimulator& truth,
                                                    const PendulumRecordingOptions& o) {
  truth.validate();
  if (o.trajectories < 1 || !(o.seconds >= truth.dt))
    throw InvalidArgument("system identification needs at least one trajectory of one period");
  if (o.forces.empty()) throw InvalidArgument("system identification needs forces to apply");
  if (!(o.sigma_theta >= 0.0 && o.sigma_omega >= 0.0))
    throw InvalidArgument("sensor noise must be non-negative");
  const auto T = static_cast<int>(std::lround(o.seconds / truth.dt));
  std::vector<PendulumRecording> out(static_cast<std::size_t>(o.trajectories));
  for (int i = 0; i < o.trajectories; ++i) {
    Rng rng(o.seed, o.stream_offset + static_cast<std::uint64_t>(i));
    PendulumRecording& rec = out[static_cast<std::size_t>(i)];
    PendulumState x{rng.uniform(-std::numbers::pi, std::numbers::pi), rng.uniform(-1.0, 1.0)};
    auto measure = [&](PendulumState s) {
      return PendulumState{s.theta + o.sigma_theta * rng.normal(),
                           s.omega + o.sigma_omega * rng.normal()};
    };
    rec.measured.push_back(measure(x));
    for (int t = 0; t < T; ++t) {
      const double u = o.forces[rng.below(o.forces.size())];
      x = truth.step(x, u, rng);
      rec.commanded.push_back(u);
      rec.measured.push_back(measure(x));
    }
  }
  return out;
}

PendulumFit fit_pendulum_plant(const std::vector<PendulumRecording>& data,
                               const PendulumSimulator& structure, const PendulumFitOptions& o) {
  structure.validate();
  if (!(o.sigma_theta > 0.0 && o.sigma_omega > 0.0))
    throw InvalidArgument("the residual weights (sensor noise) must be positive");
  std::size_t T = 0;
  for (const auto& r : data) {
    if (r.measured.size() != r.commanded.size() + 1)
      throw InvalidArgument("a recording needs one more measurement than forces");
    T += r.commanded.size();
  }
  if (T < 2) throw InvalidArgument("system identification needs at least two transitions");

  LeastSquaresProblem p;
  p.names = {"m", "M", "l"};
  p.initial = {o.initial.m, o.initial.M, o.initial.l};
  p.lower = {o.lower.m, o.lower.M, o.lower.l};
  p.upper = {o.upper.m, o.upper.M, o.upper.l};
  p.num_residuals = 2 * T;
  p.residuals = [&](std::span<const double> th, std::span<double> r) {
    PendulumPlant plant = structure.plant;
    plant.m = th[0];
    plant.M = th[1];
    plant.l = th[2];
    std::size_t k = 0;
    for (const auto& rec : data)
      for (std::size_t t = 0; t < rec.commanded.size(); ++t) {
        const PendulumState pred = integrate_rk4(plant, rec.measured[t], rec.commanded[t],
                                                 structure.dt, structure.substeps);
        // The angle error is wrapped: a prediction of π − ε against a measurement of −π + ε
        // is off by 2ε, not by 2π.
        r[k++] = wrap_angle(rec.measured[t + 1].theta - pred.theta) / o.sigma_theta;
        r[k++] = (rec.measured[t + 1].omega - pred.omega) / o.sigma_omega;
      }
  };
  PendulumFit out;
  out.fit = fit_least_squares(p, o.solver);
  out.plant = structure.plant;
  out.plant.m = out.fit.theta[0];
  out.plant.M = out.fit.theta[1];
  out.plant.l = out.fit.theta[2];
  out.transitions = static_cast<std::int64_t>(T);
  out.seconds_of_data = static_cast<double>(T) * structure.dt;
  return out;
}

}  // namespace mdp::problems
