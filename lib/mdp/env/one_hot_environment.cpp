#include "mdp/env/one_hot_environment.hpp"

#include <algorithm>

#include "mdp/model/error.hpp"

namespace mdp {

OneHotEnvironment::OneHotEnvironment(const Environment& base) : base_(base.clone()) {
  const auto n = static_cast<std::size_t>(base_->num_states());
  obs_.assign(n, 0.0);
  low_.assign(n, 0.0);
  high_.assign(n, 1.0);
  for (StateIndex s = 0; s < base_->num_states(); ++s)
    num_actions_ = std::max(num_actions_, static_cast<int>(base_->actions(s).size()));
  if (num_actions_ == 0) throw InvalidArgument("one-hot view: the environment has no actions");
  for (int a = 0; a < num_actions_; ++a) names_.push_back("a" + std::to_string(a));
}

void OneHotEnvironment::encode(StateIndex s) {
  std::fill(obs_.begin(), obs_.end(), 0.0);
  obs_[static_cast<std::size_t>(s)] = 1.0;
}

std::vector<double> OneHotEnvironment::one_hot(StateIndex s) const {
  std::vector<double> v(obs_.size(), 0.0);
  v.at(static_cast<std::size_t>(s)) = 1.0;
  return v;
}

int OneHotEnvironment::position(StateIndex s, int action) const noexcept {
  const auto k = static_cast<int>(base_->actions(s).size());
  return k == 0 ? 0 : action % k;
}

std::span<const double> OneHotEnvironment::reset(Rng& rng) {
  encode(base_->reset(rng));
  return obs_;
}

VectorStepResult OneHotEnvironment::step(int action, Rng& rng) {
  const StepResult r = base_->step(position(base_->observation(), action), rng);
  encode(r.next);
  return {r.reward, r.terminated, r.truncated};
}

std::unique_ptr<VectorEnvironment> OneHotEnvironment::clone() const {
  return std::make_unique<OneHotEnvironment>(*base_);
}

}  // namespace mdp
