#pragma once
/// @file
/// Learning a tabular model from observed transitions: the maximum-likelihood ("certainty
/// equivalence") estimate P̂(s'|s,a) = n(s,a,s')/n(s,a), R̂(s,a,s') = the mean reward observed
/// on that transition, with a stated rule for the pairs that were never observed.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mdp/model/mdp.hpp"

namespace mdp {

/// The states and actions of the model to be learned: who may do what, before any data.
///
/// Actions are named by *position* as an `Environment` names them: in state `s` the action
/// at position `i` is `action_names[actions[s][i]]`. The learned `Mdp` lists the rows of each
/// state in that order, so a row's position within its state is the action's position.
struct ModelSpace {
  std::vector<std::string> state_names;   ///< one name per state
  std::vector<std::string> action_names;  ///< the global list of action names
  /// The action-name indices of each state, in position order; empty for a terminal state
  /// (which gets no rows: its value is 0).
  std::vector<std::vector<ActionIndex>> actions;
  double discount = 0.99;     ///< γ of the learned model
  std::vector<double> start;  ///< an optional start distribution (empty: none)
  std::string name;           ///< a short description of the model's origin

  /// A space where every one of `num_states` states (named by `state_names`) offers every
  /// action, except the states listed in `terminal`.
  static ModelSpace uniform(std::vector<std::string> state_names,
                            std::vector<std::string> action_names,
                            const std::vector<StateIndex>& terminal = {});
};

/// One observed transition (s, a, r, s'), the action given by its position in `s`.
struct ObservedTransition {
  StateIndex state = 0;  ///< s
  int action = 0;        ///< the position of a in s's action list
  double reward = 0.0;   ///< r, in maximisation form
  StateIndex next = 0;   ///< s'
};

/// What the learned model says about a state–action pair that has no data.
///
/// The maximum-likelihood estimate is undefined there, and the choice matters: a planner
/// exploits whatever the model promises, so an *optimistic* default (R-max style: the best
/// reward forever) sends the greedy policy into unexplored pairs — good for exploration, bad
/// for a model that will not be refined — while a *pessimistic* default keeps it on known
/// ground (notes §4: with little data, unknown → failure balances, unknown → self-loop does not).
struct UnvisitedPolicy {
  /// Which way to err.
  enum class Kind {
    pessimistic,  ///< the worst: reward `reward` (default: the smallest reward observed)
    optimistic    ///< the best: reward `reward` (default: the largest reward observed)
  };
  Kind kind = Kind::pessimistic;  ///< which way to err
  /// Where the unvisited pair leads with probability 1: a given state (e.g. an absorbing
  /// failure state), or, when absent, the pair's own state (a self-loop, so that with the
  /// default reward its value is r_min/(1−γ) — the worst any policy could do given the
  /// rewards seen — or r_max/(1−γ)).
  std::optional<StateIndex> target;
  /// The reward of that transition; when absent, the smallest (pessimistic) or largest
  /// (optimistic) reward in the data, or 0 when there is no data at all.
  std::optional<double> reward;

  /// Pessimistic self-loop with the smallest observed reward (the default).
  static UnvisitedPolicy pessimistic() { return {}; }
  /// Pessimistic: go to `target` (say, a failure state) with reward `reward`.
  static UnvisitedPolicy to_state(StateIndex target, double reward) {
    return {Kind::pessimistic, target, reward};
  }
  /// Optimistic self-loop with reward `reward` (default: the largest observed reward).
  static UnvisitedPolicy optimistic(std::optional<double> reward = std::nullopt) {
    return {Kind::optimistic, std::nullopt, reward};
  }
  /// E.g. `unvisited (s,a) -> FAIL with reward -100 (pessimistic)`.
  std::string describe(const ModelSpace& space) const;
};

/// A learned model and how much data backs each of its rows.
struct LearnedModel {
  Mdp mdp;  ///< the estimate, with rows in the space's position order
  /// Samples behind each row of `mdp` (0 for rows filled by the unvisited policy).
  std::vector<std::int64_t> row_samples;
  std::int64_t transitions = 0;     ///< total transitions observed
  std::int64_t unvisited_rows = 0;  ///< rows with no data
  double unvisited_reward = 0.0;    ///< the reward given to those rows
  /// Smallest number of samples behind a visited row (0 if none is visited).
  std::int64_t min_row_samples = 0;
  /// Largest number of samples behind a row.
  std::int64_t max_row_samples = 0;
};

/// Accumulates transitions and turns them into an `Mdp` by maximum likelihood.
///
/// For each pair (s, a) with n(s,a) > 0 observations:
///   P̂(s'|s,a) = n(s,a,s') / n(s,a),   R̂(s,a,s') = (1/n(s,a,s')) Σ r over those observations,
/// so the model's expected reward r̂(s,a) = Σ_s' P̂ R̂ is the plain mean of the rewards seen
/// after (s, a). This is the estimate of the certainty-equivalence approach (Kumar & Varaiya
/// 1986; S&B §8.1–8.2 "model learning"; the model of Dyna, §8.2, with counts instead of the
/// last-seen outcome). Pairs with no data follow `UnvisitedPolicy`.
///
/// Observing costs O(number of distinct successors of the pair). The learner is not
/// thread-safe; parallel samplers collect per-block data and feed it in a fixed order (see
/// `sample_uniform_in_cells`), so results never depend on the thread count.
class ModelLearner {
 public:
  /// A learner for `space`. Throws `InvalidArgument` if the space is inconsistent (sizes,
  /// action indices out of range, an action listed twice in a state, γ outside (0, 1]).
  explicit ModelLearner(ModelSpace space);

  /// The space the model lives in.
  const ModelSpace& space() const noexcept { return space_; }
  /// Number of states.
  StateIndex num_states() const noexcept {
    return static_cast<StateIndex>(space_.state_names.size());
  }
  /// Number of actions of state `s`.
  int num_actions(StateIndex s) const noexcept {
    return static_cast<int>(space_.actions[s].size());
  }

  /// Records one transition. Throws `InvalidArgument` for an index out of range, an action
  /// from a terminal state, or a non-finite reward.
  void observe(StateIndex s, int action, double reward, StateIndex next);
  /// Records one transition.
  void observe(const ObservedTransition& t) { observe(t.state, t.action, t.reward, t.next); }
  /// Records every transition of `ts`, in order.
  void observe(std::span<const ObservedTransition> ts) {
    for (const auto& t : ts) observe(t);
  }
  /// Records an episode: `states` has one more entry than `actions` and `rewards`; transition t
  /// is (states[t], actions[t], rewards[t], states[t+1]).
  void observe_episode(std::span<const StateIndex> states, std::span<const int> actions,
                       std::span<const double> rewards);

  /// n(s, a): how often the pair was observed.
  std::int64_t count(StateIndex s, int action) const;
  /// n(s, a, s').
  std::int64_t count(StateIndex s, int action, StateIndex next) const;
  /// Total transitions observed.
  std::int64_t transitions() const noexcept { return transitions_; }
  /// Number of (s, a) pairs (non-terminal) with no data.
  std::int64_t unvisited_pairs() const noexcept;

  /// The maximum-likelihood model, with `unvisited` for pairs without data. Throws
  /// `InvalidArgument` if the unvisited policy's target is out of range.
  LearnedModel build(const UnvisitedPolicy& unvisited = UnvisitedPolicy::pessimistic()) const;

 private:
  struct Successor {
    StateIndex next;
    std::int64_t count;
    double reward_sum;
  };
  std::size_t pair_index(StateIndex s, int action) const;
  ModelSpace space_;
  std::vector<std::size_t> pair_begin_;             // first pair of each state, size S+1
  std::vector<std::vector<Successor>> successors_;  // per pair, in order of first observation
  std::vector<std::int64_t> pair_count_;
  std::int64_t transitions_ = 0;
  double min_reward_ = 0.0, max_reward_ = 0.0;
};

}  // namespace mdp
