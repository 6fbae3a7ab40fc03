#pragma once
/// @file
/// Certified error bounds from one Bellman backup, shared by the discounted solvers.
///
/// For any v with backup w = Tv and Δ = w − v, the MacQueen bounds (Puterman, *Markov
/// Decision Processes*, §6.6.3, Theorem 6.6.3; MacQueen 1966) hold in every state:
///
///     w + γ/(1−γ) min Δ  ≤  V*  ≤  w + γ/(1−γ) max Δ,
///
/// and the policy π greedy with respect to v (T_π v = w) satisfies V* − v_π ≤ γ/(1−γ) sp(Δ)
/// (apply the same bounds to the single-policy operator T_π, whose backup of v is also w).
/// These hold for any v whatsoever, which is why every solver can certify its answer the same
/// way: value iteration after its last sweep, Gauss–Seidel and modified policy iteration
/// after one Jacobi backup of their iterate, policy iteration after its last improvement step.

#include <vector>

#include "mdp/solve/solution.hpp"

namespace mdp {

/// A bound ρ on the absolute rounding error of one computed backup (Tv)(s) = max_a [r(s,a) +
/// γ Σ P v] in any state: 1.01 (n + 3) u (max|r| + γ max|v|) with n the longest row and u the
/// unit roundoff (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.1).
double backup_rounding(const Mdp& m, const std::vector<double>& v);

/// Fills `value` (the midpoint), `lower`, `upper` and `error_bound` (the half-width) of `sol`
/// from the MacQueen bounds of the computed backup `w` ≈ Tv, widened by the rounding of the
/// backup (`rho`, from `backup_rounding`) and of the bound arithmetic. Requires γ < 1.
/// Returns the half-width. Terminal states get [0, 0].
double macqueen_certificate(const Mdp& m, const std::vector<double>& v,
                            const std::vector<double>& w, double rho, Solution& sol);

/// The certified half-width `macqueen_certificate` would give, without filling anything:
/// γ/(1−γ) sp(w − v)/2 plus the rounding allowance, which is also stored in `rounding` when it
/// is not null (no epsilon below about twice that can ever be certified).
double macqueen_half_width(const Mdp& m, const std::vector<double>& v, const std::vector<double>& w,
                           double rho, double* rounding = nullptr);

// ---- the formulas themselves, for callers that hold the model in pieces --------------------
// A distributed solver (lib/mdp/distributed) owns a block of states per process: it forms the
// extremes below from its block, combines them with global max/min reductions, and then
// certifies with exactly these functions, so its bound is the serial bound.

/// The extremes of Δ = w − v that the MacQueen bounds need, over every state (a terminal
/// state holds 0 in both v and w, so it counts as Δ = 0, as in `macqueen_certificate`).
struct BackupExtremes {
  double lo;             ///< min Δ (+∞ when there is no state)
  double hi;             ///< max Δ (−∞ when there is no state)
  double max_abs_delta;  ///< max |Δ|
  double max_abs_w;      ///< max |w|
};

/// The extremes of `w − v` over the `n` entries given.
BackupExtremes backup_extremes(const double* v, const double* w, std::size_t n);

/// `backup_rounding` from its ingredients: the longest row (nonzeros), max |r(s,a)|, γ and
/// max |v|, each of them a global maximum.
double backup_rounding_bound(NonzeroIndex longest_row, double max_abs_reward, double gamma,
                             double max_abs_value);

/// The certified interval of every state from the global extremes of one backup w = Tv:
/// lower(s) = w(s) + `lower_shift`, upper(s) = w(s) + `upper_shift`, value(s) = w(s) +
/// `value_shift`; `half_width` is the certified error bound (rounding included).
struct MacqueenShifts {
  double lower_shift;  ///< γ/(1−γ) min Δ − slack
  double upper_shift;  ///< γ/(1−γ) max Δ + slack
  double value_shift;  ///< γ/(1−γ) (min Δ + max Δ)/2
  double half_width;   ///< γ/(1−γ) sp(Δ)/2 + slack
  double slack;        ///< the rounding allowance included in `half_width`
};

/// The MacQueen shifts for discount `gamma` < 1, backup rounding `rho` and global extremes `x`.
MacqueenShifts macqueen_shifts(double gamma, double rho, const BackupExtremes& x);

}  // namespace mdp
