#pragma once
/// @file
/// The tabular cart-pole as an `Environment` for the learners (see problems/cartpole.hpp).

#include <memory>

#include "mdp/env/environment.hpp"
#include "mdp/problems/cartpole.hpp"

namespace mdp::problems {

/// Gymnasium's CartPole seen through `CartPoleDiscretisation`: observation = the cell of the
/// hidden continuous state, actions `left` (−10 N) and `right` (+10 N), reward +1 every step
/// including the one that terminates (Gymnasium's convention), the terminal observation `END`
/// once |x| > 2.4 or |θ| > 12°. Episodes are truncated after `max_episode_steps()` steps
/// (200, CartPole-v0's limit, by default).
class CartPoleEnvironment final : public Environment {
 public:
  /// An environment with discretisation `d` (validated), discount `gamma` ∈ (0, 1] and an
  /// episode step limit.
  explicit CartPoleEnvironment(CartPoleDiscretisation d = {}, double gamma = 0.99,
                               std::int64_t max_episode_steps = 200);

  StateIndex num_states() const noexcept override { return shared_->disc.num_states(); }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    if (s == shared_->disc.terminal()) return {};
    return shared_->actions;
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return shared_->state_names;
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return shared_->action_names;
  }
  double discount() const noexcept override { return shared_->gamma; }
  std::string name() const override;

  StateIndex reset(Rng& rng) override;
  StepResult step(int action, Rng& rng) override;
  StateIndex observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  void set_max_episode_steps(std::int64_t limit) override;

  std::unique_ptr<Environment> clone() const override;

  /// The discretisation.
  const CartPoleDiscretisation& discretisation() const noexcept { return shared_->disc; }
  /// The hidden continuous state.
  const CartPoleState& continuous_state() const noexcept { return x_; }

 private:
  struct Shared {
    CartPoleDiscretisation disc;
    double gamma;
    std::vector<ActionIndex> actions;
    std::vector<std::string> state_names, action_names;
  };
  std::shared_ptr<const Shared> shared_;
  CartPoleState x_;
  StateIndex obs_ = 0;
  std::int64_t t_ = 0;
  std::int64_t limit_ = 200;
};

}  // namespace mdp::problems
