#pragma once
/// @file
/// Control with linear action-value functions q̂(s, a, w) = q₀ + w_a·x(s) over features x
/// (lib/mdp/approx/features.hpp): episodic semi-gradient Sarsa and n-step Sarsa (Sutton &
/// Barto, 2nd ed., §10.1–10.2), Sarsa(λ) and true online Sarsa(λ) (§12.7–12.8), and
/// Q-learning with linear features (§6.5 with the semi-gradient update of §10.1).
///
/// Each action has its own weight block, w = (w₀, …, w_{|A|−1}), so x(s, a) is x(s) placed in
/// block a — the book's "stacked" features (§10.1), equivalent to hashing the action into the
/// tile coder as its mountain-car example does when the table has no collisions. The step size
/// of component i is α·βᵢ with βᵢ the feature map's `step_scale` (1/n for n tilings: `alpha`
/// is the book's α = 0.5 for its "α = 0.5/8"). q₀ (`initial-value`) is a constant offset, not
/// learned: the estimate a state starts from (0 in the book, which is optimistic on mountain
/// car's −1 rewards). With one-hot features over the states of a finite problem every learner
/// here performs exactly the updates of its tabular counterpart, random draws included.

#include <memory>
#include <vector>

#include "mdp/approx/features.hpp"
#include "mdp/learn/schedule.hpp"
#include "mdp/learn/vector_learner.hpp"

namespace mdp {

/// What the linear control learners share: features, weights, ε-greedy behaviour.
class LinearControlLearner : public VectorLearner {
 public:
  std::string algorithm() const override { return name_; }
  void action_values(std::span<const double> s, std::span<double> q) const override;
  int num_actions() const noexcept override { return na_; }
  std::int64_t updates() const noexcept override { return updates_; }
  void end_episode() override { ++episodes_; }

  /// The feature map.
  const FeatureMap& features() const noexcept { return *phi_; }
  /// The weights, block a at [a·d, (a+1)·d).
  const std::vector<double>& weights() const noexcept { return w_; }
  /// The feature dimension d.
  int dimension() const noexcept { return d_; }
  /// The step size α as given (component i uses α·step_scale(i)).
  double alpha() const noexcept { return alpha_; }
  /// Episodes ended so far.
  std::int64_t episodes() const noexcept { return episodes_; }

 protected:
  /// Reads `features`, `alpha`, `epsilon`, `initial-value` from `p` for a task like `env`.
  LinearControlLearner(std::string name, const VectorEnvironment& env, const ParameterSet& p);
  /// x(s) into `out` (the feature map may assign tile indices, hence mutable).
  void featurise(std::span<const double> s, SparseFeatures& out) const { phi_->features(s, out); }
  /// q̂(s, a) from s's features.
  double q(const SparseFeatures& x, int a) const noexcept;
  /// q̂(s, ·) into `q_` (scratch) and returns it.
  std::span<const double> all_q(const SparseFeatures& x) const;
  /// ε-greedy on q̂(s, ·) with the schedule's ε at the current episode (ties at random).
  int behave(const SparseFeatures& x, Rng& rng) const;
  /// w_a ← w_a + α·β·δ·x (one semi-gradient step).
  void step(const SparseFeatures& x, int a, double delta) noexcept;

  std::string name_;                            ///< the interface name
  mutable std::unique_ptr<FeatureMap> phi_;     ///< x(s); mutable: tile coding assigns indices
  int d_ = 0;                                   ///< feature dimension
  int na_ = 0;                                  ///< number of actions
  std::vector<double> w_;                       ///< weights, one block of d per action
  double gamma_ = 1.0;                          ///< the task's discount
  double alpha_ = 0.1;                          ///< step size α as given
  double q0_ = 0.0;                             ///< constant offset of every estimate
  Schedule epsilon_ = Schedule::constant(0.1);  ///< ε by episode
  std::int64_t episodes_ = 0;                   ///< episodes ended
  std::int64_t updates_ = 0;                    ///< weight updates made
  mutable std::vector<double> q_;               ///< scratch of `all_q`
};

/// Episodic semi-gradient Sarsa (`sarsa-linear`, S&B §10.1, eq. 10.1):
/// w ← w + α[R + γq̂(S', A', w) − q̂(S, A, w)]∇q̂(S, A, w), A' the ε-greedy action in S'.
class LinearSarsa final : public LinearControlLearner {
 public:
  /// A learner for `env` with settings `p`.
  LinearSarsa(const VectorEnvironment& env, const ParameterSet& p);
  void start_episode(std::span<const double> s0) override;
  int act(Rng& rng) override;
  void observe(const VectorTransition& t, Rng& rng) override;

 private:
  SparseFeatures x_, next_;
  int pending_ = -1;
};

/// Q-learning with linear features (`q-learning-linear`): the semi-gradient step of §10.1 with
/// the target R + γ max_a q̂(S', a, w) of eq. 6.8. Off-policy; with function approximation it
/// may diverge (§11.2, the deadly triad) — it does not on the tasks here.
class LinearQLearning final : public LinearControlLearner {
 public:
  /// A learner for `env` with settings `p`.
  LinearQLearning(const VectorEnvironment& env, const ParameterSet& p);
  void start_episode(std::span<const double> s0) override;
  int act(Rng& rng) override;
  void observe(const VectorTransition& t, Rng& rng) override;

 private:
  SparseFeatures x_, next_;
};

/// Episodic semi-gradient n-step Sarsa (`sarsa-n-linear`, S&B §10.2, eq. 10.4): the
/// update of (S_τ, A_τ) with G_{τ:τ+n} = Σ γ^{i−τ−1}R_i + γⁿq̂(S_{τ+n}, A_{τ+n}) once τ+n
/// steps are known; the tail after the episode ends. A truncated episode bootstraps its tail
/// from q̂(S_T, A_T).
class LinearNStepSarsa final : public LinearControlLearner {
 public:
  /// A learner for `env` with settings `p` (reads `n`).
  LinearNStepSarsa(const VectorEnvironment& env, const ParameterSet& p);
  void start_episode(std::span<const double> s0) override;
  int act(Rng& rng) override;
  void observe(const VectorTransition& t, Rng& rng) override;
  void end_episode() override;

 private:
  void update_at(std::int64_t tau);
  int n_;
  std::vector<SparseFeatures> x_;  // ring of n+1 feature vectors
  std::vector<int> a_;
  std::vector<double> r_;
  std::int64_t t_ = 0, end_ = 0;
  bool bootstrap_at_end_ = false, ended_ = false;
};

/// Sarsa(λ) with binary features (`sarsa-lambda-linear`, S&B §12.7 box): accumulating
/// (z ← z + ∇q̂) or replacing (zᵢ ← 1 on active features) traces over every weight, decayed by
/// γλ each step; w ← w + αδz.
class LinearSarsaLambda final : public LinearControlLearner {
 public:
  /// A learner for `env` with settings `p` (reads `lambda`, `trace`).
  LinearSarsaLambda(const VectorEnvironment& env, const ParameterSet& p);
  void start_episode(std::span<const double> s0) override;
  int act(Rng& rng) override;
  void observe(const VectorTransition& t, Rng& rng) override;

 private:
  double lambda_;
  bool replacing_;
  std::vector<double> z_;
  std::vector<int> live_;      // indices with a nonzero trace
  std::vector<char> is_live_;  // membership of live_
  SparseFeatures x_, next_;
  int pending_ = -1;
};

/// True online Sarsa(λ) (`true-online-sarsa`, S&B §12.8 box; van Seijen et al. 2016) with a
/// dutch trace z ← γλz + (1 − αγλ z·x)x and w ← w + α(δ + Q − Q_old)z − α(Q − Q_old)x. It uses
/// one step size, α·β₀ (β₀ the feature map's scale of component 0: 1/n for n tilings).
class TrueOnlineSarsa final : public LinearControlLearner {
 public:
  /// A learner for `env` with settings `p` (reads `lambda`).
  TrueOnlineSarsa(const VectorEnvironment& env, const ParameterSet& p);
  void start_episode(std::span<const double> s0) override;
  int act(Rng& rng) override;
  void observe(const VectorTransition& t, Rng& rng) override;

 private:
  double lambda_;
  std::vector<double> z_;
  SparseFeatures x_, next_;
  double q_old_ = 0.0;
  int pending_ = -1;
};

/// The catalogue entries of the linear control learners.
const std::vector<VectorAlgorithmInfo>& linear_control_algorithms();

}  // namespace mdp
