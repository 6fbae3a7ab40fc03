#include "mdp/learn/monte_carlo_prediction.hpp"

namespace mdp {

namespace {
const char* name_of(MonteCarloPrediction::Mode m) {
  switch (m) {
    case MonteCarloPrediction::Mode::first_visit:
      return "mc-first-visit";
    case MonteCarloPrediction::Mode::every_visit:
      return "mc-every-visit";
    case MonteCarloPrediction::Mode::constant_alpha:
      return "mc-constant-alpha";
  }
  return "mc-first-visit";
}
}  // namespace

MonteCarloPrediction::MonteCarloPrediction(const Environment& env, const LearnerConfig& config,
                                           Mode mode)
    : PredictionLearner(env, config, algorithm_info(name_of(mode))),
      mode_(mode),
      stamp_(static_cast<std::size_t>(env.num_states()), -1) {}

// S&B §5.1, "First-visit MC prediction, for estimating V ≈ v_π":
//   Generate an episode following π: S_0, A_0, R_1, S_1, A_1, R_2, ..., S_{T-1}, A_{T-1}, R_T
//   (`begin`, `choose`, `learn`), then the backward pass over it (`finish`).

void MonteCarloPrediction::begin(StateIndex) {
  states_.clear();
  rewards_.clear();
  first_.clear();
}

int MonteCarloPrediction::choose(Rng& rng) {
  return sample_policy(state(), rng);
}

void MonteCarloPrediction::learn(const Transition& r, Rng&) {
  const StateIndex s = r.state;
  states_.push_back(s);
  first_.push_back(stamp_[s] != episodes());
  stamp_[s] = episodes();
  rewards_.push_back(r.reward);
}

void MonteCarloPrediction::finish(bool) {
  //   G ← 0
  //   Loop for each step of episode, t = T−1, T−2, ..., 0:
  //     G ← γG + R_{t+1}
  //     Unless S_t appears in S_0, S_1, ..., S_{t−1}:        (first-visit only)
  //       Append G to Returns(S_t); V(S_t) ← average(Returns(S_t))
  const std::int64_t episode = episodes();
  double g = 0.0;
  for (auto t = static_cast<std::int64_t>(states_.size()) - 1; t >= 0; --t) {
    g = gamma_ * g + rewards_[t];
    if (mode_ == Mode::first_visit && !first_[t]) continue;
    const StateIndex st = states_[t];
    const double before = v_[st];
    double alpha;
    if (mode_ == Mode::constant_alpha) {
      alpha = step_size(st);  // eq. 6.1: V(S_t) ← V(S_t) + α[G_t − V(S_t)]
    } else {
      alpha = 1.0 / static_cast<double>(++visits_[st]);  // the running average of the returns
    }
    v_[st] += alpha * (g - before);
    if (observed()) notify({episode, t, st, -1, g, g - before, alpha, before, v_[st], false});
  }
}

}  // namespace mdp
