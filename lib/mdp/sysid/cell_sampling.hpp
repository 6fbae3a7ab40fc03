#pragma once
/// @file
/// The two sampling designs that feed a `ModelLearner` from a simulator with a hidden
/// continuous state: N states drawn uniformly inside every cell for every action (a designed
/// experiment, no episodes), and counts from recorded trajectories.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "mdp/sysid/model_learner.hpp"
#include "mdp/util/random.hpp"

namespace mdp {

/// What one simulated step reports to the model learner.
struct SampledStep {
  double reward = 0.0;  ///< the reward of the step (a function of the continuous states)
  StateIndex next = 0;  ///< the cell the successor lies in
};

/// A simulator seen through a discretisation, for `sample_uniform_in_cells`.
///
/// Both callbacks are called concurrently from several threads and must be thread-safe
/// (pure functions of their arguments); all their randomness must come from the `Rng` passed.
struct CellSampler {
  /// Number of continuous state variables.
  int dimension = 1;
  /// Writes a state drawn uniformly (or from any chosen design density) inside cell `cell`
  /// into `x` (size `dimension`).
  std::function<void(StateIndex cell, Rng& rng, std::span<double> x)> sample_state;
  /// Simulates one step from continuous state `x` under the action at position `action` and
  /// returns the reward and the successor's cell.
  std::function<SampledStep(std::span<const double> x, int action, Rng& rng)> step;
};

/// Options of `sample_uniform_in_cells`.
struct CellSamplingOptions {
  std::int64_t samples_per_pair = 100;  ///< N: states drawn per (cell, action)
  std::uint64_t seed = 1;               ///< the seed of every draw
  /// Pair k (in row order) draws from `Rng(seed, stream_offset + k)`: callers that also draw
  /// other streams from the same seed keep them apart with this offset.
  std::uint64_t stream_offset = 0;
  /// Called now and then from the calling thread with (pairs done, pairs in total); return
  /// false to stop early (the pairs finished so far are still recorded).
  std::function<bool(std::int64_t done, std::int64_t total)> observer;
};

/// What `sample_uniform_in_cells` did.
struct CellSamplingReport {
  std::int64_t pairs = 0;        ///< (cell, action) pairs sampled
  std::int64_t transitions = 0;  ///< simulator steps taken (pairs × N when complete)
  bool partial = false;          ///< true when the observer stopped it
};

/// The uniform-in-cell design: for every non-terminal cell c of the learner's space and every
/// action position a, draw N states x ~ sampler.sample_state(c), simulate one step of each, and
/// record (c, a, r, cell(x')) in `learner`.
///
/// The maximum-likelihood model then estimates P(s'|s,a) averaged over a uniform density of
/// the hidden state inside the cell — what a tabular model can represent at best. Pairs are
/// simulated in parallel (OpenMP) with one random stream per pair, and recorded in row order,
/// so the learned model is bit-identical for any thread count.
CellSamplingReport sample_uniform_in_cells(ModelLearner& learner, const CellSampler& sampler,
                                           const CellSamplingOptions& options);

/// A recorded episode in cell terms: `states` has one more entry than `actions` and `rewards`.
struct CellTrajectory {
  std::vector<StateIndex> states;  ///< s_0 … s_T
  std::vector<int> actions;        ///< a_0 … a_{T−1} (positions)
  std::vector<double> rewards;     ///< r_1 … r_T
};

/// The trajectory design: records every transition of every episode (counts from data that
/// some behaviour policy generated; pairs it never tried stay unvisited). Returns the number of
/// transitions recorded.
std::int64_t observe_trajectories(ModelLearner& learner,
                                  std::span<const CellTrajectory> trajectories);

}  // namespace mdp
