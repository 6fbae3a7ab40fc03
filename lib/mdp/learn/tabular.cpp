#include "mdp/learn/tabular.hpp"

#include <cmath>

#include "mdp/model/error.hpp"

namespace mdp {

PredictionLearner::PredictionLearner(const Environment& env, LearnerConfig config,
                                     const AlgorithmInfo& info)
    : Learner(env, std::move(config), info) {
  const StateIndex S = layout_.num_states();
  const auto& pi = config_.policy;
  if (pi.empty())
    throw InvalidArgument(info.name + " evaluates a given policy, and none was given");
  if (pi.size() != static_cast<std::size_t>(layout_.num_slots()))
    throw InvalidArgument("the policy to evaluate has " + std::to_string(pi.size()) +
                          " entries, but the environment has " +
                          std::to_string(layout_.num_slots()) + " state-action pairs");
  v_.assign(static_cast<std::size_t>(S), 0.0);
  visits_.assign(static_cast<std::size_t>(S), 0);
  alpha_.assign(static_cast<std::size_t>(S), 0.0);
  cumulative_.assign(pi.size(), 0.0);
  deterministic_.assign(static_cast<std::size_t>(S), -1);
  for (StateIndex s = 0; s < S; ++s) {
    if (layout_.size(s) == 0) continue;
    v_[s] = config_.initial_value.value;
    double sum = 0.0;
    for (std::int64_t k = layout_.begin(s); k < layout_.end(s); ++k) {
      if (!(pi[k] >= 0.0) || !std::isfinite(pi[k]))
        throw InvalidArgument("the policy's probability of action '" +
                              env.action_names()[env.actions(s)[k - layout_.begin(s)]] +
                              "' in state '" + env.state_names()[s] + "' is not a probability");
      sum += pi[k];
      cumulative_[k] = sum;
      if (pi[k] == 1.0) deterministic_[s] = static_cast<int>(k - layout_.begin(s));
    }
    if (std::abs(sum - 1.0) > 1e-9)
      throw InvalidArgument("the policy's probabilities in state '" + env.state_names()[s] +
                            "' sum to " + std::to_string(sum) + ", not 1");
    // Guard the last action against rounding in the cumulative sums.
    cumulative_[layout_.end(s) - 1] = 1.0;
  }
}

ControlLearner::ControlLearner(const Environment& env, LearnerConfig config,
                               const AlgorithmInfo& info)
    : Learner(env, std::move(config), info) {
  q_.assign(static_cast<std::size_t>(layout_.num_slots()), config_.initial_value.value);
  // The counts are only read with a count-based step size; with a constant α (the common case)
  // they would be 16 B per slot of zeros that set-up writes and nothing reads.
  if (config_.alpha.needs_counts()) {
    updates_.assign(q_.size(), 0);
    alpha_.assign(q_.size(), 0.0);
  }
}

std::vector<double> ControlLearner::state_values() const {
  std::vector<double> v(static_cast<std::size_t>(layout_.num_states()), 0.0);
  for (StateIndex s = 0; s < layout_.num_states(); ++s)
    if (layout_.size(s) > 0) v[s] = max_value(q(s));
  return v;
}

}  // namespace mdp
