#pragma once
/// @file
/// Control with eligibility traces: Sarsa(λ) (S&B §12.7) and Watkins's Q(λ) (S&B §12.10).

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// Sarsa(λ) (`sarsa-lambda`, S&B §12.7, box "Sarsa(λ) with binary features", tabular):
/// δ = R + γQ(S',A') − Q(S,A), Q ← Q + αδz, z ← γλz, with accumulating (z(S,A) += 1) or
/// replacing (z(S,A) = 1) traces. With a count-based step size each entry uses its own count.
class SarsaLambda final : public ControlLearner {
 public:
  /// A learner on `env`.
  SarsaLambda(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  EligibilityTrace z_;
  int next_action_ = -1;  // A', chosen in learn
};

/// Watkins's Q(λ) (`q-lambda`, S&B §12.10; the tabular algorithm of the first edition,
/// Figure 7.14): the target bootstraps from max_a Q(S',a); traces decay by γλ while the
/// behaviour keeps taking greedy actions and are cut to zero after an exploratory one, so the
/// backup never looks past a non-greedy action.
class WatkinsQLambda final : public ControlLearner {
 public:
  /// A learner on `env`.
  WatkinsQLambda(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  EligibilityTrace z_;
  int next_action_ = -1;  // A', chosen in learn
};

}  // namespace mdp
