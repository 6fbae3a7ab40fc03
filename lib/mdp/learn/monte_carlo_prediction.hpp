#pragma once
/// @file
/// Monte Carlo prediction: first-visit and every-visit sample averages (S&B §5.1), and
/// constant-α Monte Carlo (every-visit, S&B eq. 6.1).

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// Monte Carlo estimation of V^π from complete episodes.
///
/// - `first_visit` (`mc-first-visit`): V(s) is the average of the returns that follow the first
///   visit to s in each episode (S&B §5.1, box "First-visit MC prediction"), kept
///   incrementally: V ← V + (G − V)/N(s).
/// - `every_visit` (`mc-every-visit`): the same average over every visit (S&B §5.1).
/// - `constant_alpha` (`mc-constant-alpha`): V(S_t) ← V(S_t) + α[G_t − V(S_t)] at every visit
///   (S&B eq. 6.1), α from `LearnerConfig::alpha`.
///
/// A truncated episode contributes its partial returns (there is nothing to bootstrap from in
/// Monte Carlo); use a step limit large enough not to bias the estimate.
class MonteCarloPrediction final : public PredictionLearner {
 public:
  /// Which returns are averaged, and how.
  enum class Mode { first_visit, every_visit, constant_alpha };

  /// A learner of `config.policy` on `env`.
  MonteCarloPrediction(const Environment& env, const LearnerConfig& config, Mode mode);
  /// The catalogue entries of the three modes (name, source, parameters, factory).
  static const AlgorithmInfo& first_visit_algorithm();
  /// See `first_visit_algorithm`.
  static const AlgorithmInfo& every_visit_algorithm();
  /// See `first_visit_algorithm`.
  static const AlgorithmInfo& constant_alpha_algorithm();

  /// The number of returns averaged into V(s) so far.
  std::int64_t returns_count(StateIndex s) const noexcept { return visits_[s]; }

 protected:
  void begin(StateIndex s0) override;
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;
  void finish(bool terminated) override;

 private:
  Mode mode_;
  std::vector<StateIndex> states_;   // S_0 .. S_{T-1}
  std::vector<double> rewards_;      // R_1 .. R_T
  std::vector<char> first_;          // whether S_t is the first visit of its state
  std::vector<std::int64_t> stamp_;  // episode in which each state was last seen
};

}  // namespace mdp
