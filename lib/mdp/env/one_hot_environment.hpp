#pragma once
/// @file
/// A finite `Environment` seen as a `VectorEnvironment`: the observation is the one-hot vector
/// of the state, so a network (or a linear function) of it is a table in disguise. Used to run
/// the network learners on finite problems, where their values can be held against the exact Q*.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/env/environment.hpp"
#include "mdp/env/vector_environment.hpp"

namespace mdp {

/// The one-hot view of a finite environment.
///
/// `VectorEnvironment` has the same actions in every observation; a finite problem may not
/// (max-bias: 2 in A, 10 in B). The view offers the largest action count, and in a state with
/// k < that many actions maps action a to position a mod k: the exact action values of the
/// view are then Q*(s, a mod k), and a uniformly random action keeps the original proportions
/// when the count divides evenly (A's 10 actions are 5 lefts and 5 rights).
class OneHotEnvironment final : public VectorEnvironment {
 public:
  /// The view of `base` (cloned: the view owns its copy).
  explicit OneHotEnvironment(const Environment& base);

  int observation_size() const noexcept override { return static_cast<int>(obs_.size()); }
  std::span<const double> observation_low() const noexcept override { return low_; }
  std::span<const double> observation_high() const noexcept override { return high_; }
  const std::vector<std::string>& observation_names() const noexcept override {
    return base_->state_names();
  }
  int num_actions() const noexcept override { return num_actions_; }
  const std::vector<std::string>& action_names() const noexcept override { return names_; }
  double discount() const noexcept override { return base_->discount(); }
  std::string name() const override { return base_->name() + " (one-hot)"; }
  std::span<const double> reset(Rng& rng) override;
  VectorStepResult step(int action, Rng& rng) override;
  std::span<const double> observation() const noexcept override { return obs_; }
  std::int64_t max_episode_steps() const noexcept override { return base_->max_episode_steps(); }
  void set_max_episode_steps(std::int64_t limit) override { base_->set_max_episode_steps(limit); }
  std::unique_ptr<VectorEnvironment> clone() const override;

  /// The base environment's position that action `action` takes in state `s`.
  int position(StateIndex s, int action) const noexcept;
  /// The one-hot vector of state `s`.
  std::vector<double> one_hot(StateIndex s) const;
  /// The state behind the current observation.
  StateIndex state() const noexcept { return base_->observation(); }

 private:
  void encode(StateIndex s);
  std::unique_ptr<Environment> base_;
  int num_actions_ = 0;
  std::vector<double> obs_, low_, high_;
  std::vector<std::string> names_;
};

}  // namespace mdp
