#pragma once
/// @file
/// The pendulum tasks (balance, swing-up) with their continuous state (θ, ω) as the
/// observation: a `VectorEnvironment` for the approximate learners. The tabular
/// `PendulumEnvironment` is this task seen through the task's own cells.

#include <array>
#include <memory>

#include "mdp/env/discretised_environment.hpp"
#include "mdp/env/vector_environment.hpp"
#include "mdp/problems/pendulum_task.hpp"

namespace mdp::problems {

/// A pendulum task on its noisy simulator: observation (θ, ω) — θ wrapped into [−π, π) for the
/// swing-up, as is (in (−π/2, π/2) until failure) for the balance —, one action per force,
/// the task's reward computed on the true successor, termination when the balance task fails
/// (|θ| ≥ π/2), truncation after `max_episode_steps()` (default: the task's episode length).
/// Each step draws exactly one uniform number (the actuator noise).
class PendulumVectorTask final : public VectorEnvironment {
 public:
  /// The task `task` (validated).
  explicit PendulumVectorTask(PendulumTask task);

  int observation_size() const noexcept override { return 2; }
  std::span<const double> observation_low() const noexcept override { return low_; }
  std::span<const double> observation_high() const noexcept override { return high_; }
  std::span<const double> scale_low() const noexcept override { return scale_low_; }
  std::span<const double> scale_high() const noexcept override { return scale_high_; }
  const std::vector<std::string>& observation_names() const noexcept override;
  int num_actions() const noexcept override { return shared_->task.num_actions(); }
  const std::vector<std::string>& action_names() const noexcept override {
    return shared_->action_names;
  }
  double discount() const noexcept override { return shared_->task.gamma; }
  std::string name() const override { return shared_->task.name(); }

  std::span<const double> reset(Rng& rng) override;
  VectorStepResult step(int action, Rng& rng) override;
  std::span<const double> observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  /// Balance: losing it ends the episode, a failure. Swing-up never terminates: neutral.
  TerminationMeaning termination_meaning() const noexcept override {
    return task().fail_state() >= 0 ? TerminationMeaning::failure : TerminationMeaning::neutral;
  }
  void set_max_episode_steps(std::int64_t limit) override;

  std::unique_ptr<VectorEnvironment> clone() const override;

  /// The task.
  const PendulumTask& task() const noexcept { return shared_->task; }
  /// The hidden state (θ not wrapped).
  const PendulumState& state() const noexcept { return x_; }
  /// Steps taken in the current episode.
  std::int64_t episode_steps() const noexcept { return t_; }

 private:
  void publish() noexcept;
  struct Shared {
    PendulumTask task;
    std::vector<std::string> action_names;
  };
  std::shared_ptr<const Shared> shared_;
  std::array<double, 2> low_{}, high_{}, scale_low_{}, scale_high_{};
  PendulumState x_;
  std::array<double, 2> obs_{};
  std::int64_t t_ = 0;
  std::int64_t limit_ = 0;
};

/// The cells of a pendulum task (`PendulumTask::cell_of` of the observation) as a
/// `Discretiser`: FAIL, the balance task's terminal cell, is the adapter's terminal observation.
class PendulumDiscretiser final : public Discretiser {
 public:
  /// The cells of `task`.
  explicit PendulumDiscretiser(PendulumTask task) : task_(std::move(task)) {}
  StateIndex num_cells() const noexcept override;
  StateIndex cell_of(std::span<const double> observation) const noexcept override {
    return task_.cell_of({observation[0], observation[1]});
  }
  std::vector<std::string> cell_names() const override;

 private:
  PendulumTask task_;
};

}  // namespace mdp::problems
