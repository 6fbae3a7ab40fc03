#pragma once
/// @file
/// `tank-duel`: a Robocode-style duel on a grid — the lecture notes' example of a task where
/// state values on afterstates fail and Q over state–action pairs is needed.
///
/// Two tanks on a `size`×`size` grid (x to the right, y downwards), each with a position, a
/// heading (N, E, S, W) and `hp` hit points. Each tick both choose at once:
/// - `advance`: one cell along the heading (not through a wall);
/// - `turn`: turn 90° clockwise;
/// - `fire`: a shell flies along the heading, hitting the other tank if it is anywhere in that
///   line at the end of the tick;
/// - `chase`: one cell towards the other tank, along the axis where it is farther (x on a tie),
///   and face that way;
/// - `evade`: one cell out of the other's row or column when aligned with it (down or up,
///   right or left, whichever the walls allow), otherwise one cell away along the nearer axis;
///   the heading is kept.
/// The moves happen together: two tanks moving into the same cell, or swapping cells, both stay
/// where they were; then shells are resolved against the new positions, so a tank that moves
/// out of the line of fire in the same tick is missed — which is why the agent cannot predict
/// the position its move leads to. A hit costs the target one hit point; a tank at 0 is
/// destroyed.
///
/// The opponent follows a fixed stochastic script (`script`), replaced with probability
/// `randomness` by a uniformly random action:
/// - `hunter`: fire when the agent is in its line of fire, otherwise chase;
/// - `turret`: never moves; fire when the agent is in its line of fire, otherwise turn;
/// - `dodger`: evade when in the agent's line of fire, else fire when the agent is in its own,
///   else chase.
///
/// Rewards: +`hit` for each hit scored, −`hit` for each taken; +`win` on destroying the
/// opponent, −`win` on being destroyed (both at once: a draw, no bonus). Terminal states `win`,
/// `loss`, `draw`. γ = `gamma`. The start: the agent bottom-left facing north, the opponent
/// top-right facing south, both at full hit points.
///
/// States are named `a<x><y><h>-o<x><y><h>-<hp agent><hp opponent>` (`a03N-o30S-22`). The
/// afterstate of a move is what the agent would predict if the opponent stood still: its own
/// move made, the opponent unchanged, no shell resolved (so `fire` leaves the position as it
/// was). It is not a sufficient statistic of what follows — the point of the duel.

#include <optional>
#include <string>

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// The duel's settings.
struct TankDuelOptions {
  int size = 3;                   ///< the arena is size × size cells (3 .. 8)
  int hp = 2;                     ///< hit points of each tank (1 .. 5)
  std::string script = "hunter";  ///< the opponent's script: hunter, turret, dodger
  double randomness = 0.3;        ///< probability of a uniformly random opponent action
  double hit = 1.0;               ///< reward per hit scored (and minus it per hit taken)
  double win = 2.0;               ///< bonus for destroying the opponent (minus it for losing)
  double gamma = 0.95;            ///< discount
};

/// One non-terminal state of the duel.
struct TankDuelState {
  int ax = 0;   ///< the agent's column
  int ay = 0;   ///< the agent's row
  int ah = 0;   ///< the agent's heading (0 N, 1 E, 2 S, 3 W)
  int ox = 0;   ///< the opponent's column
  int oy = 0;   ///< the opponent's row
  int oh = 0;   ///< the opponent's heading
  int ahp = 0;  ///< the agent's hit points
  int ohp = 0;  ///< the opponent's hit points
};

/// The state named `name` (or an afterstate `after:NAME`), or nothing for a terminal state or a
/// name that is not a duel state.
std::optional<TankDuelState> tank_duel_parse(const std::string& name);

/// Builds the duel MDP with its afterstate map. Throws `InvalidArgument` for a bad option.
Problem tank_duel(const TankDuelOptions& options);

/// Registers `tank-duel`.
void register_tank_duel();

}  // namespace mdp::problems
