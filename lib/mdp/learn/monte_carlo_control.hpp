#pragma once
/// @file
/// Monte Carlo control: exploring starts (S&B §5.3), on-policy first-visit control with ε-soft
/// policies (§5.4), and off-policy control with weighted importance sampling (§5.7).

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// The episode buffer shared by the Monte Carlo control methods.
class MonteCarloControlBase : public ControlLearner {
 protected:
  /// A Monte Carlo control learner `info` on `env`.
  MonteCarloControlBase(const Environment& env, const LearnerConfig& config,
                        const AlgorithmInfo& info);

  /// Records step t of the episode: S_t, A_t, R_{t+1} and b(A_t|S_t); marks whether (S_t, A_t)
  /// is its first visit in this episode.
  void record(StateIndex s, int a, double reward, double behaviour_probability);
  /// Clears the buffer for a new episode.
  void begin(StateIndex s0) override;
  /// Records the step (with `behaviour_probability_` as b(A_t|S_t)).
  void learn(const Transition& t, Rng& rng) override;
  /// The backward pass of S&B §5.3 and §5.4: Q(S_t, A_t) ← the average of its first-visit
  /// returns.
  void average_first_visit_returns();

  std::vector<StateIndex> states_;      ///< S_0 .. S_{T-1}
  std::vector<int> actions_;            ///< A_0 .. A_{T-1}
  std::vector<double> rewards_;         ///< R_1 .. R_T
  std::vector<double> behaviour_;       ///< b(A_t|S_t) (off-policy only)
  std::vector<char> first_;             ///< whether (S_t, A_t) is a first visit
  double behaviour_probability_ = 1.0;  ///< b(A_t|S_t) of the action just chosen

 private:
  std::vector<std::int64_t> stamp_;  // episode in which each slot was last visited
};

/// Monte Carlo with exploring starts (`mc-es`, S&B §5.3, box "Monte Carlo ES"): each episode
/// starts from a state–action pair drawn uniformly from all pairs (`Environment::reset_to`),
/// then follows the greedy policy (ties at random); Q(s,a) is the average of first-visit
/// returns. Needs a step limit on tasks where a greedy policy may never terminate.
class MonteCarloExploringStarts final : public MonteCarloControlBase {
 public:
  /// A learner on `env` (which must support `reset_to`).
  MonteCarloExploringStarts(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();
  std::optional<StateIndex> exploring_start(Rng& rng) override;

 protected:
  int choose(Rng& rng) override;
  void finish(bool terminated) override;

 private:
  int start_action_ = -1;  // A_0 of the exploring start, until taken
};

/// On-policy first-visit Monte Carlo control for ε-soft policies (`mc-on-policy`, S&B §5.4):
/// episodes follow the ε-greedy policy of the current Q; Q(s,a) is the average of first-visit
/// returns; the policy is made ε-greedy on the new Q after each episode.
class OnPolicyMonteCarloControl final : public MonteCarloControlBase {
 public:
  /// A learner on `env`.
  OnPolicyMonteCarloControl(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  int choose(Rng& rng) override;
  void finish(bool terminated) override;
};

/// Off-policy Monte Carlo control (`mc-off-policy`, S&B §5.7): the behaviour b is the
/// configured exploration on the current Q (soft), the target π is greedy with ties broken
/// consistently (first maximiser); Q is the weighted-importance-sampling average
/// Q ← Q + W/C (G − Q) (eq. 5.8), processed backwards until the behaviour's action differs
/// from π's.
class OffPolicyMonteCarloControl final : public MonteCarloControlBase {
 public:
  /// A learner on `env`.
  OffPolicyMonteCarloControl(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

 protected:
  int choose(Rng& rng) override;
  void finish(bool terminated) override;

 private:
  std::vector<double> c_;  // cumulative importance weights C(s,a)
};

}  // namespace mdp
