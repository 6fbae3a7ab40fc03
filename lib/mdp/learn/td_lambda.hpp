#pragma once
/// @file
/// TD(λ) with eligibility traces (S&B §12.2) and true online TD(λ) (S&B §12.5), tabular.

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// TD(λ) (`td-lambda`, S&B §12.2, box "Semi-gradient TD(λ) for estimating v̂ ≈ v_π" with
/// one-hot features): z ← γλz + ∇v̂ with accumulating (z(S) += 1) or replacing (z(S) = 1)
/// traces (`LearnerConfig::trace`), δ = R + γV(S') − V(S), V ← V + αδz. With a count-based
/// step size each entry uses its own visit count.
class TdLambda final : public PredictionLearner {
 public:
  /// A learner of `config.policy` on `env`.
  TdLambda(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  EligibilityTrace z_;
};

/// True online TD(λ) (`true-online-td-lambda`, S&B §12.5, box "True online TD(λ) for
/// estimating wᵀx ≈ v_π", van Seijen et al. 2016) with one-hot features and dutch traces
/// z ← γλz + (1 − αγλ zᵀx)x. Its forward view is the online λ-return algorithm exactly, which
/// holds for a constant α only, so other step sizes are refused.
class TrueOnlineTdLambda final : public PredictionLearner {
 public:
  /// A learner of `config.policy` on `env`; throws `InvalidArgument` unless α is constant.
  TrueOnlineTdLambda(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  EligibilityTrace z_;
  double v_old_ = 0.0;  // V_old: V(S) of the previous step's S'
};

}  // namespace mdp
