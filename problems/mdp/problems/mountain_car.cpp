#include "mdp/problems/mountain_car.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/model/error.hpp"

namespace mdp::problems {

MountainCarState MountainCarDynamics::step(MountainCarState s, int action) const noexcept {
  // Velocity first, from the old position; then the position from the new velocity.
  double v = s.v + power * (action - 1) - hill * std::cos(3.0 * s.x);
  v = std::clamp(v, -v_max, v_max);
  double x = s.x + v;
  if (x <= x_min) {  // the inelastic left wall
    x = x_min;
    v = 0.0;
  }
  if (x > x_max) x = x_max;
  return {x, v};
}

MountainCarTask::MountainCarTask(double gamma, std::int64_t max_episode_steps,
                                 MountainCarDynamics dynamics)
    : dyn_(dynamics), gamma_(gamma) {
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw InvalidArgument("mountain-car: the discount must be in (0, 1]");
  set_max_episode_steps(max_episode_steps);
  low_ = {dyn_.x_min, -dyn_.v_max};
  high_ = {dyn_.x_max, dyn_.v_max};
}

const std::vector<std::string>& MountainCarTask::observation_names() const noexcept {
  static const std::vector<std::string> names{"x", "v"};
  return names;
}

const std::vector<std::string>& MountainCarTask::action_names() const noexcept {
  static const std::vector<std::string> names{"reverse", "zero", "forward"};
  return names;
}

std::span<const double> MountainCarTask::reset(Rng& rng) {
  obs_ = {rng.uniform(-0.6, -0.4), 0.0};
  t_ = 0;
  return obs_;
}

void MountainCarTask::reset_to(MountainCarState s) noexcept {
  obs_ = {s.x, s.v};
  t_ = 0;
}

VectorStepResult MountainCarTask::step(int action, Rng& /*rng*/) {
  const MountainCarState s = dyn_.step({obs_[0], obs_[1]}, action);
  obs_ = {s.x, s.v};
  ++t_;
  VectorStepResult r;
  r.reward = -1.0;
  r.terminated = dyn_.at_goal(s);
  r.truncated = !r.terminated && limit_ > 0 && t_ >= limit_;
  return r;
}

void MountainCarTask::set_max_episode_steps(std::int64_t limit) {
  if (limit < 0) throw InvalidArgument("the episode step limit must be non-negative");
  limit_ = limit;
}

std::unique_ptr<VectorEnvironment> MountainCarTask::clone() const {
  auto e = std::make_unique<MountainCarTask>(*this);
  e->obs_ = {-0.5, 0.0};
  e->t_ = 0;
  return e;
}

}  // namespace mdp::problems
