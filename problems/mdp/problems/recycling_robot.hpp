#pragma once
/// @file
/// The recycling robot of Sutton & Barto (2nd ed.), Example 3.3.
///
/// States `high` and `low` (battery charge). In `high` the robot may `search` or `wait`; in
/// `low` it may also `recharge`.
///
/// | s    | a        | s'   | p     | r          |
/// |------|----------|------|-------|------------|
/// | high | search   | high | α     | r_search   |
/// | high | search   | low  | 1 − α | r_search   |
/// | low  | search   | high | 1 − β | r_rescue   |
/// | low  | search   | low  | β     | r_search   |
/// | high | wait     | high | 1     | r_wait     |
/// | low  | wait     | low  | 1     | r_wait     |
/// | low  | recharge | high | 1     | 0          |
///
/// The book leaves the numbers open (r_search > r_wait); mdplab's defaults are α = 0.9,
/// β = 0.6, r_search = 2, r_wait = 1, r_rescue = −3 and γ = 0.9. With them the optimal policy
/// searches in `high` and recharges in `low`. The task is continuing: there is no terminal
/// state.

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of the recycling robot.
struct RecyclingRobotParams {
  double alpha = 0.9;      ///< P(stay high | high, search)
  double beta = 0.6;       ///< P(stay low | low, search)
  double r_search = 2.0;   ///< expected cans collected while searching
  double r_wait = 1.0;     ///< expected cans collected while waiting
  double r_rescue = -3.0;  ///< reward when the battery runs flat and the robot is rescued
  double gamma = 0.9;      ///< discount
};

/// Builds the recycling robot MDP. Throws `InvalidArgument` if α or β is not a probability.
Mdp recycling_robot(const RecyclingRobotParams& p = {});

/// Registers `recycling-robot`.
void register_recycling_robot();

}  // namespace mdp::problems
