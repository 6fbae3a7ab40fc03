#pragma once
/// @file
/// The interface every learner sees: an episodic or continuing task with discrete
/// observations and a finite action set per observation.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/model/types.hpp"
#include "mdp/util/random.hpp"

namespace mdp {

class Mdp;

/// What one call of `Environment::step` returns.
///
/// `terminated` and `truncated` are different events (as in Gymnasium): termination is part of
/// the task (the successor is a terminal state whose value is 0, so a learner must not
/// bootstrap from it); truncation only ends the episode early (a step limit), so `next` is an
/// ordinary state and a TD learner still bootstraps from its value.
///
/// The fields are ordered so that the struct is 16 bytes and comes back in two registers.
struct StepResult {
  StateIndex next = 0;      ///< the observation after the step
  bool terminated = false;  ///< `next` is terminal: the episode is over and V(next) = 0
  bool truncated = false;   ///< the episode was cut short (step limit); `next` is not terminal
  double reward = 0.0;      ///< the reward R_{t+1}, in maximisation form
};

/// Asks the memory for the cache line holding `p`, as a hint (nothing is read): for the
/// prefetch hints of `Environment` and `Learner`. The empty volatile asm after
/// `__builtin_prefetch` marks the hint as having an effect: GCC 12 otherwise deems a function
/// made only of prefetches pure and deletes calls to it (seen on `MdpSampler::prefetch`, which
/// compiled to a bare `ret` at its call sites).
inline void prefetch_line(const void* p) noexcept {
  __builtin_prefetch(p);
  asm volatile("" : : "r"(p));
}

/// A task a learner interacts with, one step at a time.
///
/// **Observations** are discrete, `0 .. num_states()-1`. For a finite MDP the observation is
/// the state itself; a simulator with a hidden continuous state (the pendulum) reports the
/// index of the cell its state lies in. An observation with no actions is terminal.
///
/// **Actions** are named by position: in observation `s` the learner picks `a` in
/// `0 .. actions(s).size()-1`, and `actions(s)[a]` is the index of that action's name in
/// `action_names()`. The learner's tables therefore have one entry per (observation,
/// position), in the order given by `actions` — for an `MdpEnvironment` exactly the rows of the
/// model, so a learned Q lines up with the exact one.
///
/// **The contract** (what every implementation must honour and every learner may assume):
/// - An environment is stateful: `reset` starts an episode and returns its first observation;
///   `step(a)` applies action position `a` to the current (hidden) state. Calling `step` before
///   `reset`, after a step that terminated or truncated, or with `a` out of range is undefined.
/// - Every random choice is drawn from the `Rng` passed in, so a run is reproducible from its
///   seed; an environment holds no generator of its own.
/// - `terminated` is set exactly when `next` is terminal (has no actions). `truncated` is set
///   when the episode hits `max_episode_steps()` without terminating; never both.
/// - The environment is used by one thread at a time. Independent runs use `clone()`, which
///   shares any immutable data (alias tables, a model) and copies only the per-run state.
class Environment {
 public:
  virtual ~Environment() = default;

  /// Number of observations.
  virtual StateIndex num_states() const noexcept = 0;
  /// The action-name indices available in observation `s`, in position order (empty when `s` is
  /// terminal).
  virtual std::span<const ActionIndex> actions(StateIndex s) const noexcept = 0;
  /// True when observation `s` has no actions.
  bool is_terminal(StateIndex s) const noexcept { return actions(s).empty(); }
  /// Names of the observations.
  virtual const std::vector<std::string>& state_names() const noexcept = 0;
  /// Names of the actions (the global list that `actions` indexes into).
  virtual const std::vector<std::string>& action_names() const noexcept = 0;
  /// The task's discount γ ∈ (0, 1] (learners use it unless told otherwise).
  virtual double discount() const noexcept = 0;
  /// A short description of the task (a problem name, a model file).
  virtual std::string name() const = 0;

  /// Starts an episode; returns the first observation (never terminal).
  virtual StateIndex reset(Rng& rng) = 0;
  /// Applies action position `action` in the current observation.
  virtual StepResult step(int action, Rng& rng) = 0;
  /// The current observation.
  virtual StateIndex observation() const noexcept = 0;

  /// The episode step limit: `step` truncates the episode after this many steps
  /// (0 = no limit).
  virtual std::int64_t max_episode_steps() const noexcept = 0;
  /// Sets the episode step limit (0 = no limit).
  virtual void set_max_episode_steps(std::int64_t limit) = 0;

  /// Whether `reset_to` is supported (exploring starts need it).
  virtual bool supports_reset_to() const noexcept { return false; }
  /// Starts an episode in observation `s` (for Monte Carlo with exploring starts, S&B §5.3).
  /// The default throws `InvalidArgument`.
  virtual StateIndex reset_to(StateIndex s, Rng& rng);

  /// The exact model behind the environment, when there is one (used for references and
  /// diagnostics only: learners never read it).
  virtual const Mdp* model() const noexcept { return nullptr; }

  /// An independent copy for another run: same task, shared immutable data, fresh state.
  virtual std::unique_ptr<Environment> clone() const = 0;

  /// A hint for runners that interleave several runs on one thread (`run_experiment` with
  /// `ExperimentOptions::interleave` > 1): start fetching the memory that `step(action, rng)`
  /// will read, `rng` being the generator `step` will then be given. It changes nothing — not
  /// the environment, not the generator — so calling it or not never alters a result. The
  /// default does nothing; a table-driven environment whose tables exceed the caches overrides
  /// it, so that the misses of several runs overlap instead of queueing one after another.
  virtual void prefetch_step(int action, const Rng& rng) const noexcept {
    (void)action;
    (void)rng;
  }
  /// The slot offsets `ActionLayout` uses (size num_states()+1: the running sum of the action
  /// counts), when the environment keeps them precomputed and shared by its clones — so that
  /// the learners of many runs read one array, not a copy each; null (the default) lets each
  /// layout compute its own.
  virtual std::shared_ptr<const std::vector<std::int64_t>> action_offsets() const {
    return nullptr;
  }

  /// A hint of the same kind: observation `s` is about to be the current one, so start
  /// fetching what choosing and taking a step from it will read first. The default does
  /// nothing.
  virtual void prefetch_state(StateIndex s) const noexcept { (void)s; }
};

/// The layout of a learner's tabular action values: one slot per (observation, position),
/// observation `s` owning slots `begin(s) .. end(s)`.
class ActionLayout {
 public:
  /// The layout of `env`'s action sets.
  explicit ActionLayout(const Environment& env);

  /// Number of observations.
  StateIndex num_states() const noexcept { return static_cast<StateIndex>(size_) - 1; }
  /// Total number of slots.
  std::int64_t num_slots() const noexcept { return offsets_[size_ - 1]; }
  /// First slot of observation `s`.
  std::int64_t begin(StateIndex s) const noexcept { return stride_ ? s * stride_ : offsets_[s]; }
  /// One past the last slot of observation `s`.
  std::int64_t end(StateIndex s) const noexcept {
    return stride_ ? (s + 1) * stride_ : offsets_[s + 1];
  }
  /// Number of actions of observation `s`.
  int size(StateIndex s) const noexcept {
    return static_cast<int>(stride_ ? stride_ : offsets_[s + 1] - offsets_[s]);
  }
  /// The observation a slot belongs to (binary search).
  StateIndex state_of(std::int64_t slot) const noexcept;
  /// Slot offsets, size num_states()+1.
  std::span<const std::int64_t> offsets() const noexcept { return {offsets_, size_}; }

 private:
  // The offsets, shared with the environment (and the other layouts of its clones) when it
  // provides them; `offsets_` and `size_` cache the vector's data for the lookups.
  std::shared_ptr<const std::vector<std::int64_t>> shared_;
  const std::int64_t* offsets_ = nullptr;
  std::size_t size_ = 0;
  // The number of actions when every observation has the same (offsets_[s] = s·stride_), so
  // that a lookup is computed rather than loaded (one dependent load fewer per learner step on
  // a large table); 0 otherwise.
  std::int64_t stride_ = 0;
};

}  // namespace mdp
