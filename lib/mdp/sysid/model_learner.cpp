#include "mdp/sysid/model_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

std::string real_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace

ModelSpace ModelSpace::uniform(std::vector<std::string> state_names,
                               std::vector<std::string> action_names,
                               const std::vector<StateIndex>& terminal) {
  ModelSpace sp;
  sp.actions.assign(state_names.size(), {});
  std::vector<ActionIndex> all(action_names.size());
  for (std::size_t a = 0; a < all.size(); ++a) all[a] = static_cast<ActionIndex>(a);
  for (auto& acts : sp.actions) acts = all;
  for (StateIndex t : terminal) {
    if (t < 0 || static_cast<std::size_t>(t) >= state_names.size())
      throw InvalidArgument("terminal state index " + std::to_string(t) + " is out of range");
    sp.actions[t].clear();
  }
  sp.state_names = std::move(state_names);
  sp.action_names = std::move(action_names);
  return sp;
}

std::string UnvisitedPolicy::describe(const ModelSpace& space) const {
  const bool pess = kind == Kind::pessimistic;
  std::string where =
      target && *target >= 0 && static_cast<std::size_t>(*target) < space.state_names.size()
          ? "-> " + space.state_names[*target]
          : "-> itself";
  std::string r = reward ? real_text(*reward)
                         : (pess ? "the smallest observed reward" : "the largest observed reward");
  return "unvisited (s,a) " + where + " with reward " + r +
         (pess ? " (pessimistic)" : " (optimistic)");
}

ModelLearner::ModelLearner(ModelSpace space) : space_(std::move(space)) {
  const std::size_t S = space_.state_names.size();
  if (S == 0) throw InvalidArgument("a learned model needs at least one state");
  if (space_.actions.size() != S)
    throw InvalidArgument("the model space lists actions for " +
                          std::to_string(space_.actions.size()) + " states but has " +
                          std::to_string(S) + " state names");
  if (!(space_.discount > 0.0 && space_.discount <= 1.0))
    throw InvalidArgument("the discount of a learned model must be in (0, 1], got " +
                          real_text(space_.discount));
  if (!space_.start.empty() && space_.start.size() != S)
    throw InvalidArgument("the start distribution has " + std::to_string(space_.start.size()) +
                          " entries for " + std::to_string(S) + " states");
  const auto A = static_cast<ActionIndex>(space_.action_names.size());
  pair_begin_.assign(S + 1, 0);
  for (std::size_t s = 0; s < S; ++s) {
    const auto& acts = space_.actions[s];
    for (std::size_t i = 0; i < acts.size(); ++i) {
      if (acts[i] < 0 || acts[i] >= A)
        throw InvalidArgument("state '" + space_.state_names[s] + "': action index " +
                              std::to_string(acts[i]) + " is out of range");
      for (std::size_t j = 0; j < i; ++j)
        if (acts[j] == acts[i])
          throw InvalidArgument("state '" + space_.state_names[s] + "' lists action '" +
                                space_.action_names[acts[i]] + "' twice");
    }
    pair_begin_[s + 1] = pair_begin_[s] + acts.size();
  }
  successors_.assign(pair_begin_.back(), {});
  pair_count_.assign(pair_begin_.back(), 0);
}

std::size_t ModelLearner::pair_index(StateIndex s, int action) const {
  if (s < 0 || s >= num_states())
    throw InvalidArgument("observed state index " + std::to_string(s) + " is out of range (" +
                          std::to_string(num_states()) + " states)");
  if (action < 0 || action >= num_actions(s))
    throw InvalidArgument("state '" + space_.state_names[s] + "' has no action at position " +
                          std::to_string(action) +
                          (num_actions(s) == 0
                               ? " (it is terminal)"
                               : " (it has " + std::to_string(num_actions(s)) + " actions)"));
  return pair_begin_[s] + static_cast<std::size_t>(action);
}

void ModelLearner::observe(StateIndex s, int action, double reward, StateIndex next) {
  const std::size_t k = pair_index(s, action);
  if (next < 0 || next >= num_states())
    throw InvalidArgument("observed successor index " + std::to_string(next) +
                          " is out of range (" + std::to_string(num_states()) + " states)");
  if (!std::isfinite(reward))
    throw InvalidArgument("state '" + space_.state_names[s] + "': observed reward " +
                          real_text(reward) + " is not finite");
  auto& succ = successors_[k];
  auto it =
      std::find_if(succ.begin(), succ.end(), [next](const Successor& x) { return x.next == next; });
  if (it == succ.end())
    succ.push_back({next, 1, reward});
  else {
    ++it->count;
    it->reward_sum += reward;
  }
  ++pair_count_[k];
  if (transitions_ == 0) {
    min_reward_ = max_reward_ = reward;
  } else {
    min_reward_ = std::min(min_reward_, reward);
    max_reward_ = std::max(max_reward_, reward);
  }
  ++transitions_;
}

void ModelLearner::observe_episode(std::span<const StateIndex> states, std::span<const int> actions,
                                   std::span<const double> rewards) {
  if (actions.size() != rewards.size() || states.size() != actions.size() + 1)
    throw InvalidArgument("an episode needs one more state than actions and rewards (got " +
                          std::to_string(states.size()) + " states, " +
                          std::to_string(actions.size()) + " actions, " +
                          std::to_string(rewards.size()) + " rewards)");
  for (std::size_t t = 0; t < actions.size(); ++t)
    observe(states[t], actions[t], rewards[t], states[t + 1]);
}

std::int64_t ModelLearner::count(StateIndex s, int action) const {
  return pair_count_[pair_index(s, action)];
}

std::int64_t ModelLearner::count(StateIndex s, int action, StateIndex next) const {
  for (const auto& x : successors_[pair_index(s, action)])
    if (x.next == next) return x.count;
  return 0;
}

std::int64_t ModelLearner::unvisited_pairs() const noexcept {
  return static_cast<std::int64_t>(std::count(pair_count_.begin(), pair_count_.end(), 0));
}

LearnedModel ModelLearner::build(const UnvisitedPolicy& unvisited) const {
  const StateIndex S = num_states();
  if (unvisited.target && (*unvisited.target < 0 || *unvisited.target >= S))
    throw InvalidArgument("the unvisited policy's target state " +
                          std::to_string(*unvisited.target) + " is out of range");
  const bool pess = unvisited.kind == UnvisitedPolicy::Kind::pessimistic;
  const double fill_reward = unvisited.reward
                                 ? *unvisited.reward
                                 : (transitions_ == 0 ? 0.0 : (pess ? min_reward_ : max_reward_));
  if (!std::isfinite(fill_reward))
    throw InvalidArgument("the unvisited policy's reward must be finite");

  MdpData d;
  d.state_names = space_.state_names;
  d.action_names = space_.action_names;
  d.discount = space_.discount;
  d.start = space_.start;
  d.name = space_.name;
  d.state_rows.reserve(S + 1);
  d.state_rows.push_back(0);
  d.row_nonzeros.push_back(0);
  std::vector<std::int64_t> row_samples;
  std::int64_t unvisited_rows = 0, max_samples = 0;
  std::int64_t min_visited = std::numeric_limits<std::int64_t>::max();
  std::vector<Successor> row;
  for (StateIndex s = 0; s < S; ++s) {
    const auto& acts = space_.actions[s];
    for (std::size_t i = 0; i < acts.size(); ++i) {
      const std::size_t k = pair_begin_[s] + i;
      d.row_action.push_back(acts[i]);
      const std::int64_t n = pair_count_[k];
      row_samples.push_back(n);
      if (n == 0) {
        ++unvisited_rows;
        d.next_state.push_back(unvisited.target ? *unvisited.target : s);
        d.probability.push_back(1.0);
        d.reward.push_back(fill_reward);
      } else {
        min_visited = std::min(min_visited, n);
        max_samples = std::max(max_samples, n);
        row = successors_[k];
        std::sort(row.begin(), row.end(),
                  [](const Successor& a, const Successor& b) { return a.next < b.next; });
        for (const auto& x : row) {
          d.next_state.push_back(x.next);
          d.probability.push_back(static_cast<double>(x.count) / static_cast<double>(n));
          d.reward.push_back(x.reward_sum / static_cast<double>(x.count));
        }
      }
      d.row_nonzeros.push_back(static_cast<NonzeroIndex>(d.next_state.size()));
    }
    d.state_rows.push_back(static_cast<RowIndex>(d.row_action.size()));
  }
  // Counts divided by their sum add up to 1 within a few ulp per successor.
  return LearnedModel{Mdp(std::move(d), 1e-12),
                      std::move(row_samples),
                      transitions_,
                      unvisited_rows,
                      fill_reward,
                      min_visited == std::numeric_limits<std::int64_t>::max() ? 0 : min_visited,
                      max_samples};
}

}  // namespace mdp
