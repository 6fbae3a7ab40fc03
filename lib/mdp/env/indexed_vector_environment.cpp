#include "mdp/env/indexed_vector_environment.hpp"

#include "mdp/model/error.hpp"

namespace mdp {

IndexedVectorEnvironment::IndexedVectorEnvironment(const Environment& env) : env_(env.clone()) {
  actions_ = -1;
  for (StateIndex s = 0; s < env_->num_states(); ++s) {
    if (env_->is_terminal(s)) continue;
    const int n = static_cast<int>(env_->actions(s).size());
    if (actions_ < 0) {
      actions_ = n;
      for (ActionIndex a : env_->actions(s)) names_.push_back(env_->action_names()[a]);
    } else if (n != actions_) {
      throw InvalidArgument(env_->name() + ": state '" + env_->state_names()[s] + "' has " +
                            std::to_string(n) + " actions and another has " +
                            std::to_string(actions_) +
                            "; a vector task needs one action set for every state");
    }
  }
  if (actions_ <= 0) throw InvalidArgument(env_->name() + ": no state has an action");
  const double n = static_cast<double>(env_->num_states());
  low_ = {0.0};
  high_ = {n - 1.0};
  scale_low_ = {-0.5};
  scale_high_ = {n - 0.5};
}

IndexedVectorEnvironment::IndexedVectorEnvironment(const IndexedVectorEnvironment& other)
    : VectorEnvironment(other),
      env_(other.env_->clone()),
      actions_(other.actions_),
      names_(other.names_),
      low_(other.low_),
      high_(other.high_),
      scale_low_(other.scale_low_),
      scale_high_(other.scale_high_),
      obs_(other.obs_) {}

const std::vector<std::string>& IndexedVectorEnvironment::observation_names() const noexcept {
  static const std::vector<std::string> names{"state"};
  return names;
}

std::span<const double> IndexedVectorEnvironment::reset(Rng& rng) {
  obs_ = {static_cast<double>(env_->reset(rng))};
  return obs_;
}

VectorStepResult IndexedVectorEnvironment::step(int action, Rng& rng) {
  const StepResult r = env_->step(action, rng);
  obs_ = {static_cast<double>(r.next)};
  VectorStepResult v;
  v.reward = r.reward;
  v.terminated = r.terminated;
  v.truncated = r.truncated;
  return v;
}

std::unique_ptr<VectorEnvironment> IndexedVectorEnvironment::clone() const {
  return std::make_unique<IndexedVectorEnvironment>(*this);
}

}  // namespace mdp
