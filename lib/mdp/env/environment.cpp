#include "mdp/env/environment.hpp"

#include <algorithm>

#include "mdp/model/error.hpp"

namespace mdp {

StateIndex Environment::reset_to(StateIndex s, Rng& /*rng*/) {
  throw InvalidArgument(
      "the environment '" + name() + "' cannot start an episode in state " +
      (s >= 0 && s < num_states() ? "'" + state_names()[s] + "'" : std::to_string(s)) +
      " (exploring starts need an environment that supports reset_to)");
}

ActionLayout::ActionLayout(const Environment& env) : shared_(env.action_offsets()) {
  const StateIndex n = env.num_states();
  if (!shared_ || shared_->size() != static_cast<std::size_t>(n) + 1) {
    auto own = std::make_shared<std::vector<std::int64_t>>(static_cast<std::size_t>(n) + 1);
    auto& o = *own;
    o[0] = 0;
    for (StateIndex s = 0; s < n; ++s)
      o[s + 1] = o[s] + static_cast<std::int64_t>(env.actions(s).size());
    shared_ = std::move(own);
  }
  offsets_ = shared_->data();
  size_ = shared_->size();
  if (size_ >= 2 && offsets_[1] > 0) {
    const std::int64_t a = offsets_[1];
    bool uniform = true;
    for (std::size_t s = 0; uniform && s < size_; ++s)
      uniform = offsets_[s] == static_cast<std::int64_t>(s) * a;
    if (uniform) stride_ = a;
  }
}

StateIndex ActionLayout::state_of(std::int64_t slot) const noexcept {
  // The last state whose first slot is <= slot (skipping terminals, which own no slots).
  const std::int64_t* it = std::upper_bound(offsets_, offsets_ + size_, slot);
  return static_cast<StateIndex>(it - offsets_) - 1;
}

}  // namespace mdp
