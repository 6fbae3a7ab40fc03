#pragma once
/// @file
/// n-step Sarsa (S&B §7.2).

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// n-step Sarsa (`sarsa-n`, S&B §7.2, box "n-step Sarsa for estimating Q ≈ q*"): the target
/// is the n-step return G_{t:t+n} = R_{t+1} + … + γ^{n−1}R_{t+n} + γ^n Q(S_{t+n}, A_{t+n})
/// (eq. 7.4), following the ε-greedy behaviour. A truncated episode bootstraps its tail from
/// Q(S_T, A_T).
class NStepSarsa final : public ControlLearner {
 public:
  /// A learner on `env`, n = `config.n`.
  NStepSarsa(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
  void finish(bool terminated) override;

 private:
  std::vector<StateIndex> s_;      // S_t mod (n+1)
  std::vector<int> a_;             // A_t mod (n+1)
  std::vector<double> r_;          // R_t mod (n+1)
  double gamma_n_;                 // γ^n
  std::int64_t end_ = 0;           // T, the length of the episode once known (else the maximum)
  bool bootstrap_at_end_ = false;  // cut rather than terminated: the tail bootstraps

  void update_at(std::int64_t tau);
};

}  // namespace mdp
