#pragma once
/// @file
/// One entry point for every exact solver: `solve(m, SolveMethod::policy_iteration, options)`.

#include <string>
#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/solve/solution.hpp"

namespace mdp {

// clang-format off
/// Solves `m` exactly with `method` (its short name in the first column):
///
/// | method | algorithm                                                  | header                         |
/// |--------|------------------------------------------------------------|--------------------------------|
/// | vi     | value iteration (Jacobi), span stopping + MacQueen bounds   | value_iteration.hpp            |
/// | gs     | Gauss–Seidel value iteration, certified by a Jacobi backup  | gauss_seidel.hpp               |
/// | pi     | Howard's policy iteration, exact evaluation                 | policy_iteration.hpp           |
/// | mpi    | modified policy iteration (m = `options.mpi_sweeps`)        | modified_policy_iteration.hpp  |
/// | lp     | linear programming with Clp, certified by exact evaluation  | linear_programming.hpp         |
///
/// Discount-1 models go through `solve_total_reward` (ssp.hpp), transparently: zero-reward end
/// components are collapsed, divergent or non-terminating models are refused with a
/// `SolverError` naming a state, and the result is certified by exact policy evaluation.
/// With `options.compute_q` the result also holds Q per row.
// clang-format on
Solution solve(const Mdp& m, SolveMethod method, const SolveOptions& options = {});

/// The method `choose_method` picked for a model, and why (one sentence for the output).
struct MethodChoice {
  SolveMethod method = SolveMethod::modified_policy_iteration;  ///< the method picked
  std::string reason;  ///< why, with the model's numbers ("441 states: ...")
};

/// The method `solve --method auto` uses for `m` with `options` (ε and the MPI sweep count),
/// from the model's size, discount and rewards, following the measurements of
/// docs/performance.md:
/// - value iteration when the sweeps it needs, bounded a priori from γ, ε and the span of
///   the rewards (the span of the change contracts by γ per sweep), are no more than one MPI
///   iteration's sweeps — nothing for MPI's partial evaluations to save;
/// - policy iteration up to 10⁴ states: a handful of improvement steps, each an exact
///   evaluation that costs little at that size (56 ms for forest 10⁴);
/// - modified policy iteration otherwise: no factorisation, memory of a few vectors, and the
///   fewest sweeps on large models (4.5 s against PI's 17 s on random 10⁶; the only one of
///   the three to finish on the 1000×1000 slippery grid).
MethodChoice choose_method(const Mdp& m, const SolveOptions& options = {});

/// Every method of `solve`, in the table's order (the order a comparison of all runs them).
std::vector<SolveMethod> solver_methods();

/// A one-line description of `method` (for help texts).
std::string describe_method(SolveMethod method);

}  // namespace mdp
