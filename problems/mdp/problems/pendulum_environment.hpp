#pragma once
/// @file
/// A pendulum task as an `Environment`: learners see the cell and the reward; the continuous
/// state stays hidden (but is readable, for evaluation and diagnostics).

#include <memory>

#include "mdp/env/environment.hpp"
#include "mdp/problems/pendulum_task.hpp"

namespace mdp::problems {

/// The pendulum simulator seen through a task's discretisation.
///
/// Observations are the task's cells (`PendulumTask::cell_of`: on the simulator the balance
/// velocity is clipped for the lookup); the balance task's FAIL is the one terminal
/// observation, entered when |θ| ≥ π/2. Every cell offers every force. Rewards are the task's,
/// computed on the true continuous successor. An episode starts from `sample_start` and is
/// truncated after `max_episode_steps()` steps (default: the task's episode length).
class PendulumEnvironment final : public Environment {
 public:
  /// An environment for `task` (validated).
  explicit PendulumEnvironment(PendulumTask task);

  StateIndex num_states() const noexcept override { return shared_->task.num_states(); }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    if (s == shared_->task.fail_state()) return {};
    return shared_->all_actions;
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return shared_->state_names;
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return shared_->action_names;
  }
  double discount() const noexcept override { return shared_->task.gamma; }
  std::string name() const override { return shared_->task.name(); }

  StateIndex reset(Rng& rng) override;
  StepResult step(int action, Rng& rng) override;
  StateIndex observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  void set_max_episode_steps(std::int64_t limit) override;

  std::unique_ptr<Environment> clone() const override;

  /// The task.
  const PendulumTask& task() const noexcept { return shared_->task; }
  /// The hidden continuous state.
  const PendulumState& continuous_state() const noexcept { return x_; }
  /// Steps taken in the current episode.
  std::int64_t episode_steps() const noexcept { return t_; }

 private:
  struct Shared {
    PendulumTask task;
    std::vector<ActionIndex> all_actions;
    std::vector<std::string> state_names, action_names;
  };
  std::shared_ptr<const Shared> shared_;
  PendulumState x_;
  StateIndex obs_ = 0;
  std::int64_t t_ = 0;
  std::int64_t limit_ = 0;
};

}  // namespace mdp::problems
