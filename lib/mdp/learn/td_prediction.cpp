#include "mdp/learn/td_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& TdZero::algorithm() {
  static const AlgorithmInfo info{
      .name = "td0",
      .title = "Tabular TD(0)",
      .section = "§6.1",
      .kind = LearnerKind::prediction,
      .parameters = {learner_parameter::alpha(), learner_parameter::initial_value()},
      .make = make_learner_of<TdZero>,
  };
  return info;
}

const AlgorithmInfo& NStepTd::algorithm() {
  static const AlgorithmInfo info{
      .name = "td-n",
      .title = "n-step TD prediction",
      .section = "§7.1",
      .kind = LearnerKind::prediction,
      .parameters = {learner_parameter::alpha(), learner_parameter::n(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<NStepTd>,
  };
  return info;
}

TdZero::TdZero(const Environment& env, const LearnerConfig& config)
    : PredictionLearner(env, config, algorithm()) {}

double TdZero::update(StateIndex s, double reward, StateIndex next, bool terminated,
                      std::int64_t t) {
  const double before = v_[s];
  const double target = reward + gamma_ * bootstrap(next, terminated);
  const double alpha = step_size(s);
  v_[s] += alpha * (target - before);
  if (observed()) notify({episodes(), t, s, -1, target, target - before, alpha, before, v_[s]});
  return target - before;
}

int TdZero::choose(Rng& rng) {
  // S&B §6.1, "Tabular TD(0) for estimating v_π":
  //   Initialize S
  //   Loop for each step of episode:
  //     A ← action given by π for S
  //     Take action A, observe R, S'
  //     V(S) ← V(S) + α[R + γV(S') − V(S)]
  //     S ← S'
  //   until S is terminal
  return sample_policy(state(), rng);
}

void TdZero::learn(const Transition& r, Rng&) {
  update(r.state, r.reward, r.next, r.terminated, episode_steps());
}

NStepTd::NStepTd(const Environment& env, const LearnerConfig& config)
    : PredictionLearner(env, config, algorithm()),
      s_(static_cast<std::size_t>(config.n) + 1),
      r_(static_cast<std::size_t>(config.n) + 1),
      gamma_n_(std::pow(gamma_, static_cast<double>(config.n))) {}

// S&B §7.1, "n-step TD for estimating V ≈ v_π". All stored S_t and R_t are indexed mod n+1.
//   Initialize and store S_0 ≠ terminal;  T ← ∞
//   Loop for t = 0, 1, 2, ...:
//     If t < T, then:
//       Take an action according to π(·|S_t); observe and store R_{t+1} and S_{t+1}
//       If S_{t+1} is terminal, then T ← t + 1
//     τ ← t − n + 1   (the time whose estimate is being updated)
//     If τ ≥ 0: update V(S_τ)                                   (`update_at`)
//   Until τ = T − 1
// The iterations t < T are the steps (`learn`); those with t ≥ T take no action and only
// update the last n − 1 states (`finish`).

void NStepTd::begin(StateIndex s0) {
  s_[0] = s0;
  end_ = std::numeric_limits<std::int64_t>::max();
  bootstrap_at_end_ = false;
}

int NStepTd::choose(Rng& rng) {
  return sample_policy(state(), rng);
}

void NStepTd::learn(const Transition& r, Rng&) {
  const std::int64_t t = episode_steps(), m = config_.n + 1;
  r_[static_cast<std::size_t>((t + 1) % m)] = r.reward;
  s_[static_cast<std::size_t>((t + 1) % m)] = r.next;
  if (r.terminated || r.truncated) {
    end_ = t + 1;
    bootstrap_at_end_ = !r.terminated;  // truncated: the tail bootstraps from V(S_T)
  }
  update_at(t - config_.n + 1);
}

void NStepTd::finish(bool terminated) {
  if (end_ == std::numeric_limits<std::int64_t>::max()) {  // ended by the caller: cut here
    end_ = episode_steps();
    bootstrap_at_end_ = !terminated;
  }
  for (std::int64_t tau = std::max<std::int64_t>(0, end_ - config_.n + 1); tau < end_; ++tau)
    update_at(tau);
}

void NStepTd::update_at(std::int64_t tau) {
  //   If τ ≥ 0:
  //     G ← Σ_{i=τ+1}^{min(τ+n, T)} γ^{i−τ−1} R_i
  //     If τ + n < T, then G ← G + γ^n V(S_{τ+n})
  //     V(S_τ) ← V(S_τ) + α[G − V(S_τ)]
  if (tau < 0) return;
  const std::int64_t n = config_.n, m = n + 1, T = end_;
  auto S = [&](std::int64_t t) { return s_[static_cast<std::size_t>(t % m)]; };
  auto R = [&](std::int64_t t) { return r_[static_cast<std::size_t>(t % m)]; };
  const std::int64_t last = std::min(tau + n, T);
  double g = 0.0, discount = 1.0;
  for (std::int64_t i = tau + 1; i <= last; ++i) g += discount * R(i), discount *= gamma_;
  if (tau + n < T)
    g += gamma_n_ * v_[S(tau + n)];
  else if (bootstrap_at_end_)
    g += discount * v_[S(T)];  // discount = γ^{T−τ} here
  const StateIndex st = S(tau);
  const double before = v_[st];
  const double alpha = step_size(st);
  v_[st] += alpha * (g - before);
  if (observed()) notify({episodes(), tau, st, -1, g, g - before, alpha, before, v_[st]});
}

}  // namespace mdp
