#pragma once
/// @file
/// A pendulum task as an `Environment`: learners see the cell and the reward; the continuous
/// state stays hidden (but is readable, for evaluation and diagnostics).

#include <memory>

#include "mdp/env/discretised_environment.hpp"
#include "mdp/problems/pendulum_task.hpp"
#include "mdp/problems/pendulum_vector_task.hpp"

namespace mdp::problems {

/// The pendulum simulator seen through a task's discretisation: exactly
/// `DiscretisedEnvironment` over `PendulumVectorTask` with `PendulumDiscretiser`.
///
/// Observations are the task's cells (`PendulumTask::cell_of`: on the simulator the balance
/// velocity is clipped for the lookup); the balance task's FAIL is the one terminal
/// observation, entered when |θ| ≥ π/2. Every cell offers every force. Rewards are the task's,
/// computed on the true continuous successor. An episode starts from `sample_start` and is
/// truncated after `max_episode_steps()` steps (default: the task's episode length).
class PendulumEnvironment final : public DiscretisedEnvironment {
 public:
  /// An environment for `task` (validated).
  explicit PendulumEnvironment(PendulumTask task);

  std::unique_ptr<Environment> clone() const override;

  /// The task.
  const PendulumTask& task() const noexcept { return vector_task().task(); }
  /// The hidden continuous state.
  const PendulumState& continuous_state() const noexcept { return vector_task().state(); }
  /// Steps taken in the current episode.
  std::int64_t episode_steps() const noexcept { return vector_task().episode_steps(); }

 private:
  const PendulumVectorTask& vector_task() const noexcept {
    return static_cast<const PendulumVectorTask&>(continuous());
  }
};

}  // namespace mdp::problems
