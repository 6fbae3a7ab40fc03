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

/// Every method of `solve`, in the table's order (the order a comparison of all runs them).
std::vector<SolveMethod> solver_methods();

/// A one-line description of `method` (for help texts).
std::string describe_method(SolveMethod method);

}  // namespace mdp
