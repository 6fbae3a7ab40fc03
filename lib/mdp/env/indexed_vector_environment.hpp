#pragma once
/// @file
/// A tabular `Environment` seen as a `VectorEnvironment` whose observation is the state index
/// (one component): how the approximate learners run on a finite problem, and how a test shows
/// that a linear learner with one-hot features is the tabular learner.

#include <array>
#include <memory>

#include "mdp/env/environment.hpp"
#include "mdp/env/vector_environment.hpp"

namespace mdp {

/// Observation (s) for state s of the wrapped environment, bounds [0, n−1] and the scaling box
/// [−0.5, n−0.5] (so `onehot:bins=n` has one cell per state). Every non-terminal state must
/// offer the same number of actions (a `VectorEnvironment` has one action set); action a is
/// position a. Rewards, termination, truncation and random draws are the wrapped one's.
class IndexedVectorEnvironment final : public VectorEnvironment {
 public:
  /// Wraps `env` (cloned). Throws `InvalidArgument` when the non-terminal states' action
  /// counts differ.
  explicit IndexedVectorEnvironment(const Environment& env);
  /// A copy with its own clone of the wrapped environment.
  IndexedVectorEnvironment(const IndexedVectorEnvironment& other);
  IndexedVectorEnvironment& operator=(const IndexedVectorEnvironment&) = delete;

  int observation_size() const noexcept override { return 1; }
  std::span<const double> observation_low() const noexcept override { return low_; }
  std::span<const double> observation_high() const noexcept override { return high_; }
  std::span<const double> scale_low() const noexcept override { return scale_low_; }
  std::span<const double> scale_high() const noexcept override { return scale_high_; }
  const std::vector<std::string>& observation_names() const noexcept override;
  int num_actions() const noexcept override { return actions_; }
  const std::vector<std::string>& action_names() const noexcept override { return names_; }
  double discount() const noexcept override { return env_->discount(); }
  std::string name() const override { return env_->name(); }

  std::span<const double> reset(Rng& rng) override;
  VectorStepResult step(int action, Rng& rng) override;
  std::span<const double> observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return env_->max_episode_steps(); }
  void set_max_episode_steps(std::int64_t limit) override { env_->set_max_episode_steps(limit); }

  std::unique_ptr<VectorEnvironment> clone() const override;

  /// The wrapped environment.
  const Environment& tabular() const noexcept { return *env_; }

 private:
  std::unique_ptr<Environment> env_;
  int actions_ = 0;
  std::vector<std::string> names_;
  std::array<double, 1> low_{}, high_{}, scale_low_{}, scale_high_{}, obs_{};
};

}  // namespace mdp
