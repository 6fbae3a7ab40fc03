#include "mdp/learn/td_control.hpp"

#include <algorithm>

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& Sarsa::algorithm() {
  static const AlgorithmInfo info{
      .name = "sarsa",
      .title = "Sarsa (on-policy TD control)",
      .section = "§6.4",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<Sarsa>,
  };
  return info;
}

const AlgorithmInfo& QLearning::algorithm() {
  static const AlgorithmInfo info{
      .name = "q-learning",
      .title = "Q-learning (off-policy TD control)",
      .section = "§6.5",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<QLearning>,
  };
  return info;
}

const AlgorithmInfo& ExpectedSarsa::algorithm() {
  static const AlgorithmInfo info{
      .name = "expected-sarsa",
      .title = "Expected Sarsa",
      .section = "§6.6",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<ExpectedSarsa>,
  };
  return info;
}

const AlgorithmInfo& DoubleQLearning::algorithm() {
  static const AlgorithmInfo info{
      .name = "double-q",
      .title = "Double Q-learning",
      .section = "§6.7",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<DoubleQLearning>,
  };
  return info;
}

// ---------------------------------------------------------------------------------------------
// Sarsa

Sarsa::Sarsa(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()) {}

int Sarsa::choose(Rng& rng) {
  // S&B §6.4, "Sarsa (on-policy TD control) for estimating Q ≈ q*":
  //   Initialize S
  //   Choose A from S using policy derived from Q (e.g., ε-greedy)
  //   Loop for each step of episode:
  //     Take action A, observe R, S'
  //     Choose A' from S' using policy derived from Q (e.g., ε-greedy)
  //     Q(S,A) ← Q(S,A) + α[R + γQ(S',A') − Q(S,A)]
  //     S ← S';  A ← A'
  //   until S is terminal
  // A is chosen before the loop; every later A is the A' of the previous step.
  return episode_steps() == 0 ? behave(state(), 0, rng) : next_action_;
}

void Sarsa::learn(const Transition& r, Rng& rng) {
  const std::int64_t t = episode_steps();
  double target = r.reward;
  next_action_ = -1;
  if (!r.terminated) {
    // A' is chosen even when the episode is cut here: it is the bootstrap of the cut tail.
    next_action_ = behave(r.next, t + 1, rng);
    target += gamma_ * q_[slot(r.next, next_action_)];
  }
  const std::int64_t k = slot(r.state, r.action);
  const double before = q_[k], alpha = step_size(k);
  q_[k] += alpha * (target - before);
  report(t, r.state, r.action, target, alpha, before);
}

// ---------------------------------------------------------------------------------------------
// Q-learning

QLearning::QLearning(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()) {}

int QLearning::choose(Rng& rng) {
  // S&B §6.5, "Q-learning (off-policy TD control) for estimating π ≈ π*":
  //   Initialize S
  //   Loop for each step of episode:
  //     Choose A from S using policy derived from Q (e.g., ε-greedy)
  //     Take action A, observe R, S'
  //     Q(S,A) ← Q(S,A) + α[R + γ max_a Q(S',a) − Q(S,A)]
  //     S ← S'
  //   until S is terminal
  return behave(state(), episode_steps(), rng);
}

void QLearning::learn(const Transition& r, Rng&) {
  const double target = r.reward + gamma_ * max_bootstrap(r.next, r.terminated);
  const std::int64_t k = slot(r.state, r.action);
  const double before = q_[k], alpha = step_size(k);
  q_[k] += alpha * (target - before);
  report(episode_steps(), r.state, r.action, target, alpha, before);
}

// ---------------------------------------------------------------------------------------------
// Expected Sarsa

ExpectedSarsa::ExpectedSarsa(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()) {}

int ExpectedSarsa::choose(Rng& rng) {
  // S&B §6.6: Q-learning's loop with the target of eq. 6.9,
  //   Q(S,A) ← Q(S,A) + α[R + γ Σ_a π(a|S')Q(S',a) − Q(S,A)]
  // where π is the behaviour policy at the next step.
  return behave(state(), episode_steps(), rng);
}

void ExpectedSarsa::learn(const Transition& r, Rng&) {
  const std::int64_t t = episode_steps();
  double target = r.reward;
  if (!r.terminated)
    target += gamma_ * config_.exploration.expected_value(q(r.next), exploration_parameter(t + 1));
  const std::int64_t k = slot(r.state, r.action);
  const double before = q_[k], alpha = step_size(k);
  q_[k] += alpha * (target - before);
  report(t, r.state, r.action, target, alpha, before);
}

// ---------------------------------------------------------------------------------------------
// Double Q-learning

DoubleQLearning::DoubleQLearning(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()), q2_(q_), updates2_(updates_) {
  int widest = 1;
  for (StateIndex s = 0; s < layout_.num_states(); ++s) widest = std::max(widest, layout_.size(s));
  sum_.resize(static_cast<std::size_t>(widest));
}

int DoubleQLearning::choose(Rng& rng) {
  // S&B §6.7, "Double Q-learning, for estimating Q1 ≈ Q2 ≈ q*":
  //   Initialize S
  //   Loop for each step of episode:
  //     Choose A from S using the policy ε-greedy in Q1 + Q2
  //     Take action A, observe R, S'
  //     With 0.5 probability:
  //       Q1(S,A) ← Q1(S,A) + α(R + γQ2(S', argmax_a Q1(S',a)) − Q1(S,A))
  //     else:
  //       Q2(S,A) ← Q2(S,A) + α(R + γQ1(S', argmax_a Q2(S',a)) − Q2(S,A))
  //     S ← S'
  //   until S is terminal
  const StateIndex s = state();
  const std::int64_t b = layout_.begin(s);
  const int n = layout_.size(s);
  for (int i = 0; i < n; ++i) sum_[i] = q_[b + i] + q2_[b + i];
  return config_.exploration.select(std::span<const double>(sum_.data(), n),
                                    exploration_parameter(episode_steps()), rng);
}

void DoubleQLearning::learn(const Transition& r, Rng& rng) {
  const bool first = rng.uniform() < 0.5;
  HugePageVector<double>& upd = first ? q_ : q2_;
  const HugePageVector<double>& other = first ? q2_ : q_;
  double target = r.reward;
  if (!r.terminated) {
    const std::int64_t nb = layout_.begin(r.next);
    const std::span<const double> row(upd.data() + nb,
                                      static_cast<std::size_t>(layout_.size(r.next)));
    target += gamma_ * other[nb + greedy_action(row, rng)];
  }
  const std::int64_t k = slot(r.state, r.action);
  std::vector<std::int64_t>& counts = first ? updates_ : updates2_;
  const double alpha =
      config_.alpha.needs_counts() ? config_.alpha(++counts[k]) : config_.alpha.parameter();
  const double before = upd[k];
  upd[k] += alpha * (target - before);
  if (observed())
    notify({episodes(), episode_steps(), r.state, r.action, target, target - before, alpha, before,
            upd[k], false});
}

std::vector<double> DoubleQLearning::action_values() const {
  std::vector<double> avg(q_.size());
  for (std::size_t k = 0; k < q_.size(); ++k) avg[k] = 0.5 * (q_[k] + q2_[k]);
  return avg;
}

std::vector<double> DoubleQLearning::state_values() const {
  const std::vector<double> avg = action_values();
  std::vector<double> v(static_cast<std::size_t>(layout_.num_states()), 0.0);
  for (StateIndex s = 0; s < layout_.num_states(); ++s)
    if (layout_.size(s) > 0)
      v[s] = max_value(std::span<const double>(avg.data() + layout_.begin(s),
                                               static_cast<std::size_t>(layout_.size(s))));
  return v;
}

}  // namespace mdp
