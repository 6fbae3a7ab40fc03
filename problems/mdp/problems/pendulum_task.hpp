#pragma once
/// @file
/// The two pendulum tasks — swing-up and balance — with their discretisations, rewards, start
/// distributions and success criteria (notes §2–§3, docs/pendulum.md).
///
/// **Swing-up** (`pendulum-swingup`): start hanging (θ = π, ω = 0). The cell is the angle
/// index `round(wrap(θ)/(2π/n)) mod n` (n = 63: cell 0 is upright ±0.0499 rad; π lies on the
/// boundary of cells ±31 and falls in cell −31) times the *sign* of ω (ω < 0, ω ≥ 0): the
/// magnitude of the velocity is hidden. Reward −|wrap(θ')| every step; no terminal state;
/// episodes of 200 steps (20 s).
///
/// **Balance** (`pendulum-balance`): start θ, ω ~ U(−0.2, 0.2). Cells: n_θ = 63 angle cells
/// on (−π/2, π/2) × n_ω = 21 velocity cells on [−2, 2] rad/s, plus an absorbing FAIL state
/// entered when |θ| ≥ π/2 (1324 states). In the learned model a successor with |ω| beyond the
/// grid also counts as FAIL (the seed's "velocity over limit"); on the simulator the velocity
/// is clipped for the lookup. Reward (default "quad") −(θ'/(π/2))² per step and −1/(1−γ) on
/// entering FAIL; "lspi" is L&P's 0 per step, −1 on failure; "goal" is −1 per step, 0 when the
/// successor is the centre cell, −1/(1−γ) on failure.
///
/// State names are Cassandra-safe: `th{k}_w{j}` (balance; k, j signed cell offsets from the
/// centre cell, so θ ≈ k·0.0499 rad, ω ≈ j·0.190 rad/s) and `th{k}_wneg`/`th{k}_wpos`
/// (swing-up, θ ≈ k·0.0997 rad), `FAIL`; actions `F-50`, `F-10`, `F0`, `F10`, `F50` (newtons,
/// a decimal point written as `p`).

#include <string>
#include <vector>

#include "mdp/model/types.hpp"
#include "mdp/problems/pendulum.hpp"
#include "mdp/sysid/model_learner.hpp"

namespace mdp::problems {

/// Which task.
enum class PendulumTaskKind { balance, swingup };

/// The reward of the balance task.
enum class BalanceReward {
  quad,  ///< −(θ'/(π/2))² per step, −1/(1−γ) on failure (the recommended one)
  lspi,  ///< 0 per step, −1 on failure (Lagoudakis & Parr)
  goal   ///< −1 per step, 0 when the successor is the centre cell, −1/(1−γ) on failure
};

/// The reward's name (`quad`, `lspi`, `goal`).
std::string to_string(BalanceReward r);
/// Parses a reward name; throws `InvalidArgument` listing the choices otherwise.
BalanceReward parse_balance_reward(const std::string& name);

/// A pendulum task: the simulator, the discretisation, the reward and the episode.
struct PendulumTask {
  PendulumTaskKind kind = PendulumTaskKind::balance;          ///< which task
  PendulumSimulator simulator;                                ///< the true plant, period and noise
  std::vector<double> forces{-50.0, -10.0, 0.0, 10.0, 50.0};  ///< the actions (N)
  int angle_cells = 63;                                       ///< n_θ (odd for balance)
  int velocity_cells = 21;                                    ///< n_ω (balance only; odd)
  double velocity_limit = 2.0;  ///< balance: the grid covers ω ∈ [−limit, limit]
  /// Balance model only: a successor with |ω| > limit counts as FAIL.
  bool velocity_limit_fails = true;
  /// Swing-up sampling only: the hidden |ω| of a cell is drawn from U(0, this] (rad/s).
  double swing_velocity_max = 10.0;
  BalanceReward balance_reward = BalanceReward::quad;  ///< balance reward
  double gamma = 0.99;                                 ///< discount of the learned model
  double start_half_width = 0.2;  ///< balance: θ, ω ~ U(−w, w) at the start
  int episode_steps = 3000;       ///< steps per episode (balance 3000 = 300 s, swing-up 200)
  /// Swing-up: "upright" means |θ| < this (rad).
  double upright_angle = 0.1;

  /// The balance task with the notes' defaults.
  static PendulumTask balance();
  /// The swing-up task with the notes' defaults.
  static PendulumTask swingup();

  /// `pendulum-balance` or `pendulum-swingup`.
  std::string name() const;
  /// Throws `InvalidArgument` naming the bad field.
  void validate() const;

  /// Number of discrete states (cells, and FAIL for balance).
  StateIndex num_states() const noexcept;
  /// The FAIL state (balance), or −1 (swing-up).
  StateIndex fail_state() const noexcept;
  /// Number of actions.
  int num_actions() const noexcept { return static_cast<int>(forces.size()); }

  /// Whether x has failed: |θ| ≥ π/2 (balance only; never for swing-up).
  bool failed(PendulumState x) const noexcept;
  /// The cell of `x` as the controller sees it on the simulator (balance: FAIL past
  /// horizontal, velocity clipped to the grid).
  StateIndex cell_of(PendulumState x) const noexcept;
  /// The cell of a successor as the learned model records it (balance: also FAIL when
  /// `velocity_limit_fails` and |ω| > limit).
  StateIndex model_cell_of(PendulumState x) const noexcept;
  /// The reward of a step that ended in `next` (whose model cell is `next_cell`).
  double reward(PendulumState next, StateIndex next_cell) const noexcept;
  /// Draws a state uniformly inside cell `cell` (not FAIL).
  PendulumState sample_in_cell(StateIndex cell, Rng& rng) const noexcept;
  /// Draws a start state.
  PendulumState sample_start(Rng& rng) const noexcept;

  /// The centre (θ, ω) of a cell (swing-up: ω = ±swing_velocity_max/2 by sign).
  PendulumState cell_centre(StateIndex cell) const noexcept;
  /// State names (see the file notes).
  std::vector<std::string> state_names() const;
  /// Action names (see the file notes).
  std::vector<std::string> action_names() const;
  /// The space of the learned model: every cell offers every force, FAIL is terminal; the
  /// start distribution is the start state's cell (swing-up) or the cells the start box
  /// overlaps, by area (balance).
  ModelSpace model_space() const;
};

}  // namespace mdp::problems
