#pragma once
/// @file
/// The interface of a task with a continuous (vector) observation and a finite action set:
/// what the approximate learners see (features of the observation, a network's input). A
/// discretiser adapter turns one into the tabular `Environment`.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/util/random.hpp"

namespace mdp {

/// What one call of `VectorEnvironment::step` returns; the new observation is read with
/// `observation()`. `terminated` and `truncated` mean what they mean in `StepResult`
/// (termination: the successor is terminal and has value 0; truncation: a step limit cut the
/// episode short and the successor is an ordinary state to bootstrap from). Never both.
struct VectorStepResult {
  double reward = 0.0;      ///< the reward R_{t+1}, in maximisation form
  bool terminated = false;  ///< the episode ended in a terminal state
  bool truncated = false;   ///< the episode hit `max_episode_steps()` without terminating
};

/// What it means for a task's episode to end by termination, for the reports' success rate.
enum class TerminationMeaning {
  goal,     ///< the task is to reach a terminal state (mountain car's flag): success = terminated
  failure,  ///< termination is a failure and the task is to last (cart-pole's pole down, the
            ///< pendulum's balance lost): success = lasted until the step limit
  neutral,  ///< neither, or not known (a tabular model behind a vector adapter): no success rate
};

/// The name of `t` in reports and bindings: "goal", "failure" or "neutral".
constexpr const char* to_string(TerminationMeaning t) noexcept {
  switch (t) {
    case TerminationMeaning::goal:
      return "goal";
    case TerminationMeaning::failure:
      return "failure";
    case TerminationMeaning::neutral:
      break;
  }
  return "neutral";
}

/// A task with observations in ℝⁿ (n = `observation_size()`) and the same actions
/// `0 .. num_actions()-1` in every non-terminal observation (Gymnasium's `Box` observation
/// space and `Discrete` action space).
///
/// **The contract** (as for `Environment`): the environment is stateful; `reset` starts an
/// episode; `step(a)` applies action `a` to the hidden state; every random choice is drawn
/// from the `Rng` passed in; one thread at a time; `clone()` makes an independent copy for
/// another run. The spans returned by `reset` and `observation` stay valid until the next
/// call of `reset` or `step`.
class VectorEnvironment {
 public:
  virtual ~VectorEnvironment() = default;

  /// Length n of the observation vector.
  virtual int observation_size() const noexcept = 0;
  /// Componentwise lower bounds of the observation (−∞ where unbounded), size n.
  virtual std::span<const double> observation_low() const noexcept = 0;
  /// Componentwise upper bounds of the observation (+∞ where unbounded), size n.
  virtual std::span<const double> observation_high() const noexcept = 0;
  /// Lower corner of a finite box holding nearly every observation the task produces, for
  /// scaling features (tile widths, a network's input normalisation) where the bounds are
  /// infinite; defaults to `observation_low()`. Values outside it still occur and are valid.
  virtual std::span<const double> scale_low() const noexcept { return observation_low(); }
  /// Upper corner of that box; defaults to `observation_high()`.
  virtual std::span<const double> scale_high() const noexcept { return observation_high(); }
  /// Names of the observation's components (for reports), size n.
  virtual const std::vector<std::string>& observation_names() const noexcept = 0;
  /// Number of actions.
  virtual int num_actions() const noexcept = 0;
  /// Names of the actions, size `num_actions()`.
  virtual const std::vector<std::string>& action_names() const noexcept = 0;
  /// The task's discount γ ∈ (0, 1].
  virtual double discount() const noexcept = 0;
  /// A short description of the task.
  virtual std::string name() const = 0;

  /// Starts an episode; returns its first observation.
  virtual std::span<const double> reset(Rng& rng) = 0;
  /// Applies action `action` ∈ [0, num_actions()).
  virtual VectorStepResult step(int action, Rng& rng) = 0;
  /// The current observation.
  virtual std::span<const double> observation() const noexcept = 0;

  /// The episode step limit (0 = no limit).
  virtual std::int64_t max_episode_steps() const noexcept = 0;
  /// Sets the episode step limit (0 = no limit).
  virtual void set_max_episode_steps(std::int64_t limit) = 0;

  /// What an episode's termination means (`TerminationMeaning`); reports derive a success rate
  /// from it. Defaults to `neutral`.
  virtual TerminationMeaning termination_meaning() const noexcept {
    return TerminationMeaning::neutral;
  }

  /// An independent copy for another run: same task, fresh state.
  virtual std::unique_ptr<VectorEnvironment> clone() const = 0;
};

}  // namespace mdp
