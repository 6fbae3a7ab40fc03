#include "mdp/learn/monte_carlo_prediction.hpp"

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& MonteCarloPrediction::first_visit_algorithm() {
  static const AlgorithmInfo info{
      .name = "mc-first-visit",
      .title = "First-visit Monte Carlo prediction",
      .section = "§5.1",
      .kind = LearnerKind::prediction,
      .episodic_only = true,
      .parameters = {learner_parameter::initial_value()},
      .make = [](const Environment& env, const LearnerConfig& config) -> std::unique_ptr<Learner> {
        return std::make_unique<MonteCarloPrediction>(env, config, Mode::first_visit);
      },
  };
  return info;
}

const AlgorithmInfo& MonteCarloPrediction::every_visit_algorithm() {
  static const AlgorithmInfo info{
      .name = "mc-every-visit",
      .title = "Every-visit Monte Carlo prediction",
      .section = "§5.1",
      .kind = LearnerKind::prediction,
      .episodic_only = true,
      .parameters = {learner_parameter::initial_value()},
      .make = [](const Environment& env, const LearnerConfig& config) -> std::unique_ptr<Learner> {
        return std::make_unique<MonteCarloPrediction>(env, config, Mode::every_visit);
      },
  };
  return info;
}

const AlgorithmInfo& MonteCarloPrediction::constant_alpha_algorithm() {
  static const AlgorithmInfo info{
      .name = "mc-constant-alpha",
      .title = "Constant-α Monte Carlo (every-visit, eq. 6.1)",
      .section = "§6.1",
      .kind = LearnerKind::prediction,
      .episodic_only = true,
      .parameters = {learner_parameter::alpha(), learner_parameter::initial_value()},
      .make = [](const Environment& env, const LearnerConfig& config) -> std::unique_ptr<Learner> {
        return std::make_unique<MonteCarloPrediction>(env, config, Mode::constant_alpha);
      },
  };
  return info;
}

namespace {
const AlgorithmInfo& info_of(MonteCarloPrediction::Mode m) {
  switch (m) {
    case MonteCarloPrediction::Mode::every_visit:
      return MonteCarloPrediction::every_visit_algorithm();
    case MonteCarloPrediction::Mode::constant_alpha:
      return MonteCarloPrediction::constant_alpha_algorithm();
    case MonteCarloPrediction::Mode::first_visit:
      break;
  }
  return MonteCarloPrediction::first_visit_algorithm();
}
}  // namespace

MonteCarloPrediction::MonteCarloPrediction(const Environment& env, const LearnerConfig& config,
                                           Mode mode)
    : PredictionLearner(env, config, info_of(mode)),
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
