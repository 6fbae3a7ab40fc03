#pragma once
// A deterministic corridor as a VectorEnvironment, for tests of the network learners before
// (and independently of) the library's continuous tasks: states 0 … n−1, the observation is
// the one-hot vector of the state, action 1 moves right and action 0 left (clamped at 0), the
// step into state n−1 ends the episode with reward 1, every other step gives 0. Episodes
// start in state 0. Its optimal action values are known in closed form: from state s,
// Q*(s, right) = γ^(n−2−s) and Q*(s, left) = γ·Q*(max(s−1, 0), right)·… (see chain_q_star).

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mdp/env/vector_environment.hpp"

namespace mdp::test {

class ChainVectorEnvironment final : public VectorEnvironment {
 public:
  explicit ChainVectorEnvironment(int n, double gamma = 0.9, std::int64_t limit = 100)
      : n_(n),
        gamma_(gamma),
        limit_(limit),
        obs_(static_cast<std::size_t>(n), 0.0),
        low_(static_cast<std::size_t>(n), 0.0),
        high_(static_cast<std::size_t>(n), 1.0) {
    for (int i = 0; i < n; ++i) names_.push_back("s" + std::to_string(i));
  }
  int observation_size() const noexcept override { return n_; }
  std::span<const double> observation_low() const noexcept override { return low_; }
  std::span<const double> observation_high() const noexcept override { return high_; }
  const std::vector<std::string>& observation_names() const noexcept override { return names_; }
  int num_actions() const noexcept override { return 2; }
  const std::vector<std::string>& action_names() const noexcept override { return actions_; }
  double discount() const noexcept override { return gamma_; }
  std::string name() const override { return "chain"; }
  std::span<const double> reset(Rng&) override {
    state_ = 0;
    steps_ = 0;
    encode();
    return obs_;
  }
  VectorStepResult step(int action, Rng&) override {
    state_ = action == 1 ? state_ + 1 : std::max(0, state_ - 1);
    ++steps_;
    encode();
    VectorStepResult r;
    r.terminated = state_ == n_ - 1;
    r.reward = r.terminated ? 1.0 : 0.0;
    r.truncated = !r.terminated && limit_ > 0 && steps_ >= limit_;
    return r;
  }
  std::span<const double> observation() const noexcept override { return obs_; }
  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  void set_max_episode_steps(std::int64_t limit) override { limit_ = limit; }
  std::unique_ptr<VectorEnvironment> clone() const override {
    return std::make_unique<ChainVectorEnvironment>(n_, gamma_, limit_);
  }
  // One-hot observation of state s (s < n).
  std::vector<double> one_hot(int s) const {
    std::vector<double> v(static_cast<std::size_t>(n_), 0.0);
    v[static_cast<std::size_t>(s)] = 1.0;
    return v;
  }

 private:
  void encode() {
    std::fill(obs_.begin(), obs_.end(), 0.0);
    obs_[static_cast<std::size_t>(state_)] = 1.0;
  }
  int n_;
  double gamma_;
  std::int64_t limit_, steps_ = 0;
  int state_ = 0;
  std::vector<double> obs_, low_, high_;
  std::vector<std::string> names_, actions_{"left", "right"};
};

// Q*(s, a) of the chain, written from the dynamics: V*(s) = γ^(n−2−s) for s < n−1 (the
// reward 1 arrives after n−1−s right moves, discounted n−2−s times), so Q*(s, right) =
// γ^(n−2−s) and Q*(s, left) = γ·V*(max(s−1, 0)).
inline double chain_q_star(int n, double gamma, int s, int a) {
  auto v = [&](int t) { return std::pow(gamma, n - 2 - t); };
  return a == 1 ? v(s) : gamma * v(std::max(s - 1, 0));
}

}  // namespace mdp::test
