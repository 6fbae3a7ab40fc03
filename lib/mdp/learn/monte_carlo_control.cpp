#include "mdp/learn/monte_carlo_control.hpp"

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& MonteCarloExploringStarts::algorithm() {
  static const AlgorithmInfo info{
      .name = "mc-es",
      .title = "Monte Carlo with exploring starts",
      .section = "§5.3",
      .kind = LearnerKind::control,
      .episodic_only = true,
      .needs_exploring_starts = true,
      .parameters = {learner_parameter::initial_value()},
      .make = make_learner_of<MonteCarloExploringStarts>,
  };
  return info;
}

const AlgorithmInfo& OnPolicyMonteCarloControl::algorithm() {
  static const AlgorithmInfo info{
      .name = "mc-on-policy",
      .title = "On-policy first-visit Monte Carlo control (ε-soft)",
      .section = "§5.4",
      .kind = LearnerKind::control,
      .episodic_only = true,
      .parameters = {learner_parameter::exploration(), learner_parameter::epsilon(),
                     learner_parameter::temperature(), learner_parameter::initial_value()},
      .make = make_learner_of<OnPolicyMonteCarloControl>,
  };
  return info;
}

const AlgorithmInfo& OffPolicyMonteCarloControl::algorithm() {
  static const AlgorithmInfo info{
      .name = "mc-off-policy",
      .title = "Off-policy Monte Carlo control (weighted importance sampling)",
      .section = "§5.7",
      .kind = LearnerKind::control,
      .episodic_only = true,
      .parameters = {learner_parameter::exploration(), learner_parameter::epsilon(),
                     learner_parameter::temperature(), learner_parameter::initial_value()},
      .make = make_learner_of<OffPolicyMonteCarloControl>,
  };
  return info;
}

MonteCarloControlBase::MonteCarloControlBase(const Environment& env, const LearnerConfig& config,
                                             const AlgorithmInfo& info)
    : ControlLearner(env, config, info), stamp_(q_.size(), -1) {
  count_updates();  // the sample averages count every update, whatever LearnerConfig::alpha says
}

void MonteCarloControlBase::begin(StateIndex) {
  states_.clear();
  actions_.clear();
  rewards_.clear();
  behaviour_.clear();
  first_.clear();
}

void MonteCarloControlBase::learn(const Transition& r, Rng&) {
  record(r.state, r.action, r.reward, behaviour_probability_);
}

void MonteCarloControlBase::average_first_visit_returns() {
  //   G ← 0
  //   Loop for each step of episode, t = T−1, T−2, ..., 0:
  //     G ← γG + R_{t+1}
  //     Unless the pair S_t, A_t appears in S_0, A_0, ..., S_{t−1}, A_{t−1}:
  //       Append G to Returns(S_t, A_t);  Q(S_t, A_t) ← average(Returns(S_t, A_t))
  double g = 0.0;
  for (auto t = static_cast<std::int64_t>(states_.size()) - 1; t >= 0; --t) {
    g = gamma_ * g + rewards_[t];
    if (!first_[t]) continue;
    const std::int64_t k = slot(states_[t], actions_[t]);
    const double before = q_[k], alpha = 1.0 / static_cast<double>(++updates_[k]);
    q_[k] += alpha * (g - before);
    report(t, states_[t], actions_[t], g, alpha, before);
  }
}

void MonteCarloControlBase::record(StateIndex s, int a, double reward, double b) {
  const std::int64_t k = slot(s, a);
  states_.push_back(s);
  actions_.push_back(a);
  rewards_.push_back(reward);
  behaviour_.push_back(b);
  first_.push_back(stamp_[k] != episodes());
  stamp_[k] = episodes();
}

// ---------------------------------------------------------------------------------------------
// Monte Carlo ES

MonteCarloExploringStarts::MonteCarloExploringStarts(const Environment& env,
                                                     const LearnerConfig& config)
    : MonteCarloControlBase(env, config, algorithm()) {}

// S&B §5.3, "Monte Carlo ES (Exploring Starts), for estimating π ≈ π*":
//   Choose S_0 ∈ S, A_0 ∈ A(S_0) randomly such that all pairs have probability > 0
//   Generate an episode from S_0, A_0, following π: S_0, A_0, R_1, ..., S_{T−1}, A_{T−1}, R_T
//   G ← 0
//   Loop for each step of episode, t = T−1, T−2, ..., 0:
//     G ← γG + R_{t+1}
//     Unless the pair S_t, A_t appears in S_0, A_0, S_1, A_1, ..., S_{t−1}, A_{t−1}:
//       Append G to Returns(S_t, A_t)
//       Q(S_t, A_t) ← average(Returns(S_t, A_t))
//       π(S_t) ← argmax_a Q(S_t, a)
// π is greedy in Q throughout (ties at random), so it is not stored.

std::optional<StateIndex> MonteCarloExploringStarts::exploring_start(Rng& rng) {
  const auto start = static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(q_.size())));
  const StateIndex s = layout_.state_of(start);
  start_action_ = static_cast<int>(start - layout_.begin(s));
  return s;
}

int MonteCarloExploringStarts::choose(Rng& rng) {
  if (episode_steps() == 0 && start_action_ >= 0) {
    const int a = start_action_;  // A_0 of the exploring start
    start_action_ = -1;
    return a;
  }
  return greedy_action(q(state()), rng);
}

void MonteCarloExploringStarts::finish(bool) {
  average_first_visit_returns();
}

// ---------------------------------------------------------------------------------------------
// On-policy first-visit MC control

OnPolicyMonteCarloControl::OnPolicyMonteCarloControl(const Environment& env,
                                                     const LearnerConfig& config)
    : MonteCarloControlBase(env, config, algorithm()) {}

// S&B §5.4, "On-policy first-visit MC control (for ε-soft policies), estimates π ≈ π*":
//   Generate an episode following π: S_0, A_0, R_1, ..., S_{T−1}, A_{T−1}, R_T
//   G ← 0
//   Loop for each step of episode, t = T−1, T−2, ..., 0:
//     G ← γG + R_{t+1}
//     Unless the pair S_t, A_t appears in S_0, A_0, ..., S_{t−1}, A_{t−1}:
//       Append G to Returns(S_t, A_t);  Q(S_t, A_t) ← average(Returns(S_t, A_t))
//       A* ← argmax_a Q(S_t, a)
//       For all a ∈ A(S_t): π(a|S_t) ← 1 − ε + ε/|A(S_t)| if a = A*, ε/|A(S_t)| otherwise
// π is the ε-greedy policy of the current Q (ties at random), so it is not stored.

int OnPolicyMonteCarloControl::choose(Rng& rng) {
  return behave(state(), episode_steps(), rng);
}

void OnPolicyMonteCarloControl::finish(bool) {
  average_first_visit_returns();
}

// ---------------------------------------------------------------------------------------------
// Off-policy MC control

OffPolicyMonteCarloControl::OffPolicyMonteCarloControl(const Environment& env,
                                                       const LearnerConfig& config)
    : MonteCarloControlBase(env, config, algorithm()), c_(q_.size(), 0.0) {}

// S&B §5.7, "Off-policy MC control, for estimating π ≈ π*":
//   b ← any soft policy   (here: the configured exploration on the current Q)
//   Generate an episode using b: S_0, A_0, R_1, ..., S_{T−1}, A_{T−1}, R_T
//   G ← 0;  W ← 1
//   Loop for each step of episode, t = T−1, T−2, ..., 0:
//     G ← γG + R_{t+1}
//     C(S_t, A_t) ← C(S_t, A_t) + W
//     Q(S_t, A_t) ← Q(S_t, A_t) + W/C(S_t, A_t) [G − Q(S_t, A_t)]
//     π(S_t) ← argmax_a Q(S_t, a)   (with ties broken consistently)
//     If A_t ≠ π(S_t) then exit inner Loop (proceed to next episode)
//     W ← W · 1/b(A_t|S_t)

int OffPolicyMonteCarloControl::choose(Rng& rng) {
  const StateIndex s = state();
  const double x = exploration_parameter(episode_steps());
  const int a = config_.exploration.select(q(s), x, rng);
  behaviour_probability_ = config_.exploration.probability(q(s), x, a);
  return a;
}

void OffPolicyMonteCarloControl::finish(bool) {
  double g = 0.0, w = 1.0;
  for (auto t = static_cast<std::int64_t>(states_.size()) - 1; t >= 0; --t) {
    g = gamma_ * g + rewards_[t];
    const StateIndex st = states_[t];
    const std::int64_t k = slot(st, actions_[t]);
    c_[k] += w;
    const double before = q_[k], ratio = w / c_[k];
    q_[k] += ratio * (g - before);
    report(t, st, actions_[t], g, ratio, before);
    if (actions_[t] != first_greedy_action(q(st))) break;
    w /= behaviour_[t];
  }
}

}  // namespace mdp
