#include "mdp/problems/cartpole_task.hpp"

#include <limits>

#include "mdp/model/error.hpp"

namespace mdp::problems {

CartPoleTask::CartPoleTask(CartPolePlant plant, double gamma, std::int64_t max_episode_steps)
    : plant_(plant), gamma_(gamma) {
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw InvalidArgument("cartpole: the discount must be in (0, 1]");
  set_max_episode_steps(max_episode_steps);
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Gymnasium's observation space: x within twice its threshold, θ within twice its threshold,
  // the velocities unbounded.
  low_ = {-2 * plant_.x_threshold, -inf, -2 * plant_.theta_threshold, -inf};
  high_ = {2 * plant_.x_threshold, inf, 2 * plant_.theta_threshold, inf};
  // The scaling box: the non-terminal region of x and θ, and velocity ranges that a balancing
  // policy rarely leaves (those of the tabular discretisation).
  const CartPoleDiscretisation d;
  scale_low_ = {-plant_.x_threshold, -d.x_dot_limit, -plant_.theta_threshold, -d.theta_dot_limit};
  scale_high_ = {plant_.x_threshold, d.x_dot_limit, plant_.theta_threshold, d.theta_dot_limit};
  publish();
}

const std::vector<std::string>& CartPoleTask::observation_names() const noexcept {
  static const std::vector<std::string> names{"x", "x_dot", "theta", "theta_dot"};
  return names;
}

const std::vector<std::string>& CartPoleTask::action_names() const noexcept {
  static const std::vector<std::string> names{"left", "right"};
  return names;
}

std::span<const double> CartPoleTask::reset(Rng& rng) {
  x_ = cartpole_reset(rng);
  t_ = 0;
  publish();
  return obs_;
}

VectorStepResult CartPoleTask::step(int action, Rng& /*rng*/) {
  x_ = cartpole_step(plant_, x_, action);
  ++t_;
  publish();
  VectorStepResult r;
  r.reward = 1.0;
  r.terminated = cartpole_terminated(plant_, x_);
  r.truncated = !r.terminated && limit_ > 0 && t_ >= limit_;
  return r;
}

void CartPoleTask::set_max_episode_steps(std::int64_t limit) {
  if (limit < 0) throw InvalidArgument("the episode step limit must be non-negative");
  limit_ = limit;
}

std::unique_ptr<VectorEnvironment> CartPoleTask::clone() const {
  auto e = std::make_unique<CartPoleTask>(*this);
  e->x_ = {};
  e->t_ = 0;
  e->publish();
  return e;
}

}  // namespace mdp::problems
