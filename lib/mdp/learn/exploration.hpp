#pragma once
/// @file
/// Action selection from a row of action values: greedy (with the tie-breaking rule every
/// learner uses), ε-greedy and softmax (Boltzmann) exploration, and their probabilities.

#include <cstdint>
#include <span>
#include <string>

#include "mdp/learn/schedule.hpp"
#include "mdp/util/random.hpp"

namespace mdp {

/// max_a q(a) (q(0) when it is NaN; a later NaN is passed over).
inline double max_value(std::span<const double> q) noexcept {
  double best = q[0];
  for (std::size_t a = 1; a < q.size(); ++a) best = q[a] > best ? q[a] : best;
  return best;
}

/// **Tie-breaking.** A learner's behaviour breaks ties between equal greedy values uniformly at
/// random with the run's generator (one `below(m)` draw when m > 1 actions tie, none
/// otherwise): breaking them by index would bias early exploration towards the first action.
/// Ties are exact equality. The greedy policy a learner *reports* (`Learner::greedy_actions`)
/// takes the first maximising action, so reports are deterministic functions of the values.
inline int greedy_action(std::span<const double> q, Rng& rng) noexcept {
  // The maximum first, then its first index and its ties in one backward pass of selects: no
  // branch depends on the values. A running argmax branches on every comparison, and on
  // learned values those branches are coin flips (a mispredicted one costs ~15 cycles: it was
  // the largest part of a Q-learning step on a cache-resident model). The same action and the
  // same draws as the running argmax: the elements equal to the final maximum are exactly the
  // ties it counts, and when q(0) is NaN (nothing equals it) action 0 is taken, as it was.
  const int n = static_cast<int>(q.size());
  const double best = max_value(q);
  int first = 0, ties = 0;
  for (int a = n - 1; a >= 0; --a) {
    const bool tie = q[a] == best;
    first = tie ? a : first;
    ties += tie;
  }
  if (ties <= 1) return first;
  // The r-th of the tied actions, r uniform.
  auto r = static_cast<int>(rng.below(static_cast<std::uint64_t>(ties)));
  for (int a = first;; ++a)
    if (q[a] == best && r-- == 0) return a;
}

/// The first maximising action (deterministic; used for reporting and where S&B's pseudocode
/// asks for "ties broken consistently", §5.7).
inline int first_greedy_action(std::span<const double> q) noexcept {
  int best = 0;
  for (int a = 1; a < static_cast<int>(q.size()); ++a)
    if (q[a] > q[best]) best = a;
  return best;
}

/// What k in ε_k (or τ_k) counts.
enum class ScheduleClock { episodes, steps };

/// An exploration rule: ε-greedy with a schedule for ε, or softmax with a schedule for the
/// temperature τ. A small value type: `describe()` prints exactly what was used.
///
/// - ε-greedy: with probability ε a uniformly random action (greedy included), otherwise a
///   greedy one (S&B §2.2). One uniform draw decides both whether to explore and which action:
///   u < ε explores with action ⌊(u/ε)·|A|⌋, which is uniform given u < ε.
/// - softmax: π(a) ∝ exp(q(a)/τ) (S&B §2.8 / §13.1), one uniform draw.
class Exploration {
 public:
  /// Which rule.
  enum class Kind { epsilon_greedy, softmax };

  /// ε-greedy with ε from `epsilon` (values must stay in [0, 1]).
  static Exploration epsilon_greedy(Schedule epsilon,
                                    ScheduleClock clock = ScheduleClock::episodes);
  /// Softmax with temperature from `temperature` (values must stay positive).
  static Exploration softmax(Schedule temperature, ScheduleClock clock = ScheduleClock::episodes);
  /// Always greedy (ε = 0).
  static Exploration greedy() { return epsilon_greedy(Schedule::constant(0.0)); }

  /// The rule.
  Kind kind() const noexcept { return kind_; }
  /// The schedule of ε or τ.
  const Schedule& schedule() const noexcept { return schedule_; }
  /// What the schedule's counter counts.
  ScheduleClock clock() const noexcept { return clock_; }
  /// Sets what the counter counts.
  void set_clock(ScheduleClock c) noexcept { clock_ = c; }
  /// ε or τ after `episodes` episodes and `steps` steps.
  double parameter(std::int64_t episodes, std::int64_t steps) const noexcept {
    return schedule_(clock_ == ScheduleClock::episodes ? episodes : steps);
  }
  /// E.g. `ε-greedy, ε = 0.1`, `softmax, τ = 0.5`.
  std::string describe() const;

  /// Chooses an action from values `q` with parameter `x` (ε or τ). Requires q non-empty.
  int select(std::span<const double> q, double x, Rng& rng) const noexcept {
    return kind_ == Kind::epsilon_greedy ? select_epsilon_greedy(q, x, rng)
                                         : select_softmax(q, x, rng);
  }
  /// The probability that `select` returns `a` (ties share the greedy mass equally, matching
  /// the random tie-breaking).
  double probability(std::span<const double> q, double x, int a) const noexcept;
  /// Σ_a π(a)·q(a) under this rule (the Expected SARSA target, S&B eq. 6.9).
  double expected_value(std::span<const double> q, double x) const noexcept;

  /// ε-greedy selection (see the class notes).
  static int select_epsilon_greedy(std::span<const double> q, double epsilon, Rng& rng) noexcept {
    const double u = rng.uniform();
    if (u < epsilon) {
      const int n = static_cast<int>(q.size());
      const int a = static_cast<int>(u / epsilon * n);
      return a < n ? a : n - 1;
    }
    return greedy_action(q, rng);
  }
  /// Softmax selection with temperature τ > 0.
  static int select_softmax(std::span<const double> q, double tau, Rng& rng) noexcept;

 private:
  Exploration(Kind k, Schedule s, ScheduleClock c) : kind_(k), schedule_(s), clock_(c) {}
  Kind kind_;
  Schedule schedule_;
  ScheduleClock clock_;
};

}  // namespace mdp
