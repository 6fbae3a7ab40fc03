#pragma once
/// @file
/// Every Bellman backup of value iteration and policy iteration written out, for teaching.
///
/// The traces are replays of the real solvers on a small model: the certified result, the
/// number of sweeps and every iteration record come from `value_iteration` and
/// `policy_iteration` themselves; the replay recomputes each sweep with the same functions the
/// solvers call (`bellman_sweep`, `evaluate_policy`, `improve_policy`) and records each term
/// p·(r + γV(s')) of each backup, so what a walkthrough prints is exactly what the solver did.
/// Memory is O(iterations × nonzeros): these are for teaching-sized models.

#include <cstdint>
#include <utility>
#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/solution.hpp"

namespace mdp {

/// One successor of a backup: the term p·(r + γ·V(s')).
struct BackupTerm {
  StateIndex next = 0;      ///< s'
  double probability = 0;   ///< P(s'|s,a)
  double reward = 0;        ///< R(s,a,s') (maximisation form)
  double next_value = 0.0;  ///< V(s') used by the backup
};

/// The backup of one action: Q(s,a) = Σ_s' P(s'|s,a)·(R(s,a,s') + γV(s')).
struct ActionBackup {
  RowIndex row = kNoRow;          ///< the state–action row
  double expected_reward = 0.0;   ///< r(s,a) = Σ_s' P·R
  std::vector<BackupTerm> terms;  ///< one per successor, in the model's order
  /// Q(s,a) as the solvers compute it, r(s,a) + γ Σ_s' P(s'|s,a) V(s') (equal to Σ p(r + γV)
  /// up to rounding).
  double q = 0.0;
};

/// The backup of one state (Sutton & Barto 2nd ed. eq. 4.10; Puterman §6.3):
/// (TV)(s) = max_a Σ_s' P(s'|s,a)·(R(s,a,s') + γV(s')).
struct StateBackup {
  StateIndex state = 0;               ///< s
  std::vector<ActionBackup> actions;  ///< one per row of s (empty when s is terminal)
  RowIndex best_row = kNoRow;         ///< the first maximising row (kNoRow when terminal)
  double value = 0.0;                 ///< max_a Q(s,a) (0 when terminal)
};

/// The backup of state `s` from values `v`, with the arithmetic of `bellman_sweep` (so `value`
/// is bit-for-bit the value a sweep writes).
StateBackup trace_backup(const Mdp& m, const std::vector<double>& v, StateIndex s);

/// One sweep of value iteration: v_n = T v_{n−1}.
struct ValueIterationSweep {
  IterationRecord record;            ///< the solver's own record of the sweep
  std::vector<double> before;        ///< v_{n−1}
  std::vector<StateBackup> backups;  ///< one per state
  std::vector<double> after;         ///< v_n
  double delta_min = 0.0;            ///< min_s (v_n − v_{n−1})(s)
  double delta_max = 0.0;            ///< max_s (v_n − v_{n−1})(s)
  bool stops = false;                ///< the span test sp(Δ) < ε(1−γ)/γ passed here
};

/// Value iteration written out sweep by sweep, and its certified result.
struct ValueIterationTrace {
  std::vector<ValueIterationSweep> sweeps;  ///< every sweep, in order
  double epsilon = 0.0;                     ///< the target ε
  double threshold = 0.0;                   ///< the span threshold ε(1−γ)/γ
  /// The rounding allowance the certificate adds to the MacQueen bounds (bounds.hpp): the
  /// bounds are v_N + γ/(1−γ)·min Δ − allowance and v_N + γ/(1−γ)·max Δ + allowance.
  double rounding_allowance = 0.0;
  Solution solution;  ///< `value_iteration`'s own result (value = midpoint, bounds, policy)
};

/// Runs `value_iteration(m, options)` and replays it from v = 0, writing out every backup.
/// Throws what value iteration throws (discount 1, iteration cap, an epsilon too small).
ValueIterationTrace trace_value_iteration(const Mdp& m, const SolveOptions& options = {});

/// One equation of the policy-evaluation system (I − γP_π)v = r_π (Sutton & Barto eq. 4.4;
/// Puterman §6.1): Σ_s' coefficient(s')·v(s') = rhs.
struct LinearEquation {
  StateIndex state = 0;   ///< the state whose Bellman equation this is
  RowIndex row = kNoRow;  ///< the row π takes there (kNoRow when terminal: v(s) = 0)
  /// (s', coefficient) with the coefficient 1{s'=s} − γP(s'|s,π(s)), in state order, zeros left
  /// out.
  std::vector<std::pair<StateIndex, double>> coefficients;
  double rhs = 0.0;  ///< r(s, π(s)) (0 when terminal)
};

/// One policy-iteration step: evaluate π exactly, then improve it greedily.
struct PolicyIterationStep {
  std::int64_t iteration = 0;          ///< 1-based
  Policy policy;                       ///< the policy evaluated
  std::vector<LinearEquation> system;  ///< its linear system, one equation per state
  Evaluation evaluation;               ///< `evaluate_policy`'s solution, with its bound
  std::vector<StateBackup> backups;    ///< the improvement backups from v_π
  /// A state switches only if another action beats its current one by more than this (the
  /// evaluation's error and the rounding of the backup; see `policy_iteration`).
  double margin = 0.0;
  Policy improved;                  ///< the policy after improvement
  std::vector<StateIndex> changed;  ///< the states that switched
  IterationRecord record;           ///< the solver's own record of the step
};

/// Policy iteration written out step by step, and its certified result.
struct PolicyIterationTrace {
  std::vector<PolicyIterationStep> steps;  ///< every step, in order
  Solution solution;                       ///< `policy_iteration`'s own result
};

/// Runs `policy_iteration(m, options)` with direct (UMFPACK) evaluation and replays it from the
/// same initial policy (greedy with respect to v = 0), writing out every system and backup.
/// Requires γ < 1 (throws `InvalidArgument` otherwise); throws what policy iteration throws.
PolicyIterationTrace trace_policy_iteration(const Mdp& m, const SolveOptions& options = {});

}  // namespace mdp
