#pragma once
/// @file
/// The learned-model walkthrough: samples → counts → P̂ → exact solve, on a small grid of the
/// pendulum-balance task (docs/pendulum.md), and the solved policy flown on the true plant.
/// The samples are the uniform-in-cell design's own (mdp/sysid/sampling_trace.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "mdp/lab/walkthrough.hpp"
#include "mdp/lab/walkthrough_registry.hpp"

namespace mdp::lab {

/// The options of `learned-model`.
struct LearnedModelWalkthroughOptions {
  int angle_cells = 11;             ///< angle cells on (−π/2, π/2) (odd)
  int velocity_cells = 5;           ///< velocity cells on [−2, 2] rad/s (odd)
  std::string forces = "-50/0/50";  ///< the forces in newtons, as the pendulum task lists them
  std::int64_t samples = 20;        ///< states drawn per (cell, force), 1 to 1000
  std::vector<std::string> cells;   ///< narrate only the pairs of these cells (all when empty)
  std::uint64_t seed = 1;           ///< seed of the samples and the flights
  int flights = 20;                 ///< flights of 300 s on the true plant
};

/// Learns the model from samples, solves it exactly and flies its policy. Throws
/// `InvalidArgument` for a grid over 200 states, a bad count or an unknown cell.
Narration narrate_learned_model(const LearnedModelWalkthroughOptions& options);

/// The registry entry of `learned-model`.
WalkthroughInfo learned_model_walkthrough();

}  // namespace mdp::lab
