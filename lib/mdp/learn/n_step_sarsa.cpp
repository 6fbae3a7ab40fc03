#include "mdp/learn/n_step_sarsa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& NStepSarsa::algorithm() {
  static const AlgorithmInfo info{
      .name = "sarsa-n",
      .title = "n-step Sarsa",
      .section = "§7.2",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::n(), learner_parameter::initial_value()},
      .make = make_learner_of<NStepSarsa>,
  };
  return info;
}

NStepSarsa::NStepSarsa(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()),
      s_(static_cast<std::size_t>(config.n) + 1),
      a_(static_cast<std::size_t>(config.n) + 1),
      r_(static_cast<std::size_t>(config.n) + 1),
      gamma_n_(std::pow(gamma_, static_cast<double>(config.n))) {}

// S&B §7.2, "n-step Sarsa for estimating Q ≈ q* or q_π". Stored S, A, R are indexed mod n+1.
//   Initialize and store S_0 ≠ terminal
//   Select and store an action A_0 ~ π(·|S_0)
//   T ← ∞
//   Loop for t = 0, 1, 2, ...:
//     If t < T:
//       Take action A_t; observe and store R_{t+1} and S_{t+1}
//       If S_{t+1} is terminal: T ← t + 1
//       else: select and store A_{t+1} ~ π(·|S_{t+1})
//     τ ← t − n + 1
//     If τ ≥ 0: update Q(S_τ, A_τ)                               (`update_at`)
//   Until τ = T − 1
// The iterations t < T are the steps (`learn`); those with t ≥ T take no action and only
// update the last n − 1 pairs (`finish`).

void NStepSarsa::begin(StateIndex s0) {
  s_[0] = s0;
  end_ = std::numeric_limits<std::int64_t>::max();
  bootstrap_at_end_ = false;
}

int NStepSarsa::choose(Rng& rng) {
  const std::int64_t t = episode_steps(), m = config_.n + 1;
  int& a = a_[static_cast<std::size_t>(t % m)];
  if (t == 0) a = behave(s_[0], 0, rng);  // A_0; every later A_t was selected in `learn`
  return a;
}

void NStepSarsa::learn(const Transition& r, Rng& rng) {
  const std::int64_t t = episode_steps(), m = config_.n + 1;
  const auto next = static_cast<std::size_t>((t + 1) % m);
  r_[next] = r.reward;
  s_[next] = r.next;
  if (r.terminated) {
    end_ = t + 1;
  } else {
    // A_{t+1} is selected even when the episode is cut here: the cut tail bootstraps from it.
    a_[next] = behave(r.next, t + 1, rng);
    if (r.truncated) {
      end_ = t + 1;
      bootstrap_at_end_ = true;
    }
  }
  update_at(t - config_.n + 1);
}

void NStepSarsa::finish(bool terminated) {
  if (end_ == std::numeric_limits<std::int64_t>::max()) {  // ended by the caller: cut here
    end_ = episode_steps();
    bootstrap_at_end_ = !terminated;
  }
  for (std::int64_t tau = std::max<std::int64_t>(0, end_ - config_.n + 1); tau < end_; ++tau)
    update_at(tau);
}

void NStepSarsa::update_at(std::int64_t tau) {
  //   If τ ≥ 0:
  //     G ← Σ_{i=τ+1}^{min(τ+n, T)} γ^{i−τ−1} R_i
  //     If τ + n < T: G ← G + γ^n Q(S_{τ+n}, A_{τ+n})
  //     Q(S_τ, A_τ) ← Q(S_τ, A_τ) + α[G − Q(S_τ, A_τ)]
  if (tau < 0) return;
  const std::int64_t n = config_.n, m = n + 1, T = end_;
  auto S = [&](std::int64_t t) { return s_[static_cast<std::size_t>(t % m)]; };
  auto A = [&](std::int64_t t) { return a_[static_cast<std::size_t>(t % m)]; };
  auto R = [&](std::int64_t t) { return r_[static_cast<std::size_t>(t % m)]; };
  const std::int64_t last = std::min(tau + n, T);
  double g = 0.0, discount = 1.0;
  for (std::int64_t i = tau + 1; i <= last; ++i) g += discount * R(i), discount *= gamma_;
  if (tau + n < T)
    g += gamma_n_ * q_[slot(S(tau + n), A(tau + n))];
  else if (bootstrap_at_end_)
    g += discount * q_[slot(S(T), A(T))];
  const std::int64_t k = slot(S(tau), A(tau));
  const double before = q_[k], alpha = step_size(k);
  q_[k] += alpha * (g - before);
  report(tau, S(tau), A(tau), g, alpha, before);
}

}  // namespace mdp
