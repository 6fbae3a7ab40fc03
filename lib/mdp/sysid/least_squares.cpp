#include "mdp/sysid/least_squares.hpp"

#include <Eigen/Dense>
#include <nlopt.hpp>

#include <cmath>
#include <limits>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

struct Objective {
  const LeastSquaresProblem* problem;
  std::vector<double> r, r_plus, r_minus, probe;
  std::int64_t evaluations = 0;

  double cost(std::span<const double> theta) {
    problem->residuals(theta, r);
    double sum = 0.0;
    for (double x : r) sum += x * x;
    return 0.5 * sum;
  }
};

// The step of the central differences for parameter x: relative, with an absolute floor.
double fd_step(double x) {
  return 1e-6 * std::max(1.0, std::abs(x));
}

// Central-difference Jacobian J (m × n) of the residuals at theta.
Eigen::MatrixXd jacobian(Objective& obj, const std::vector<double>& theta) {
  const std::size_t n = theta.size(), m = obj.problem->num_residuals;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  obj.probe = theta;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = fd_step(theta[j]);
    obj.probe[j] = theta[j] + h;
    obj.problem->residuals(obj.probe, obj.r_plus);
    obj.probe[j] = theta[j] - h;
    obj.problem->residuals(obj.probe, obj.r_minus);
    obj.probe[j] = theta[j];
    for (std::size_t i = 0; i < m; ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          (obj.r_plus[i] - obj.r_minus[i]) / (2.0 * h);
  }
  return J;
}

double nlopt_cost(const std::vector<double>& theta, std::vector<double>& grad, void* data) {
  auto& obj = *static_cast<Objective*>(data);
  ++obj.evaluations;
  const double c = obj.cost(theta);
  if (!grad.empty()) {
    // ∇(½‖r‖²) = Jᵀ r, with r evaluated at theta (kept in obj.r by cost()).
    const std::vector<double> r0 = obj.r;
    const Eigen::MatrixXd J = jacobian(obj, theta);
    const Eigen::Map<const Eigen::VectorXd> rv(r0.data(), static_cast<Eigen::Index>(r0.size()));
    const Eigen::VectorXd g = J.transpose() * rv;
    for (std::size_t j = 0; j < grad.size(); ++j) grad[j] = g(static_cast<Eigen::Index>(j));
  }
  return std::isfinite(c) ? c : std::numeric_limits<double>::max();
}

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    default:
      return "FAILURE";
  }
}

}  // namespace

LeastSquaresFit fit_least_squares(const LeastSquaresProblem& p, const LeastSquaresOptions& o) {
  const std::size_t n = p.names.size();
  if (n == 0) throw InvalidArgument("least squares needs at least one parameter");
  if (p.initial.size() != n || p.lower.size() != n || p.upper.size() != n)
    throw InvalidArgument("least squares: names, initial guess and bounds must have " +
                          std::to_string(n) + " entries each");
  if (p.num_residuals < n)
    throw InvalidArgument("least squares: " + std::to_string(p.num_residuals) +
                          " residuals cannot determine " + std::to_string(n) + " parameters");
  if (!p.residuals) throw InvalidArgument("least squares: no residual function");
  for (std::size_t j = 0; j < n; ++j)
    if (!(p.lower[j] <= p.initial[j] && p.initial[j] <= p.upper[j]))
      throw InvalidArgument("least squares: the initial value of '" + p.names[j] +
                            "' is outside its bounds");
  const nlopt_algorithm algo = nlopt_algorithm_from_string(o.algorithm.c_str());
  if (static_cast<int>(algo) < 0)
    throw InvalidArgument("unknown NLopt algorithm '" + o.algorithm +
                          "' (try LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX or LD_LBFGS)");

  Objective obj{&p,
                std::vector<double>(p.num_residuals),
                std::vector<double>(p.num_residuals),
                std::vector<double>(p.num_residuals),
                {},
                0};
  if (!std::isfinite(obj.cost(p.initial)))
    throw InvalidArgument("least squares: the residuals are not finite at the initial guess");

  nlopt::opt opt(static_cast<nlopt::algorithm>(algo), static_cast<unsigned>(n));
  opt.set_lower_bounds(p.lower);
  opt.set_upper_bounds(p.upper);
  opt.set_min_objective(nlopt_cost, &obj);
  opt.set_xtol_rel(o.xtol_rel);
  opt.set_ftol_rel(o.ftol_rel);
  opt.set_maxeval(static_cast<int>(o.max_evaluations));

  LeastSquaresFit fit;
  fit.algorithm = o.algorithm;
  fit.theta = p.initial;
  double best = 0.0;
  try {
    fit.status = result_name(opt.optimize(fit.theta, best));
  } catch (const nlopt::roundoff_limited&) {
    // The optimum is as good as floating point allows: NLopt still returns its best point.
    fit.status = "ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    throw SolverError(std::string("NLopt (") + o.algorithm + ") failed: " + e.what());
  }
  fit.evaluations = obj.evaluations;
  fit.cost = obj.cost(fit.theta);
  fit.rms = std::sqrt(2.0 * fit.cost / static_cast<double>(p.num_residuals));

  // Gauss–Newton covariance s²(JᵀJ)⁻¹ at the optimum.
  const Eigen::MatrixXd J = jacobian(obj, fit.theta);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  const double dof = static_cast<double>(p.num_residuals - n);
  const double s2 = dof > 0 ? 2.0 * fit.cost / dof : std::numeric_limits<double>::infinity();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  fit.standard_errors.assign(n, std::numeric_limits<double>::infinity());
  fit.correlation.assign(n * n, std::numeric_limits<double>::quiet_NaN());
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = s2 * lu.inverse();
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      fit.standard_errors[i] = std::sqrt(std::max(0.0, cov(ii, ii)));
      for (std::size_t j = 0; j < n; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        fit.correlation[i * n + j] = cov(ii, jj) / std::sqrt(cov(ii, ii) * cov(jj, jj));
      }
    }
  }
  return fit;
}

}  // namespace mdp
