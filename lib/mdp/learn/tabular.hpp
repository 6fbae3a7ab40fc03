#pragma once
/// @file
/// The two tabular bases of the learners: a state-value table with the policy being evaluated
/// (prediction), and an action-value table with an exploration rule (control).

#include <cmath>
#include <vector>

#include "mdp/learn/learner.hpp"
#include "mdp/util/huge_pages.hpp"

namespace mdp {

/// Base of the prediction learners: V(s) for the fixed policy π of `LearnerConfig::policy`.
class PredictionLearner : public Learner {
 public:
  std::vector<double> state_values() const override { return v_; }
  /// The current estimate V(s).
  double value(StateIndex s) const noexcept { return v_[s]; }

 protected:
  /// Checks that the policy is a distribution over each non-terminal state's actions.
  PredictionLearner(const Environment& env, LearnerConfig config, const AlgorithmInfo& info);

  /// An action position drawn from π(·|s): one uniform draw, none when π(·|s) is deterministic.
  int sample_policy(StateIndex s, Rng& rng) const noexcept {
    const int d = deterministic_[s];
    if (d >= 0) return d;
    const std::int64_t b = layout_.begin(s), e = layout_.end(s);
    const double u = rng.uniform();
    for (std::int64_t k = b; k < e - 1; ++k)
      if (u < cumulative_[k]) return static_cast<int>(k - b);
    return static_cast<int>(e - 1 - b);
  }
  /// Counts an update of V(s) and returns its step size α(n(s)).
  double step_size(StateIndex s) noexcept {
    if (!config_.alpha.needs_counts()) return config_.alpha.parameter();
    return alpha_[s] = config_.alpha(++visits_[s]);
  }
  /// The step size of V(s)'s latest counted update (for trace methods, which apply each
  /// entry's own α; requires the entry to have been counted once).
  double current_step_size(StateIndex s) const noexcept {
    return config_.alpha.needs_counts() ? alpha_[s] : config_.alpha.parameter();
  }
  /// V(s') for a bootstrap: 0 when the step terminated.
  double bootstrap(StateIndex next, bool terminated) const noexcept {
    return terminated ? 0.0 : v_[next];
  }

  std::vector<double> v_;             ///< V per state (terminal states stay 0)
  std::vector<std::int64_t> visits_;  ///< updates of each V(s), for count-based step sizes
  std::vector<double> alpha_;         ///< α(visits_(s)), cached (count-based step sizes)

 private:
  std::vector<double> cumulative_;  // Σ_{b ≤ a} π(b|s) per slot
  std::vector<int> deterministic_;  // the action when π(·|s) is deterministic, else -1
};

/// Base of the control learners: Q(s,a) per slot, with the exploration rule of the config.
class ControlLearner : public Learner {
 public:
  std::vector<double> state_values() const override;
  std::vector<double> action_values() const override { return {q_.begin(), q_.end()}; }
  /// Prefetches Q(s, ·) (see `Learner::prefetch`).
  void prefetch(StateIndex s) const noexcept override {
    if (s >= 0 && s < layout_.num_states()) prefetch_line(q_.data() + layout_.begin(s));
  }

 protected:
  /// Sets every non-terminal Q to the initial value.
  ControlLearner(const Environment& env, LearnerConfig config, const AlgorithmInfo& info);

  /// The action values of state s.
  std::span<double> q(StateIndex s) noexcept {
    return {q_.data() + layout_.begin(s), static_cast<std::size_t>(layout_.size(s))};
  }
  /// The action values of state s (read-only).
  std::span<const double> q(StateIndex s) const noexcept {
    return {q_.data() + layout_.begin(s), static_cast<std::size_t>(layout_.size(s))};
  }
  /// The slot of (s, a).
  std::int64_t slot(StateIndex s, int a) const noexcept { return layout_.begin(s) + a; }
  /// The exploration parameter (ε or τ) at step t of the current episode.
  double exploration_parameter(std::int64_t t) const noexcept {
    return config_.exploration.parameter(episodes(), steps() + t);
  }
  /// An action from the behaviour policy (the configured exploration on Q(s,·)).
  int behave(StateIndex s, std::int64_t t, Rng& rng) const noexcept {
    return config_.exploration.select(q(s), exploration_parameter(t), rng);
  }
  /// Counts an update of slot k and returns its step size α(n(s,a)).
  double step_size(std::int64_t k) noexcept {
    if (!config_.alpha.needs_counts()) return config_.alpha.parameter();
    return alpha_[k] = config_.alpha(++updates_[k]);
  }
  /// The step size of slot k's latest counted update (see `PredictionLearner`).
  double current_step_size(std::int64_t k) const noexcept {
    return config_.alpha.needs_counts() ? alpha_[k] : config_.alpha.parameter();
  }
  /// max_a Q(s', a), 0 when the step terminated.
  double max_bootstrap(StateIndex next, bool terminated) const noexcept {
    return terminated ? 0.0 : max_value(q(next));
  }
  /// Emits an update record for slot (s, a) (when an observer is set).
  void report(std::int64_t t, StateIndex s, int a, double target, double alpha, double before,
              bool planning = false) const {
    if (observed())
      notify({episodes(), t, s, a, target, target - before, alpha, before,
              q_[static_cast<std::size_t>(slot(s, a))], planning});
  }

  /// Q per slot, on huge pages when large: a step reads one row at random (see
  /// `HugePageAllocator`).
  HugePageVector<double> q_;
  /// Updates of each Q(s,a), for count-based step sizes. Empty when the step size is constant
  /// (no learner reads it then; `count_updates()` allocates it for one that always counts).
  std::vector<std::int64_t> updates_;
  /// α(updates_(k)), cached (count-based step sizes; empty when α is constant).
  std::vector<double> alpha_;
  /// Allocates `updates_` (zeros) for a learner that counts whatever its step size.
  void count_updates() { updates_.assign(q_.size(), 0); }
};

/// A sparse eligibility trace over table entries: only non-zero entries are stored in the
/// active list, so a step costs O(active entries) rather than O(table). Entries whose trace
/// falls below the cutoff are dropped (see `LearnerConfig::trace_cutoff`).
class EligibilityTrace {
 public:
  /// A trace over `size` entries.
  EligibilityTrace(std::size_t size, double cutoff)
      : z_(size, 0.0), member_(size, 0), cutoff_(cutoff) {}
  /// z(i) ← z(i) + x (accumulating).
  void add(std::int64_t i, double x) {
    touch(i);
    z_[i] += x;
  }
  /// z(i) ← x (replacing).
  void set(std::int64_t i, double x) {
    touch(i);
    z_[i] = x;
  }
  /// z(i).
  double operator[](std::int64_t i) const noexcept { return z_[i]; }
  /// z ← f·z, dropping entries that fall below the cutoff.
  void decay(double f) {
    for (std::size_t j = 0; j < active_.size();) {
      const std::int64_t i = active_[j];
      z_[i] *= f;
      if (std::abs(z_[i]) < cutoff_) {
        z_[i] = 0.0;
        member_[i] = 0;
        active_[j] = active_.back();
        active_.pop_back();
      } else {
        ++j;
      }
    }
  }
  /// z ← 0.
  void clear() {
    for (std::int64_t i : active_) z_[i] = 0.0, member_[i] = 0;
    active_.clear();
  }
  /// Calls f(i, z(i)) for every active entry.
  template <class F>
  void for_each(F&& f) const {
    for (std::int64_t i : active_) f(i, z_[i]);
  }
  /// Number of active entries.
  std::size_t active() const noexcept { return active_.size(); }

 private:
  void touch(std::int64_t i) {
    if (!member_[i]) member_[i] = 1, active_.push_back(i);
  }
  std::vector<double> z_;
  std::vector<char> member_;
  std::vector<std::int64_t> active_;
  double cutoff_;
};

}  // namespace mdp
