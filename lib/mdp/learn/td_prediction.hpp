#pragma once
/// @file
/// One-step and n-step temporal-difference prediction (S&B §6.1 and §7.1).

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// Tabular TD(0) (`td0`, S&B §6.1): V(S) ← V(S) + α[R + γV(S') − V(S)] after every step.
class TdZero final : public PredictionLearner {
 public:
  /// A learner of `config.policy` on `env`.
  TdZero(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

  /// One TD(0) update from the transition (s, r, s'), as in the pseudocode's last line. Exposed
  /// so that a walkthrough can feed given transitions; returns the TD error δ.
  double update(StateIndex s, double reward, StateIndex next, bool terminated, std::int64_t t = 0);

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
};

/// n-step TD prediction (`td-n`, S&B §7.1): the target is the n-step return
/// G_{t:t+n} = R_{t+1} + γR_{t+2} + … + γ^{n−1}R_{t+n} + γ^n V(S_{t+n}) (eq. 7.1), truncated at
/// the end of the episode. When the episode is truncated rather than terminated, the tail
/// bootstraps from V of the last state.
class NStepTd final : public PredictionLearner {
 public:
  /// A learner of `config.policy` on `env`, n = `config.n`.
  NStepTd(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
  void finish(bool terminated) override;

 private:
  std::vector<StateIndex> s_;      // S_t mod (n+1)
  std::vector<double> r_;          // R_t mod (n+1)
  double gamma_n_;                 // γ^n
  std::int64_t end_ = 0;           // T, the length of the episode once known (else the maximum)
  bool bootstrap_at_end_ = false;  // cut rather than terminated: the tail bootstraps from V(S_T)

  void update_at(std::int64_t tau);
};

}  // namespace mdp
