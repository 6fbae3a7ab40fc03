#pragma once
/// @file
/// The cart-pole report's custom reward as a wrapper on any cart-pole `VectorEnvironment`
/// (observation (x, ẋ, θ, θ̇), the registry's `cartpole`): R = 1 + 0.5·s(θ) + 0.5·s(θ̇) + s(ẋ),
/// where s(v) = +1 when |v| did not grow over the step and −1 when it did. Everything else —
/// the dynamics, termination, truncation, the observation — is the wrapped task's, so an
/// episode's length (what `cartpole-dqn` reports) means the same under both rewards.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/env/vector_environment.hpp"

namespace mdp::classic {

/// The report's shaped reward of one step from observation `before` to `after` (both
/// (x, ẋ, θ, θ̇)): 1 + 0.5·s(θ) + 0.5·s(θ̇) + s(ẋ), s(v) = +1 if |v_after| ≤ |v_before|, else −1.
/// It takes the values 1 ± 0.5 ± 0.5 ± 1, i.e. −1, 0, 1, 2 or 3.
double report_shaped_reward(std::span<const double> before, std::span<const double> after);

/// A cart-pole task whose reward is `report_shaped_reward`; throws `InvalidArgument` for a task
/// whose observation is not of length 4.
class ShapedCartPole final : public VectorEnvironment {
 public:
  /// Wraps `task` (the registry's `cartpole`, or a copy of it).
  explicit ShapedCartPole(std::unique_ptr<VectorEnvironment> task);

  int observation_size() const noexcept override { return task_->observation_size(); }
  std::span<const double> observation_low() const noexcept override {
    return task_->observation_low();
  }
  std::span<const double> observation_high() const noexcept override {
    return task_->observation_high();
  }
  std::span<const double> scale_low() const noexcept override { return task_->scale_low(); }
  std::span<const double> scale_high() const noexcept override { return task_->scale_high(); }
  const std::vector<std::string>& observation_names() const noexcept override {
    return task_->observation_names();
  }
  int num_actions() const noexcept override { return task_->num_actions(); }
  const std::vector<std::string>& action_names() const noexcept override {
    return task_->action_names();
  }
  double discount() const noexcept override { return task_->discount(); }
  std::string name() const override;

  std::span<const double> reset(Rng& rng) override;
  /// The wrapped step with its reward replaced by `report_shaped_reward`.
  VectorStepResult step(int action, Rng& rng) override;
  std::span<const double> observation() const noexcept override { return task_->observation(); }
  std::int64_t max_episode_steps() const noexcept override { return task_->max_episode_steps(); }
  TerminationMeaning termination_meaning() const noexcept override {
    return task_->termination_meaning();
  }
  void set_max_episode_steps(std::int64_t limit) override { task_->set_max_episode_steps(limit); }
  std::unique_ptr<VectorEnvironment> clone() const override;

 private:
  std::unique_ptr<VectorEnvironment> task_;
  std::vector<double> before_;
};

}  // namespace mdp::classic
