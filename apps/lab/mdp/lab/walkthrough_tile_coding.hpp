#pragma once
/// @file
/// `mdplab walkthrough tile-coding`: the feature vector of one mountain-car state under tile
/// coding (each tiling's coordinates and hashed index) and one semi-gradient Sarsa update with
/// the real numbers (S&B §9.5.4, §10.1).

#include "mdp/lab/walkthrough_registry.hpp"

namespace mdp::lab {

/// The options of `tile-coding`.
struct TileCodingWalkthroughOptions {
  double x = -0.5;           ///< position of the state
  double v = 0.0;            ///< velocity of the state
  int action = 2;            ///< the action taken (0 reverse, 1 zero, 2 forward)
  double alpha = 0.5;        ///< step size α (each tile: α/tilings)
  std::int64_t tilings = 8;  ///< number of tilings
  std::int64_t tiles = 8;    ///< tiles across each dimension per tiling
  double initial = 0.0;      ///< the constant offset q0 of every estimate
  std::uint64_t seed = 1;    ///< seed of the tie-breaking draw
};

/// Narrates one feature vector and one update.
Narration narrate_tile_coding(const TileCodingWalkthroughOptions& options);

/// The registry entry of `tile-coding`.
WalkthroughInfo tile_coding_walkthrough();

}  // namespace mdp::lab
