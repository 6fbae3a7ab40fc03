#pragma once
/// @file
/// The offline λ-return algorithm (S&B §12.1), tabular.

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// The offline λ-return algorithm (`offline-lambda-return`, S&B §12.1, eq. 12.4): V is not
/// changed during an episode; at its end, for t = 0, 1, …, T−1 in turn,
///   V(S_t) ← V(S_t) + α[G^λ_t − V(S_t)],
/// where the λ-return G^λ_t = (1−λ) Σ_{n≥1} λ^{n−1} G_{t:t+n} (eq. 12.2, the weight of the
/// n-step returns that reach the end of the episode going to the full return G_t, eq. 12.3) is
/// computed from the values the episode started with (the weights "are not changed during the
/// episode"). It is computed backwards in O(T) by the recursion
///   G^λ_t = R_{t+1} + γ[(1−λ) V(S_{t+1}) + λ G^λ_{t+1}],   G^λ_{T−1} = R_T,
/// which expands to eq. 12.3. λ = 0 gives offline TD(0), λ = 1 the Monte Carlo return (then
/// this is constant-α MC, with the updates applied in time order). A truncated episode
/// bootstraps its tail from V(S_T). Figure 12.3 compares it with n-step TD on the 19-state
/// random walk.
class OfflineLambdaReturn final : public PredictionLearner {
 public:
  /// A learner of `config.policy` on `env`, λ = `config.lambda`.
  OfflineLambdaReturn(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
  void finish(bool terminated) override;

 private:
  std::vector<StateIndex> states_;  // S_0 .. S_T (S_T: the state the episode ended in)
  std::vector<double> rewards_;     // R_1 .. R_T
  std::vector<double> targets_;     // G^λ_0 .. G^λ_{T−1}
};

}  // namespace mdp
