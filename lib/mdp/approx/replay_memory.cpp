#include "mdp/approx/replay_memory.hpp"

#include <string>

#include "mdp/model/error.hpp"

namespace mdp {

ReplayMemory::ReplayMemory(std::int64_t capacity, int observation_size)
    : capacity_(capacity), observation_size_(observation_size) {
  if (capacity <= 0) throw InvalidArgument("replay memory: capacity must be positive");
  if (observation_size <= 0)
    throw InvalidArgument("replay memory: observation size must be positive");
  // Grown as transitions arrive (up to the capacity), so a memory of 10^6 that is used for a
  // short run does not commit its whole size up front.
}

void ReplayMemory::add(std::span<const double> state, int action, double reward,
                       std::span<const double> next_state, bool terminated) {
  if (static_cast<int>(state.size()) != observation_size_ ||
      static_cast<int>(next_state.size()) != observation_size_)
    throw InvalidArgument("replay memory: observation of length " + std::to_string(state.size()) +
                          ", expected " + std::to_string(observation_size_));
  if (next_ == static_cast<std::int64_t>(actions_.size())) {
    // Grow geometrically up to the capacity.
    const std::int64_t grown = std::min(
        capacity_, std::max<std::int64_t>(1024, 2 * static_cast<std::int64_t>(actions_.size())));
    states_.conservativeResize(observation_size_, grown);
    next_states_.conservativeResize(observation_size_, grown);
    actions_.resize(static_cast<std::size_t>(grown));
    rewards_.resize(static_cast<std::size_t>(grown));
    terminated_.resize(static_cast<std::size_t>(grown));
  }
  const auto slot = static_cast<Eigen::Index>(next_);
  for (int i = 0; i < observation_size_; ++i) {
    states_(i, slot) = state[static_cast<std::size_t>(i)];
    next_states_(i, slot) = next_state[static_cast<std::size_t>(i)];
  }
  actions_[static_cast<std::size_t>(next_)] = action;
  rewards_[static_cast<std::size_t>(next_)] = reward;
  terminated_[static_cast<std::size_t>(next_)] = terminated ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  ++added_;
}

std::vector<std::int64_t> ReplayMemory::sample_indices(std::int64_t count, Rng& rng) const {
  if (size_ == 0) throw InvalidArgument("replay memory: cannot sample from an empty memory");
  std::vector<std::int64_t> slots(static_cast<std::size_t>(count));
  for (auto& s : slots) s = static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(size_)));
  return slots;
}

void ReplayMemory::gather(std::span<const std::int64_t> slots, ReplayBatch& batch) const {
  const auto n = static_cast<Eigen::Index>(slots.size());
  batch.states.resize(observation_size_, n);
  batch.next_states.resize(observation_size_, n);
  batch.actions.resize(slots.size());
  batch.rewards.resize(n);
  batch.continues.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::int64_t k = slots[static_cast<std::size_t>(j)];
    if (k < 0 || k >= size_) throw InvalidArgument("replay memory: slot out of range");
    batch.states.col(j) = states_.col(static_cast<Eigen::Index>(k));
    batch.next_states.col(j) = next_states_.col(static_cast<Eigen::Index>(k));
    batch.actions[static_cast<std::size_t>(j)] = actions_[static_cast<std::size_t>(k)];
    batch.rewards[j] = rewards_[static_cast<std::size_t>(k)];
    batch.continues[j] = terminated_[static_cast<std::size_t>(k)] ? 0.0 : 1.0;
  }
}

void ReplayMemory::sample(std::int64_t count, Rng& rng, ReplayBatch& batch) const {
  const std::vector<std::int64_t> slots = sample_indices(count, rng);
  gather(slots, batch);
}

}  // namespace mdp
