#pragma once
/// @file
/// `max-bias`: the maximisation-bias MDP of Sutton & Barto (2nd ed.), Example 6.7 (Figure 6.5).
///
/// Episodes start in `A`. From `A`, `right` ends the episode with reward 0 and `left` moves to
/// `B` with reward 0. From `B`, each of `actions` actions (`b1` .. `b<n>`, default 10) ends the
/// episode with a reward drawn from a normal distribution with mean −0.1 and variance 1. So
/// every way through `B` is worse than going right (Q*(A, left) = −0.1 < 0 = Q*(A, right)), yet
/// Q-learning's max over noisy estimates at `B` makes `left` look good early on. γ 1.
///
/// An explicit finite MDP cannot hold a continuous reward, and a learner draws its reward from
/// the transition it samples, so the noise has to live in the transitions. Each action of `B`
/// moves to one of `nodes` terminal states `B-end1` .. `B-end<nodes>` with the probabilities
/// and rewards of the `nodes`-point Gauss–Hermite rule for N(mean, stddev²): node
/// mean + stddev·xᵢ with probability wᵢ, where xᵢ, wᵢ are the nodes and weights of the
/// probabilists' Hermite quadrature (Golub–Welsch). That discrete distribution has exactly the
/// normal's mean and variance, and matches all its moments up to order 2·nodes − 1 (with the
/// default 7 nodes: zero skew, kurtosis 3, up to the 13th moment), with support within about
/// ±3.75 σ. A's `right` leads to the terminal state `end`.

#include <memory>
#include <vector>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of the maximisation-bias MDP.
struct MaxBiasParams {
  int actions = 10;     ///< number of actions in B
  double mean = -0.1;   ///< mean reward of B's actions
  double stddev = 1.0;  ///< standard deviation of B's rewards
  int nodes = 7;        ///< points of the discrete (Gauss–Hermite) reward distribution
  double gamma = 1.0;   ///< discount
};

/// The n-point Gauss–Hermite rule for the standard normal: nodes xᵢ (increasing) and weights
/// wᵢ (summing to 1) with Σ wᵢ f(xᵢ) = E[f(Z)] for every polynomial f of degree < 2n.
/// Throws `InvalidArgument` unless 1 ≤ n ≤ 20 (beyond that the smallest weights are lost in
/// rounding).
std::pair<std::vector<double>, std::vector<double>> gauss_hermite_normal(int n);

/// Builds the maximisation-bias MDP. Throws `InvalidArgument` naming the bad parameter.
Mdp max_bias(const MaxBiasParams& p = {});

/// A learner's environment for the max-bias problem in which B's rewards are drawn from the
/// true N(mean, stddev²) — the book's experiment — while the exact model (`model()`, built with
/// one node: B's actions pay their expected reward `mean`) keeps the expected rewards, so Q*
/// is unchanged. Each step out of B draws one standard normal (Marsaglia polar) after the
/// model's own draws.
class MaxBiasNormalEnvironment final : public Environment {
 public:
  /// The environment for `p` (its `nodes` is ignored: the model has one outcome per action).
  explicit MaxBiasNormalEnvironment(const MaxBiasParams& p = {});
  /// A copy with fresh per-episode state.
  MaxBiasNormalEnvironment(const MaxBiasNormalEnvironment& other);
  MaxBiasNormalEnvironment& operator=(const MaxBiasNormalEnvironment&) = delete;

  StateIndex num_states() const noexcept override { return inner_->num_states(); }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    return inner_->actions(s);
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return inner_->state_names();
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return inner_->action_names();
  }
  double discount() const noexcept override { return inner_->discount(); }
  std::string name() const override { return "max-bias (normal rewards)"; }
  StateIndex reset(Rng& rng) override { return inner_->reset(rng); }
  StepResult step(int action, Rng& rng) override;
  StateIndex observation() const noexcept override { return inner_->observation(); }
  std::int64_t max_episode_steps() const noexcept override { return inner_->max_episode_steps(); }
  void set_max_episode_steps(std::int64_t limit) override { inner_->set_max_episode_steps(limit); }
  const Mdp* model() const noexcept override { return inner_->model(); }
  std::unique_ptr<Environment> clone() const override {
    return std::make_unique<MaxBiasNormalEnvironment>(*this);
  }

 private:
  MaxBiasParams p_;
  std::shared_ptr<const Mdp> model_;  // shared by the clones, which sample it
  std::unique_ptr<Environment> inner_;
  StateIndex b_ = 1;
};

/// Registers `max-bias`.
void register_max_bias();

}  // namespace mdp::problems
