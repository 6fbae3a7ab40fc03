#pragma once
/// @file
/// The linear-programming solver (COIN-OR Clp), with the dual occupancy measure.

#include "mdp/model/mdp.hpp"
#include "mdp/solve/solution.hpp"

namespace mdp {

/// What Clp returns for the primal LP in v, before certification.
struct LpResult {
  std::vector<double> value;  ///< Clp's v (0 in terminal states)
  Policy policy;              ///< in each state the row of largest occupancy x(s, a)
  LpReport report;            ///< objectives, occupancy, flow residual (not yet the deviation)
};

/// Solves the primal LP of the MDP (Puterman, *Markov Decision Processes*, §6.9; Manne 1960):
///
///     minimise  Σ_s α_s v_s   subject to   v_s − γ Σ_s' P(s'|s,a) v_s' ≥ r(s,a)  for every row,
///
/// with α uniform over the non-terminal states and v fixed at 0 in terminal states. The
/// constraint matrix is built sparse (one CoinPackedMatrix row per state–action row, never a
/// dense S×S block). Its duals x(s,a) ≥ 0 solve the dual LP
///
///     maximise  Σ r(s,a) x(s,a)  subject to  Σ_a x(s,a) − γ Σ_{s',a} P(s|s',a) x(s',a) = α_s,
///
/// the occupancy measure of an optimal policy (Puterman Theorem 6.9.1), whose support gives the
/// policy. The report holds both objectives (equal by strong duality), the flow residual of
/// the dual constraints, and Clp's iteration count. Works for γ = 1 when the model is a
/// proper stochastic shortest-path problem (as `solve` prepares it). Throws `SolverError` when
/// Clp does not prove optimality.
///
/// With `start_policy` (a row per non-terminal state), the simplex starts from that policy's
/// basis (all v_s basic, the policy's rows tight): it is dual feasible, so the dual simplex
/// needs only the pivots that separate the policy from an optimal one — a handful from a
/// near-optimal start, against about one per state from Clp's all-slack basis. Without it,
/// Clp starts from the all-slack basis.
LpResult solve_lp(const Mdp& m, const Policy* start_policy = nullptr);

/// `solve_lp` started from the basis of the policy greedy with respect to a cheap value
/// estimate (value iteration to a loose tolerance, at most 200 sweeps), then certification: the
/// LP's policy is evaluated exactly and improved by policy iteration until stable (normally zero
/// changes: one evaluation), so the returned values and bounds are those of `policy_iteration`;
/// `lp->lp_value_deviation` records how far Clp's own v was from them. `iterations` = Clp's
/// iterations + the certification steps
/// (`polish_steps`). Requires γ < 1 (`solve` handles discount 1).
Solution linear_programming(const Mdp& m, const SolveOptions& options = {});

}  // namespace mdp
