#pragma once
/// @file
/// Gymnasium's CartPole-v1 with its continuous observation (x, ẋ, θ, θ̇), as a
/// `VectorEnvironment` for the approximate learners; the tabular cart-pole
/// (problems/cartpole_environment.hpp) is this task seen through a grid discretiser.

#include <array>
#include <memory>

#include "mdp/env/vector_environment.hpp"
#include "mdp/problems/cartpole.hpp"

namespace mdp::problems {

/// CartPole-v1: the constants and explicit Euler step of `cartpole_step`, start state
/// ~ U(−0.05, 0.05)⁴ (`cartpole_reset`), actions `left` (−10 N) and `right` (+10 N), reward +1
/// every step including the one that terminates, termination once |x| > 2.4 or |θ| > 12°, and
/// truncation (not termination: the state is an ordinary one) after `max_episode_steps()`
/// steps — 500 in v1. Deterministic after the reset: `step` draws nothing.
class CartPoleTask final : public VectorEnvironment {
 public:
  /// The task with plant `plant`, discount `gamma` ∈ (0, 1] and an episode step limit
  /// (0 = none). Throws `InvalidArgument` for a bad discount or limit.
  explicit CartPoleTask(CartPolePlant plant = {}, double gamma = 0.99,
                        std::int64_t max_episode_steps = 500);

  int observation_size() const noexcept override { return 4; }
  std::span<const double> observation_low() const noexcept override { return low_; }
  std::span<const double> observation_high() const noexcept override { return high_; }
  std::span<const double> scale_low() const noexcept override { return scale_low_; }
  std::span<const double> scale_high() const noexcept override { return scale_high_; }
  const std::vector<std::string>& observation_names() const noexcept override;
  int num_actions() const noexcept override { return 2; }
  const std::vector<std::string>& action_names() const noexcept override;
  double discount() const noexcept override { return gamma_; }
  std::string name() const override { return "cartpole"; }

  std::span<const double> reset(Rng& rng) override;
  VectorStepResult step(int action, Rng& rng) override;
  std::span<const double> observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  /// The pole falling (or the cart leaving the track) ends the episode: a failure.
  TerminationMeaning termination_meaning() const noexcept override {
    return TerminationMeaning::failure;
  }
  void set_max_episode_steps(std::int64_t limit) override;

  std::unique_ptr<VectorEnvironment> clone() const override;

  /// The plant.
  const CartPolePlant& plant() const noexcept { return plant_; }
  /// The current state.
  const CartPoleState& state() const noexcept { return x_; }
  /// Steps taken in the current episode.
  std::int64_t episode_steps() const noexcept { return t_; }

 private:
  void publish() noexcept { obs_ = {x_.x, x_.x_dot, x_.theta, x_.theta_dot}; }
  CartPolePlant plant_;
  double gamma_;
  std::int64_t limit_ = 500;
  std::array<double, 4> low_{}, high_{}, scale_low_{}, scale_high_{};
  CartPoleState x_;
  std::array<double, 4> obs_{};
  std::int64_t t_ = 0;
};

}  // namespace mdp::problems
