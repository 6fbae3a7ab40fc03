#pragma once
/// @file
/// The uniform-in-cell design with every sample kept, for teaching: the states drawn in each
/// (cell, action), the reward and successor cell each one produced, in the order drawn.

#include <cstdint>
#include <vector>

#include "mdp/sysid/cell_sampling.hpp"

namespace mdp {

/// One simulated sample: the hidden state drawn inside the cell and what one step gave.
struct CellSample {
  std::vector<double> state;  ///< x, drawn inside the cell (`CellSampler::dimension` values)
  double reward = 0.0;        ///< the reward of the step
  StateIndex next = 0;        ///< the successor's cell
};

/// The samples of one (cell, action position) pair.
struct PairSamples {
  StateIndex cell = 0;              ///< the cell
  int action = 0;                   ///< the action position
  std::vector<CellSample> samples;  ///< in the order drawn (N of them when complete)
};

/// What `trace_uniform_in_cells` recorded.
struct CellSamplingTrace {
  CellSamplingReport report;       ///< what `sample_uniform_in_cells` reported
  std::vector<PairSamples> pairs;  ///< every (non-terminal cell, action) pair, in row order
};

/// Runs `sample_uniform_in_cells(learner, sampler, options)` — the same draws, the same
/// observations, so the learner ends exactly as without the trace — and keeps every sample.
/// Memory is O(pairs × N × dimension): for teaching-sized grids.
CellSamplingTrace trace_uniform_in_cells(ModelLearner& learner, const CellSampler& sampler,
                                         const CellSamplingOptions& options);

}  // namespace mdp
