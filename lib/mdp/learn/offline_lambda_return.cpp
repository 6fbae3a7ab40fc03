#include "mdp/learn/offline_lambda_return.hpp"

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& OfflineLambdaReturn::algorithm() {
  static const AlgorithmInfo info{
      .name = "offline-lambda-return",
      .title = "Offline λ-return algorithm (eq. 12.4)",
      .section = "§12.1",
      .kind = LearnerKind::prediction,
      .episodic_only = true,
      .parameters = {learner_parameter::alpha(), learner_parameter::lambda(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<OfflineLambdaReturn>,
  };
  return info;
}

OfflineLambdaReturn::OfflineLambdaReturn(const Environment& env, const LearnerConfig& config)
    : PredictionLearner(env, config, algorithm()) {}

// S&B §12.1: generate the episode S_0, R_1, S_1, …, R_T, S_T without changing V
// (`begin`, `choose`, `learn`); then the updates of eq. 12.4 (`finish`).

void OfflineLambdaReturn::begin(StateIndex s0) {
  states_.clear();
  rewards_.clear();
  states_.push_back(s0);
}

int OfflineLambdaReturn::choose(Rng& rng) {
  return sample_policy(state(), rng);
}

void OfflineLambdaReturn::learn(const Transition& r, Rng&) {
  rewards_.push_back(r.reward);
  states_.push_back(r.next);
}

void OfflineLambdaReturn::finish(bool terminated) {
  // The λ-returns from the values the episode started with, backwards:
  //   G^λ_t = R_{t+1} + γ[(1−λ) V(S_{t+1}) + λ G^λ_{t+1}]
  // At the end the bootstrap is 0 for a terminal S_T (G^λ_{T−1} = R_T) and V(S_T) for a
  // truncated episode, where G^λ_T stands for the unknown remainder.
  const auto T = static_cast<std::int64_t>(rewards_.size());
  const double lambda = config_.lambda;
  targets_.resize(static_cast<std::size_t>(T));
  double next_return = terminated ? 0.0 : v_[states_[T]];  // G^λ_T
  for (std::int64_t t = T - 1; t >= 0; --t) {
    const StateIndex after = states_[t + 1];
    const double v_after = (t + 1 == T) ? next_return : v_[after];
    const double g = rewards_[t] + gamma_ * ((1.0 - lambda) * v_after + lambda * next_return);
    targets_[t] = g;
    next_return = g;
  }

  //   for t = 0, …, T−1:  V(S_t) ← V(S_t) + α[G^λ_t − V(S_t)]      (eq. 12.4)
  for (std::int64_t t = 0; t < T; ++t) {
    const StateIndex st = states_[t];
    const double before = v_[st];
    const double alpha = step_size(st);
    v_[st] += alpha * (targets_[t] - before);
    if (observed())
      notify(
          {episodes(), t, st, -1, targets_[t], targets_[t] - before, alpha, before, v_[st], false});
  }
}

}  // namespace mdp
