#pragma once
/// @file
/// Bounded nonlinear least squares with NLopt, for system identification: fit the unknown
/// parameters θ of a simulator by minimising ½ Σ_i r_i(θ)² over its one-step prediction errors.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace mdp {

/// A least-squares problem: n parameters within bounds, m residuals.
struct LeastSquaresProblem {
  /// Parameter names (for reports and error messages); its size is n.
  std::vector<std::string> names;
  /// The starting guess (size n, within the bounds).
  std::vector<double> initial;
  /// Lower bounds (size n).
  std::vector<double> lower;
  /// Upper bounds (size n).
  std::vector<double> upper;
  /// Number of residuals m ≥ n.
  std::size_t num_residuals = 0;
  /// Writes r(θ) (size m) for parameters θ (size n). Called from the calling thread only, so it
  /// may parallelise internally.
  std::function<void(std::span<const double> theta, std::span<double> residuals)> residuals;
};

/// Options of `fit_least_squares`.
struct LeastSquaresOptions {
  /// An NLopt algorithm name without the `NLOPT_` prefix. Derivative-free local methods
  /// (`LN_BOBYQA`, the default; `LN_NELDERMEAD`, `LN_SBPLX`, `LN_COBYLA`) use the cost only;
  /// gradient-based ones (`LD_LBFGS`, `LD_SLSQP`, …) get the gradient Jᵀr with J from central
  /// differences.
  std::string algorithm = "LN_BOBYQA";
  double xtol_rel = 1e-10;  ///< stop when every parameter moves less than this, relatively
  double ftol_rel = 1e-15;  ///< stop when the cost improves less than this, relatively
  std::int64_t max_evaluations = 20000;  ///< cap on cost evaluations
};

/// The fit, with the curvature-based uncertainty of each parameter.
struct LeastSquaresFit {
  std::vector<double> theta;     ///< the minimiser found
  double cost = 0.0;             ///< ½ Σ r_i² at `theta`
  double rms = 0.0;              ///< sqrt(Σ r_i² / m)
  std::int64_t evaluations = 0;  ///< cost evaluations NLopt made (excluding the Jacobian below)
  std::string algorithm;         ///< the algorithm used
  std::string status;            ///< NLopt's stopping reason (`XTOL_REACHED`, …)
  /// Gauss–Newton standard errors sqrt(diag(s² (JᵀJ)⁻¹)), s² = Σ r²/(m − n), with J the
  /// residual Jacobian at `theta` by central differences. A large value relative to the
  /// parameter says the data barely determine it. Infinite where JᵀJ is singular.
  std::vector<double> standard_errors;
  /// The correlation matrix of the estimates (row-major n × n) from the same covariance:
  /// entries near ±1 mark combinations of parameters that the data cannot tell apart.
  std::vector<double> correlation;
};

/// Minimises ½ Σ r_i(θ)² within the bounds with NLopt. Throws `InvalidArgument` for
/// inconsistent sizes, a start outside the bounds, an unknown algorithm or a non-finite
/// residual at the start, and `SolverError` if NLopt fails outright.
LeastSquaresFit fit_least_squares(const LeastSquaresProblem& problem,
                                  const LeastSquaresOptions& options = {});

}  // namespace mdp
