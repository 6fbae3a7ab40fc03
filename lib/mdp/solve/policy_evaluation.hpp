#pragma once
/// @file
/// Exact evaluation of a stationary policy: v_π solves (I − γP_π) v = r_π
/// (Puterman, *Markov Decision Processes*, §6.1, Theorem 6.1.1; Sutton & Barto 2nd ed. §4.1,
/// eq. 4.4), with a certified bound on the error of the returned values.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/model/policy.hpp"
#include "mdp/solve/blocked_sweep.hpp"
#include "mdp/solve/policy_system.hpp"

namespace mdp {

/// The linear solver of `evaluate_policy`.
enum class EvaluationMethod {
  /// Direct for systems of at most 200 states, or of at most 5·10⁵ nonzeros when UMFPACK's
  /// symbolic analysis predicts a cheap factorisation (at most about 2·10⁹ flops and 1 GB);
  /// iterative otherwise (models too large to analyse, or whose sparsity pattern fills in, as
  /// random graphs do: 10⁴ random states already cost 7·10¹⁰ flops to factorise).
  automatic,
  /// Sparse LU factorisation with UMFPACK (Eigen's `UmfPackLU`), plus iterative refinement.
  direct,
  /// Jacobi-preconditioned BiCGSTAB, matrix-free (P_π is never assembled), with iterative
  /// refinement. When the policy's rows are at most half of the model's (several actions
  /// per state) and the layout is `automatic`, they are first copied out of the model into one
  /// contiguous array (`CompactRows`, 12 bytes per nonzero), which the products and the
  /// certified residuals then stream; the same terms in the same order, so the same bits.
  iterative
};

/// How `evaluate_policy` solves the linear system, and how accurately.
struct EvaluationOptions {
  /// The linear solver.
  EvaluationMethod method = EvaluationMethod::automatic;
  /// Iterative method only: iterate until `error_bound` ≤ `tolerance` (the direct method is
  /// as accurate as double precision allows whatever this is).
  double tolerance = 1e-10;
  /// Iterative method only: the cap on BiCGSTAB iterations; reaching it throws `SolverError`
  /// with the bound achieved.
  std::int64_t max_iterations = 100'000;
  /// Iterative method only: a starting guess (for instance the previous policy's values in
  /// policy iteration); empty for none.
  std::span<const double> initial_guess;
  /// Iterative method only: the layout of BiCGSTAB's products with P_π (see blocked_sweep.hpp;
  /// a blocked layout is built once per evaluation). The
  /// certified residual is computed unblocked either way.
  SweepBlocking sweep;
};

/// The value of a policy, with a certified bound on its error.
struct Evaluation {
  std::vector<double> value;                           ///< v_π per state (0 in terminal states)
  EvaluationMethod method = EvaluationMethod::direct;  ///< the solver used: direct or iterative
  /// Guaranteed bound on max_s |value(s) − v_π(s)|, accounting for rounding: `residual` ×
  /// `inverse_norm` (the residual r_π − (I − γP_π)v bounds the error through
  /// ‖(I − γP_π)⁻¹‖∞, which equals the largest expected discounted number of steps before
  /// termination because the inverse is non-negative).
  double error_bound = 0.0;
  std::int64_t iterations = 0;  ///< BiCGSTAB iterations (iterative), refinement steps (direct)
  double seconds = 0.0;         ///< wall time of the evaluation
  double residual = 0.0;        ///< certified max_s |(r_π − (I − γP_π) value)_s|
  /// Certified upper bound on ‖(I − γP_π)⁻¹‖∞: 1/(1−γ), or tighter from the solution τ of
  /// (I − γP_π)τ = 1 (the expected discounted number of steps to termination); for γ = 1 it
  /// is the largest expected number of steps to termination.
  double inverse_norm = 0.0;
};

/// Evaluates a deterministic policy. With γ = 1 the policy must be proper (reach a terminal
/// state with probability 1 from every state); otherwise `SolverError` names a state from
/// which it never terminates. Throws `InvalidArgument` for an invalid policy.
Evaluation evaluate_policy(const Mdp& m, const Policy& policy,
                           const EvaluationOptions& options = {});

/// Evaluates a stochastic policy (π(a|s) per row), as `evaluate_policy` above.
Evaluation evaluate_policy(const Mdp& m, const StochasticPolicy& policy,
                           const EvaluationOptions& options = {});

/// Evaluates the policy of an already built system.
Evaluation evaluate_policy(const PolicySystem& system, const EvaluationOptions& options = {});

/// The name of a method: "automatic", "direct" or "iterative" (the spelling of the CLI's
/// `--evaluation` and of JSON output).
std::string to_string(EvaluationMethod method);

/// The method called `name` ("automatic" or "auto", "direct", "iterative"); throws
/// `InvalidArgument` listing the accepted names.
EvaluationMethod parse_evaluation_method(std::string_view name);

}  // namespace mdp
