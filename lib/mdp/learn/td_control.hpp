#pragma once
/// @file
/// One-step TD control: Sarsa (S&B §6.4), Q-learning (§6.5), Expected Sarsa (§6.6) and
/// Double Q-learning (§6.7).

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// Sarsa (`sarsa`, S&B §6.4): Q(S,A) ← Q(S,A) + α[R + γQ(S',A') − Q(S,A)], with A' the action
/// the behaviour policy then takes. On-policy: it learns the value of the ε-greedy policy it
/// follows, and with a GLIE ε schedule converges to Q*.
class Sarsa final : public ControlLearner {
 public:
  /// A learner on `env`.
  Sarsa(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  int next_action_ = -1;  // A', chosen in learn
};

/// Q-learning (`q-learning`, S&B §6.5, eq. 6.8):
/// Q(S,A) ← Q(S,A) + α[R + γ max_a Q(S',a) − Q(S,A)]. Off-policy: learns Q* whatever the
/// (sufficiently exploring) behaviour.
class QLearning final : public ControlLearner {
 public:
  /// A learner on `env`.
  QLearning(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
};

/// Expected Sarsa (`expected-sarsa`, S&B §6.6, eq. 6.9):
/// Q(S,A) ← Q(S,A) + α[R + γ Σ_a π(a|S')Q(S',a) − Q(S,A)], π the behaviour policy (ε-greedy or
/// softmax on the current Q, ties sharing the greedy mass).
class ExpectedSarsa final : public ControlLearner {
 public:
  /// A learner on `env`.
  ExpectedSarsa(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
};

/// Double Q-learning (`double-q`, S&B §6.7, eq. 6.10): two tables; the behaviour is ε-greedy in
/// Q1 + Q2, and each step a fair coin picks which table to update, selecting the maximising
/// action with it and evaluating that action with the other. Removes Q-learning's
/// maximisation bias (Example 6.7). `action_values()` reports (Q1 + Q2)/2.
class DoubleQLearning final : public ControlLearner {
 public:
  /// A learner on `env`.
  DoubleQLearning(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();
  std::vector<double> action_values() const override;
  std::vector<double> state_values() const override;

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  HugePageVector<double> q2_;
  std::vector<std::int64_t> updates2_;
  std::vector<double> sum_;  // scratch: Q1(s,·) + Q2(s,·)
};

}  // namespace mdp
