#pragma once
/// @file
/// Experience replay (Lin 1992; Mnih et al. 2015): a ring buffer of the last N transitions,
/// from which minibatches are drawn uniformly, stored column-wise so that a minibatch is
/// already the matrix a network's forward pass takes.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mdp/util/random.hpp"

namespace mdp {

/// A minibatch of transitions, one per column (or entry).
struct ReplayBatch {
  Eigen::MatrixXd states;       ///< S_t, observation size × B
  std::vector<int> actions;     ///< A_t, size B
  Eigen::VectorXd rewards;      ///< R_{t+1}, size B
  Eigen::MatrixXd next_states;  ///< S_{t+1}, observation size × B
  Eigen::VectorXd continues;    ///< 1 where S_{t+1} is not terminal (bootstrap), 0 where it is
  /// Number of transitions.
  Eigen::Index size() const noexcept { return rewards.size(); }
};

/// The ring buffer. When full, a new transition overwrites the oldest.
class ReplayMemory {
 public:
  /// A memory of `capacity` transitions of observations of length `observation_size`; throws
  /// `InvalidArgument` for a non-positive size.
  ReplayMemory(std::int64_t capacity, int observation_size);

  /// Stores one transition (a truncated step is stored as not terminated: its successor is
  /// bootstrapped from, Pardo et al. 2018).
  void add(std::span<const double> state, int action, double reward,
           std::span<const double> next_state, bool terminated);

  /// Transitions stored (at most the capacity).
  std::int64_t size() const noexcept { return size_; }
  /// The capacity N.
  std::int64_t capacity() const noexcept { return capacity_; }
  /// Transitions added since construction (including overwritten ones).
  std::int64_t added() const noexcept { return added_; }

  /// `count` slot indices drawn uniformly with replacement (as Stable-Baselines3 and the DQN
  /// paper do); throws `InvalidArgument` when the memory is empty.
  std::vector<std::int64_t> sample_indices(std::int64_t count, Rng& rng) const;
  /// The transitions in the given slots, as a batch.
  void gather(std::span<const std::int64_t> slots, ReplayBatch& batch) const;
  /// `count` transitions drawn uniformly with replacement.
  void sample(std::int64_t count, Rng& rng, ReplayBatch& batch) const;

 private:
  std::int64_t capacity_, size_ = 0, added_ = 0, next_ = 0;
  int observation_size_;
  Eigen::MatrixXd states_, next_states_;
  std::vector<int> actions_;
  std::vector<double> rewards_;
  std::vector<unsigned char> terminated_;
};

}  // namespace mdp
