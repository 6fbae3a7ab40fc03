#pragma once
/// @file
/// The cart-pole of Barto, Sutton & Anderson (1983) with the constants and the explicit-Euler
/// integration of Gymnasium's CartPole-v1 (`gymnasium/envs/classic_control/cartpole.py`; notes
/// §6), and a uniform discretisation of its four state variables into `bins` cells each, for
/// tabular learners.
///
/// The tabular cart-pole is an *environment*, not an explicit MDP: the cell does not determine
/// the next cell's distribution (the hidden position inside the cell matters), so there is no
/// exact P to write down, and it is not in the problem registry. Learners run on
/// `CartPoleEnvironment` (problems/cartpole_environment.hpp); `mdplab experiment cartpole`
/// compares exploration schedules on it.

#include <array>
#include <string>
#include <vector>

#include "mdp/model/types.hpp"
#include "mdp/util/random.hpp"

namespace mdp::problems {

/// Gymnasium CartPole-v1's physical constants.
struct CartPolePlant {
  double gravity = 9.8;      ///< m/s²
  double masscart = 1.0;     ///< kg
  double masspole = 0.1;     ///< kg
  double length = 0.5;       ///< half the pole's length (m), "actually half the pole's length"
  double force_mag = 10.0;   ///< action 1 pushes +10 N, action 0 −10 N
  double tau = 0.02;         ///< seconds between state updates
  double x_threshold = 2.4;  ///< |x| beyond this terminates
  /// |θ| beyond this terminates: 12° = 12·2π/360 rad.
  double theta_threshold = 12.0 * 2.0 * 3.141592653589793 / 360.0;
};

/// The cart-pole state (x, ẋ, θ, θ̇); θ = 0 upright.
struct CartPoleState {
  double x = 0.0;          ///< cart position (m)
  double x_dot = 0.0;      ///< cart velocity (m/s)
  double theta = 0.0;      ///< pole angle (rad)
  double theta_dot = 0.0;  ///< pole angular velocity (rad/s)
};

/// One Gymnasium step under action 0 (push left) or 1 (push right), explicit Euler:
///   temp = (F + m_p l θ̇² sin θ)/M_tot,
///   θ̈ = (g sin θ − cos θ · temp) / (l (4/3 − m_p cos² θ / M_tot)),
///   ẍ = temp − m_p l θ̈ cos θ / M_tot,
/// then x, ẋ, θ, θ̇ are all advanced by τ from their old values.
CartPoleState cartpole_step(const CartPolePlant& p, const CartPoleState& s, int action) noexcept;

/// Whether `s` is terminal: |x| > 2.4 or |θ| > 12°.
bool cartpole_terminated(const CartPolePlant& p, const CartPoleState& s) noexcept;

/// Gymnasium's reset: all four variables ~ U(−0.05, 0.05).
CartPoleState cartpole_reset(Rng& rng) noexcept;

/// The tabular view: each variable cut into `bins` equal cells over a range (x and θ over
/// their termination limits, ẋ and θ̇ over [−v, v] with values beyond clipped into the edge
/// cells), plus one terminal cell for the terminated state.
struct CartPoleDiscretisation {
  int bins = 6;                  ///< cells per variable (the `bins` parameter)
  double x_dot_limit = 2.0;      ///< ẋ range (m/s)
  double theta_dot_limit = 3.0;  ///< θ̇ range (rad/s)
  CartPolePlant plant;           ///< the plant (for the x and θ ranges)

  /// Number of observations: bins⁴ + 1.
  StateIndex num_states() const noexcept;
  /// The terminal observation (bins⁴).
  StateIndex terminal() const noexcept { return num_states() - 1; }
  /// The cell of a non-terminated state (x outermost, θ̇ innermost).
  StateIndex cell_of(const CartPoleState& s) const noexcept;
  /// Cell names `x{i}_v{j}_t{k}_w{l}` (0-based bin indices) and `END`.
  std::vector<std::string> state_names() const;
  /// Throws `InvalidArgument` for fewer than 1 or more than 100 bins, or a non-positive range.
  void validate() const;
};

}  // namespace mdp::problems
