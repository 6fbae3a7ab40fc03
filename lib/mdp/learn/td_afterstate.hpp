#pragma once
/// @file
/// TD(0) on afterstates: the tic-tac-toe learner of Sutton & Barto (2nd ed.) §1.5, which values
/// the positions after the agent's own moves (afterstates, §6.8).

#include <cstdint>
#include <vector>

#include "mdp/learn/learner.hpp"

namespace mdp {

/// `td0-afterstate` (S&B §1.5 and §6.8): one value W(b) per afterstate b, the expected return
/// from b (with rewards 1 for a win and 0 otherwise, the probability of winning). It moves
/// greedily — to the afterstate of highest value, ties broken uniformly — except that with
/// probability ε it makes an exploratory move, uniform over all moves. After each move it
/// backs up the previous afterstate towards the new one:
///
///     W(B_t) ← W(B_t) + α [R_{t+1} + γ W(B_{t+1}) − W(B_t)]
///
/// (with W(B_{t+1}) = 0 when the game is over). The book's learner makes no backup before an
/// exploratory move ("exploratory moves do not result in any learning", Figure 1.1):
/// `learn_from_exploration = false`. Its values then converge to those of optimal play, as
/// Q-learning's do (the target follows the greedy move); learning from every move converges
/// instead to the values of the ε-greedy policy itself (Exercise 1.4). A move counts as
/// exploratory when its afterstate's value is below the best one.
///
/// The environment must be an `AfterstateEnvironment` (the map from each action to its
/// afterstate); the learner sees nothing else about the task. `action_values()` gives W of each
/// action's afterstate, so greedy policies and Q-metrics work as for Q-learners.
class Td0Afterstate final : public Learner {
 public:
  /// A learner on `env`; throws `InvalidArgument` unless `env` is an `AfterstateEnvironment`.
  Td0Afterstate(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

  /// max over the actions of W(afterstate); 0 in terminal states.
  std::vector<double> state_values() const override;
  /// W(afterstate of the slot's action), per slot.
  std::vector<double> action_values() const override;
  /// W per afterstate.
  const std::vector<double>& afterstate_values() const noexcept { return w_; }
  /// Number of updates of each W(b) so far.
  const std::vector<std::int64_t>& afterstate_updates() const noexcept { return updates_; }
  /// Replaces W (a saved table); throws `InvalidArgument` for the wrong size or a non-finite
  /// value.
  void set_afterstate_values(std::vector<double> w);
  /// Number of afterstates.
  std::int64_t num_afterstates() const noexcept { return static_cast<std::int64_t>(w_.size()); }
  /// Whether the last move chosen was exploratory (its afterstate's value below the best).
  bool last_move_exploratory() const noexcept { return exploratory_; }

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  // The ε-greedy move in `s` at step t; sets exploratory_.
  int move(StateIndex s, std::int64_t t, Rng& rng);
  std::int64_t after(StateIndex s, int a) const noexcept {
    return slot_after_[static_cast<std::size_t>(layout_.begin(s) + a)];
  }
  std::vector<std::int64_t> slot_after_;  // afterstate of each slot
  std::vector<double> w_;                 // W per afterstate
  std::vector<std::int64_t> updates_;     // updates per afterstate (count-based α and tests)
  std::vector<double> scratch_;           // W of the current state's moves
  int next_action_ = -1;                  // A_{t+1}, chosen in learn
  bool exploratory_ = false;
};

}  // namespace mdp
