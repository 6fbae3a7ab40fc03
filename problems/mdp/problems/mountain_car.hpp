#pragma once
/// @file
/// Mountain car (Sutton & Barto, *Reinforcement Learning*, 2nd ed., Example 10.1; Moore 1990):
/// an underpowered car in a valley must rock back and forth to reach the goal on the right.
///
///     ẋ_{t+1} = bound[ẋ_t + 0.001·A_t − 0.0025·cos(3 x_t)],   ẋ ∈ [−0.07, 0.07]
///     x_{t+1} = bound[x_t + ẋ_{t+1}],                          x ∈ [−1.2, 0.5]
///
/// with A_t ∈ {−1, 0, +1} (full throttle reverse, zero, forward). At the left bound the
/// velocity is reset to zero; reaching the right bound (x = 0.5) ends the episode. Reward −1 on
/// every step, γ = 1, start x ~ U[−0.6, −0.4), ẋ = 0.

#include <array>
#include <memory>

#include "mdp/env/vector_environment.hpp"

namespace mdp::problems {

/// The car's state.
struct MountainCarState {
  double x = -0.5;  ///< position
  double v = 0.0;   ///< velocity
};

/// Bounds and coefficients of Example 10.1.
struct MountainCarDynamics {
  double x_min = -1.2;   ///< left wall
  double x_max = 0.5;    ///< the goal
  double v_max = 0.07;   ///< |ẋ| ≤ v_max
  double power = 0.001;  ///< throttle coefficient
  double hill = 0.0025;  ///< gravity coefficient of cos(3x)

  /// One step under action 0 (reverse), 1 (zero) or 2 (forward), as in the file notes.
  MountainCarState step(MountainCarState s, int action) const noexcept;
  /// Whether `s` is at the goal (x ≥ x_max).
  bool at_goal(MountainCarState s) const noexcept { return s.x >= x_max; }
};

/// Mountain car as a `VectorEnvironment`: observation (x, ẋ), actions `reverse`, `zero`,
/// `forward`, reward −1 a step, termination at the goal, truncation after
/// `max_episode_steps()` (the book has no limit; 0 means none). The start position is one
/// uniform draw; `step` draws nothing.
class MountainCarTask final : public VectorEnvironment {
 public:
  /// The task with discount `gamma` ∈ (0, 1] and an episode step limit (0 = none).
  explicit MountainCarTask(double gamma = 1.0, std::int64_t max_episode_steps = 0,
                           MountainCarDynamics dynamics = {});

  int observation_size() const noexcept override { return 2; }
  std::span<const double> observation_low() const noexcept override { return low_; }
  std::span<const double> observation_high() const noexcept override { return high_; }
  const std::vector<std::string>& observation_names() const noexcept override;
  int num_actions() const noexcept override { return 3; }
  const std::vector<std::string>& action_names() const noexcept override;
  double discount() const noexcept override { return gamma_; }
  std::string name() const override { return "mountain-car"; }

  std::span<const double> reset(Rng& rng) override;
  VectorStepResult step(int action, Rng& rng) override;
  std::span<const double> observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  /// Reaching the flag ends the episode: the goal.
  TerminationMeaning termination_meaning() const noexcept override {
    return TerminationMeaning::goal;
  }
  void set_max_episode_steps(std::int64_t limit) override;

  std::unique_ptr<VectorEnvironment> clone() const override;

  /// The dynamics.
  const MountainCarDynamics& dynamics() const noexcept { return dyn_; }
  /// The current state.
  MountainCarState state() const noexcept { return {obs_[0], obs_[1]}; }
  /// Starts an episode in `s` (for evaluating a policy from chosen states).
  void reset_to(MountainCarState s) noexcept;

 private:
  MountainCarDynamics dyn_;
  double gamma_;
  std::int64_t limit_ = 0;
  std::array<double, 2> low_{}, high_{};
  std::array<double, 2> obs_{-0.5, 0.0};
  std::int64_t t_ = 0;
};

}  // namespace mdp::problems
