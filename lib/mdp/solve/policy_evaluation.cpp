#include "mdp/solve/policy_evaluation.hpp"

#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "mdp/model/error.hpp"
#include "mdp/solve/blocked_apply.hpp"
#include "mdp/solve/parallel.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Automatic choice: always factorise tiny systems; never analyse large ones (the symbolic
// analysis of a random graph takes 0.8 s at 4·10⁵ nonzeros, 10 s at 1.2·10⁶ and minutes at
// 4·10⁶); in between, trust UMFPACK's own estimates of the factorisation's cost (upper bounds).
constexpr StateIndex kAlwaysDirectStates = 200;
constexpr std::size_t kAnalyseMaxNonzeros = 500'000;
constexpr double kDirectMaxFlops = 2e9;
constexpr double kDirectMaxBytes = 1e9;

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// UMFPACK's Info array (cost estimates of the symbolic analysis) is protected in Eigen.
class UmfPackLU : public Eigen::UmfPackLU<SparseMatrix> {
 public:
  UmfPackLU() { umfpackControl()(UMFPACK_PRL) = 0; }  // the library never prints
  double estimate(int field) const { return m_umfpackInfo(field); }
};

SparseMatrix build_matrix(const PolicySystem& sys) {
  const Mdp& m = sys.mdp();
  const StateIndex S = sys.size();
  const double g = sys.discount();
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(sys.nonzeros());
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  for (StateIndex s = 0; s < S; ++s) {
    t.emplace_back(s, s, 1.0);
    const auto [b, e] = sys.state_range(s);
    for (std::size_t i = b; i < e; ++i) {
      const RowIndex k = sys.rows()[i];
      const double w = sys.weights()[i];
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
        t.emplace_back(s, next[j], -g * w * prob[j]);
    }
  }
  SparseMatrix A(S, S);
  A.setFromTriplets(t.begin(), t.end());  // sums duplicates
  A.makeCompressed();
  return A;
}

// ‖(I − γP)⁻¹‖∞ = ‖τ‖∞ with τ = (I − γP)⁻¹ 1 because the inverse is non-negative (its Neumann
// series Σ (γP)^k has non-negative terms and converges: γ < 1, or a proper policy). With the
// computed τ̂ and a certified residual bound ρ of (I − γP)τ̂ = 1, τ − τ̂ = (I − γP)⁻¹ρ gives
// ‖τ‖ ≤ ‖τ̂‖ + ‖τ‖ρ, so ‖τ‖ ≤ ‖τ̂‖/(1 − ρ) when ρ < 1.
double inverse_norm_from(const std::vector<double>& tau, double rho, double gamma) {
  double tmax = 0.0;
  for (double x : tau) tmax = std::max(tmax, std::abs(x));
  const double from_tau = rho < 1.0 ? tmax / (1.0 - rho) : std::numeric_limits<double>::infinity();
  const double from_gamma =
      gamma < 1.0 ? 1.0 / (1.0 - gamma) : std::numeric_limits<double>::infinity();
  return std::min(from_tau, from_gamma) * (1.0 + 1e-15);
}

std::vector<double> ones_rhs(const PolicySystem& sys) {
  std::vector<double> b(static_cast<std::size_t>(sys.size()), 1.0);
  for (StateIndex s = 0; s < sys.size(); ++s)
    if (sys.mdp().is_terminal(s)) b[s] = 0.0;
  return b;
}

// ---- direct: UMFPACK with iterative refinement -------------------------------------------

// Solves A x = b and refines x while the certified residual shrinks (Higham §12.1: one or two
// steps of fixed-precision refinement make the LU solve componentwise backward stable).
double solve_refined(const UmfPackLU& lu, const PolicySystem& sys, const std::vector<double>& b,
                     bool ones, std::vector<double>& x, std::int64_t& steps) {
  const auto n = static_cast<Eigen::Index>(b.size());
  Eigen::Map<const Eigen::VectorXd> bv(b.data(), n);
  Eigen::VectorXd xv = lu.solve(bv);
  x.assign(xv.data(), xv.data() + n);
  std::vector<double> r(b.size()), trial(b.size());
  double bound = sys.residual_bound(x, &r, ones);
  for (int it = 0; it < 3 && std::isfinite(bound); ++it) {
    Eigen::Map<const Eigen::VectorXd> rv(r.data(), n);
    Eigen::VectorXd dx = lu.solve(rv);
    for (std::size_t s = 0; s < x.size(); ++s) trial[s] = x[s] + dx[static_cast<Eigen::Index>(s)];
    std::vector<double> r2(b.size());
    const double nb = sys.residual_bound(trial, &r2, ones);
    ++steps;
    if (!(nb < bound)) break;
    const bool small_gain = nb > 0.5 * bound;
    x.swap(trial);
    r.swap(r2);
    bound = nb;
    if (small_gain) break;
  }
  return bound;
}

// ---- iterative: Jacobi-preconditioned BiCGSTAB -------------------------------------------

// The product y = (I − γP_π) x of BiCGSTAB: `PolicySystem::multiply`, from the model or from
// a compact copy of the policy's rows (`CompactRows`), or the same arithmetic through a blocked
// layout of the policy's rows (entry i of state s is rows()[i], as in the system). The model's
// successors are strictly increasing in every row, so the blocked order of each row's terms is
// the model's order and all three give the same bits.
//
// Whether iterative evaluation copies the policy's rows out of the model: when they are at most
// half of it (`CompactRows::worthwhile`) and the layout is left automatic. The copy costs 12
// bytes per nonzero of P_π, at most half the model's own transition arrays, and one pass.
bool use_compact_rows(const PolicySystem& sys, SweepLayout layout) {
  return layout == SweepLayout::automatic && CompactRows::worthwhile(sys);
}

class PolicyProduct {
 public:
  PolicyProduct(const PolicySystem& sys, const BlockedRows* blocked,
                const CompactRows* compact = nullptr)
      : sys_(sys), blocked_(blocked), compact_(compact) {}
  void operator()(const double* x, double* y) const {
    if (!blocked_) {
      sys_.multiply(x, y, compact_);
      return;
    }
    const double g = sys_.discount();
    const double* w = sys_.weights().data();
    blocked_->apply(x, static_cast<std::int64_t>(sys_.nonzeros()) >= kParallelWork,
                    [&](StateIndex s0, StateIndex s1, std::size_t e0, const double* acc) {
                      for (StateIndex s = s0; s < s1; ++s) {
                        const auto [b, e] = sys_.state_range(s);
                        double a = 0.0;
                        for (std::size_t i = b; i < e; ++i) a += w[i] * acc[i - e0];
                        y[s] = x[s] - g * a;
                      }
                      return std::int64_t{0};
                    });
  }
  // The certified residual (`PolicySystem::residual_bound`), through the compact copy if any.
  double residual_bound(const std::vector<double>& x, std::vector<double>* r, bool ones) const {
    return sys_.residual_bound(x, r, ones, compact_);
  }

 private:
  const PolicySystem& sys_;
  const BlockedRows* blocked_;
  const CompactRows* compact_;
};

// Dot products summed in fixed blocks, then block sums in order: the result is the same for
// every thread count (an OpenMP reduction would not be).
class Workspace {
 public:
  explicit Workspace(std::size_t n) : n_(n), partial_((n + kBlock - 1) / kBlock + 1) {}
  double dot(const double* a, const double* b) {
    const auto blocks = static_cast<std::int64_t>((n_ + kBlock - 1) / kBlock);
#pragma omp parallel for schedule(static) if (n_ >= static_cast <std::size_t>(kParallelVector))
    for (std::int64_t blk = 0; blk < blocks; ++blk) {
      const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n_, lo + kBlock);
      double acc = 0.0;
      for (std::size_t i = lo; i < hi; ++i) acc += a[i] * b[i];
      partial_[static_cast<std::size_t>(blk)] = acc;
    }
    double sum = 0.0;
    for (std::int64_t blk = 0; blk < blocks; ++blk) sum += partial_[static_cast<std::size_t>(blk)];
    return sum;
  }
  double max_abs(const double* a) const {
    double m = 0.0;
    const auto n = static_cast<std::int64_t>(n_);
#pragma omp parallel for schedule(static) \
    reduction(max                         \
              : m) if (n_ >= static_cast <std::size_t>(kParallelVector))
    for (std::int64_t i = 0; i < n; ++i)
      m = std::isnan(a[i]) ? std::numeric_limits<double>::infinity() : std::max(m, std::abs(a[i]));
    return m;
  }

 private:
  static constexpr std::size_t kBlock = 8192;
  std::size_t n_;
  std::vector<double> partial_;
};

// One run of BiCGSTAB (van der Vorst 1992; Saad, *Iterative Methods for Sparse Linear
// Systems*, Alg. 7.7, right-preconditioned by the diagonal) on A d = r0 from d = 0, until the
// recurrence residual is below `target` in max norm, a breakdown, or `budget` iterations.
// Returns the iterations used; `d` receives the correction.
std::int64_t bicgstab(const PolicySystem& sys, const PolicyProduct& multiply, Workspace& ws,
                      const std::vector<double>& r0, std::vector<double>& d, double target,
                      std::int64_t budget, std::vector<std::vector<double>>& tmp) {
  const std::size_t n = r0.size();
  const auto N = static_cast<std::int64_t>(n);
  auto& r = tmp[0];
  auto& rhat = tmp[1];
  auto& p = tmp[2];
  auto& v = tmp[3];
  auto& phat = tmp[4];
  auto& s = tmp[5];
  auto& shat = tmp[6];
  auto& t = tmp[7];
  const double* diag = sys.diagonal().data();
  std::fill(d.begin(), d.end(), 0.0);
  std::copy(r0.begin(), r0.end(), r.begin());
  std::copy(r0.begin(), r0.end(), rhat.begin());
  std::fill(p.begin(), p.end(), 0.0);
  std::fill(v.begin(), v.end(), 0.0);
  double rho_old = 1.0, alpha = 1.0, omega = 1.0;
  const double rhat_norm = std::sqrt(ws.dot(rhat.data(), rhat.data()));
  std::int64_t it = 0;
  for (; it < budget; ++it) {
    const double rho = ws.dot(rhat.data(), r.data());
    const double r_norm = std::sqrt(ws.dot(r.data(), r.data()));
    if (!(std::abs(rho) > 1e-30 * rhat_norm * r_norm)) break;  // breakdown: the caller restarts
    const double beta = (rho / rho_old) * (alpha / omega);
#pragma omp parallel for schedule(static) if (N >= kParallelVector)
    for (std::int64_t i = 0; i < N; ++i) {
      p[i] = r[i] + beta * (p[i] - omega * v[i]);
      phat[i] = p[i] / diag[i];
    }
    multiply(phat.data(), v.data());
    const double sigma = ws.dot(rhat.data(), v.data());
    if (!(sigma != 0.0) || !std::isfinite(sigma)) break;
    alpha = rho / sigma;
#pragma omp parallel for schedule(static) if (N >= kParallelVector)
    for (std::int64_t i = 0; i < N; ++i) {
      s[i] = r[i] - alpha * v[i];
      shat[i] = s[i] / diag[i];
    }
    if (ws.max_abs(s.data()) <= target) {
#pragma omp parallel for schedule(static) if (N >= kParallelVector)
      for (std::int64_t i = 0; i < N; ++i) d[i] += alpha * phat[i];
      return it + 1;
    }
    multiply(shat.data(), t.data());
    const double tt = ws.dot(t.data(), t.data());
    omega = tt > 0.0 ? ws.dot(t.data(), s.data()) / tt : 0.0;
#pragma omp parallel for schedule(static) if (N >= kParallelVector)
    for (std::int64_t i = 0; i < N; ++i) {
      d[i] += alpha * phat[i] + omega * shat[i];
      r[i] = s[i] - omega * t[i];
    }
    if (ws.max_abs(r.data()) <= target || omega == 0.0 || !std::isfinite(omega)) return it + 1;
    rho_old = rho;
  }
  return it;
}

// Richardson steps tried after each failed BiCGSTAB pass before BiCGSTAB is tried again.
constexpr int kRichardsonSteps = 1000;

struct IterativeResult {
  double bound;  // certified residual bound achieved
  std::int64_t iterations;
};

// Iterative refinement around BiCGSTAB: each pass solves for the correction of the current
// iterate from its true (recomputed) residual, so recurrence drift cannot fake convergence.
// Stops when the certified residual is ≤ `target`, when rounding alone keeps it above (the
// allowance dominates), or when three passes fail to halve it.
IterativeResult solve_iterative(const PolicySystem& sys, const PolicyProduct& multiply, bool ones,
                                std::vector<double>& x, double target,
                                std::int64_t max_iterations) {
  const std::size_t n = static_cast<std::size_t>(sys.size());
  Workspace ws(n);
  std::vector<std::vector<double>> tmp(8, std::vector<double>(n));
  std::vector<double> r(n), d(n);
  IterativeResult res{multiply.residual_bound(x, &r, ones), 0};
  int stalled = 0;
  while (res.bound > target) {
    const double computed = ws.max_abs(r.data());
    if (res.bound - computed > 0.5 * target) break;  // the rounding floor is above the target
    if (res.iterations >= max_iterations) break;
    const std::int64_t used =
        bicgstab(sys, multiply, ws, r, d, 0.25 * std::max(target - (res.bound - computed), 0.0),
                 max_iterations - res.iterations, tmp);
    res.iterations += std::max<std::int64_t>(used, 1);
    std::vector<double>& trial = tmp[0];
    for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + d[i];
    std::vector<double> r2(n);
    const double nb = multiply.residual_bound(trial, &r2, ones);  // infinite if trial has a NaN
    if (nb < res.bound) {
      x.swap(trial);
      r.swap(r2);
      stalled = nb > 0.5 * res.bound ? stalled + 1 : 0;
      res.bound = nb;
    } else {
      // BiCGSTAB broke down or diverged (on some large systems its correction is not even
      // finite). Fall back on Richardson steps x ← x + r = r_π + γ P_π x, policy evaluation by
      // successive approximation (Puterman §6.3), which contracts in the max norm whenever the
      // policy terminates or γ < 1; restarting BiCGSTAB from a better point then often works.
      bool progress = false;
      for (int k = 0; k < kRichardsonSteps && res.bound > target && res.iterations < max_iterations;
           ++k) {
        for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + r[i];
        const double rb = multiply.residual_bound(trial, &r2, ones);
        ++res.iterations;
        if (!(rb < res.bound)) break;
        x.swap(trial);
        r.swap(r2);
        res.bound = rb;
        progress = true;
      }
      stalled = progress ? 0 : stalled + 1;
    }
    if (stalled >= 3) break;
  }
  return res;
}

[[noreturn]] void improper(const PolicySystem& sys, StateIndex s) {
  const Mdp& m = sys.mdp();
  std::string what = "with discount 1 the policy never reaches a terminal state from state '" +
                     m.state_name(s) + "'";
  const auto [b, e] = sys.state_range(s);
  if (e - b == 1) what += " (where it takes action '" + m.row_action_name(sys.rows()[b]) + "')";
  throw SolverError(what +
                    ", so its total reward is not defined; use a policy that terminates or a "
                    "discount below 1");
}

}  // namespace

std::string to_string(EvaluationMethod method) {
  switch (method) {
    case EvaluationMethod::automatic:
      return "automatic";
    case EvaluationMethod::direct:
      return "direct";
    case EvaluationMethod::iterative:
      return "iterative";
  }
  return "?";
}

EvaluationMethod parse_evaluation_method(std::string_view name) {
  if (name == "automatic" || name == "auto") return EvaluationMethod::automatic;
  if (name == "direct") return EvaluationMethod::direct;
  if (name == "iterative") return EvaluationMethod::iterative;
  throw InvalidArgument("unknown evaluation method '" + std::string(name) +
                        "' (use automatic, direct or iterative)");
}

Evaluation evaluate_policy(const Mdp& m, const Policy& policy, const EvaluationOptions& options) {
  return evaluate_policy(PolicySystem(m, policy), options);
}

Evaluation evaluate_policy(const Mdp& m, const StochasticPolicy& policy,
                           const EvaluationOptions& options) {
  return evaluate_policy(PolicySystem(m, policy), options);
}

Evaluation evaluate_policy(const PolicySystem& sys, const EvaluationOptions& options) {
  Stopwatch clock;
  if (auto bad = sys.first_nonterminating_state()) improper(sys, *bad);
  const auto n = static_cast<std::size_t>(sys.size());
  const double gamma = sys.discount();
  Evaluation ev;
  using Method = EvaluationMethod;
  Method method = options.method;

  UmfPackLU lu;
  SparseMatrix A;
  bool factorised = false;
  if (method != Method::iterative) {
    const bool tiny = sys.size() <= kAlwaysDirectStates;
    if (method == Method::automatic && !tiny && sys.nonzeros() > kAnalyseMaxNonzeros) {
      method = Method::iterative;
    } else {
      A = build_matrix(sys);
      lu.analyzePattern(A);
      if (lu.info() != Eigen::Success) {
        if (method == Method::direct)
          throw SolverError("UMFPACK could not analyse the policy's linear system");
        method = Method::iterative;
      } else if (method == Method::automatic && !tiny) {
        const double flops = lu.estimate(UMFPACK_FLOPS_ESTIMATE);
        const double bytes =
            lu.estimate(UMFPACK_PEAK_MEMORY_ESTIMATE) * lu.estimate(UMFPACK_SIZE_OF_UNIT);
        method = flops <= kDirectMaxFlops && bytes <= kDirectMaxBytes ? Method::direct
                                                                      : Method::iterative;
      } else {
        method = Method::direct;
      }
      if (method == Method::direct) {
        lu.factorize(A);
        if (lu.info() != Eigen::Success) {
          if (options.method == Method::direct)
            throw SolverError(
                "UMFPACK could not factorise the policy's linear system (out of memory or "
                "numerically singular); use the iterative evaluation method");
          method = Method::iterative;
        } else {
          factorised = true;
        }
      }
    }
  }

  if (factorised) {
    ev.method = EvaluationMethod::direct;
    double rbound = solve_refined(lu, sys, sys.rhs(), false, ev.value, ev.iterations);
    std::vector<double> tau;
    std::int64_t unused = 0;
    const double rho = solve_refined(lu, sys, ones_rhs(sys), true, tau, unused);
    ev.inverse_norm = inverse_norm_from(tau, rho, gamma);
    if (!std::isfinite(ev.inverse_norm))
      throw SolverError(
          "the policy's linear system is too ill-conditioned to certify (the "
          "expected number of steps to termination cannot be bounded)");
    ev.residual = rbound;
  } else {
    ev.method = EvaluationMethod::iterative;
    // The blocked layout of P_π, built once for both solves below.
    std::optional<BlockedRows> blocked;
    if (use_blocked_layout(options.sweep, static_cast<std::int64_t>(sys.nonzeros()))) {
      std::vector<std::size_t> offsets(n + 1, 0);
      for (StateIndex s = 0; s < sys.size(); ++s) offsets[s + 1] = sys.state_range(s).second;
      blocked.emplace(sys.mdp(), sys.rows(), offsets, options.sweep.column_block,
                      options.sweep.row_block);
    }
    std::optional<CompactRows> compact;
    if (!blocked && use_compact_rows(sys, options.sweep.layout)) compact.emplace(sys);
    const PolicyProduct multiply(sys, blocked ? &*blocked : nullptr, compact ? &*compact : nullptr);
    // The norm of the inverse first: 1/(1−γ) when γ < 1, else from τ (needed to know how
    // small the residual must be).
    if (gamma < 1.0) {
      ev.inverse_norm = 1.0 / (1.0 - gamma) * (1.0 + 1e-15);
    } else {
      std::vector<double> tau(n, 0.0);
      auto tr = solve_iterative(sys, multiply, true, tau, 1e-3, options.max_iterations);
      ev.iterations += tr.iterations;
      ev.inverse_norm = inverse_norm_from(tau, tr.bound, gamma);
      if (!std::isfinite(ev.inverse_norm))
        throw SolverError(
            "iterative policy evaluation could not bound the expected number of "
            "steps to termination within " +
            std::to_string(options.max_iterations) + " iterations");
    }
    const auto& guess = options.initial_guess;
    if (guess.size() == n &&
        std::all_of(guess.begin(), guess.end(), [](double v) { return std::isfinite(v); })) {
      ev.value.assign(options.initial_guess.begin(), options.initial_guess.end());
      for (std::size_t s = 0; s < n; ++s)
        if (sys.mdp().is_terminal(static_cast<StateIndex>(s))) ev.value[s] = 0.0;
    } else {
      ev.value.assign(n, 0.0);
    }
    const double target = options.tolerance / ev.inverse_norm;
    auto vr = solve_iterative(sys, multiply, false, ev.value, target,
                              options.max_iterations - ev.iterations);
    ev.iterations += vr.iterations;
    ev.residual = vr.bound;
    if (vr.bound > target && ev.iterations >= options.max_iterations)
      throw SolverError("iterative policy evaluation reached its cap of " +
                        std::to_string(options.max_iterations) + " iterations with error bound " +
                        sci(vr.bound * ev.inverse_norm) + ", above the tolerance " +
                        sci(options.tolerance));
  }
  ev.error_bound = ev.residual * ev.inverse_norm;
  const bool finite =
      std::all_of(ev.value.begin(), ev.value.end(), [](double v) { return std::isfinite(v); });
  if (!finite || !std::isfinite(ev.error_bound))
    throw SolverError("policy evaluation failed: the values are not finite");
  ev.seconds = clock.seconds();
  return ev;
}

}  // namespace mdp
