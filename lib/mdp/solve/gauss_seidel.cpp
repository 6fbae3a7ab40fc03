#include "mdp/solve/gauss_seidel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mdp/model/error.hpp"
#include "mdp/solve/bounds.hpp"
#include "mdp/solve/row_dot.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "mdp/util/huge_pages.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp {

namespace {
std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}
}  // namespace

namespace {

// The Gauss-Seidel state loop, with the offsets of jacobi_states (value_iteration.cpp): N > 0
// for rows of N nonzeros (at k·N, the product unrolled), Uniform for A rows in every state (at
// s·A). Every instance adds the same terms in the same order.
template <int N, bool Uniform>
std::int64_t gauss_seidel_states(const Mdp& m, std::vector<double>& v, Policy& greedy,
                                 double& min_change, double& max_change) {
  static_assert(!Uniform || N > 0);
  const StateIndex S = m.num_states();
  const double gamma = m.discount();
  const RowIndex A = Uniform ? m.uniform_rows() : 0;
  const RowIndex* rows = m.state_rows().data();
  const NonzeroIndex* nz = m.row_nonzeros().data();
  const StateIndex* next = m.next_states().data();
  const double* prob = m.probabilities().data();
  const double* r = m.expected_rewards().data();
  double* val = v.data();
  const NonzeroIndex last = m.num_nonzeros() - 1;
  std::int64_t changes = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (StateIndex s = 0; s < S; ++s) {
    const RowIndex b = Uniform ? static_cast<RowIndex>(s) * A : rows[s];
    const RowIndex e = Uniform ? b + A : rows[s + 1];
    if (!Uniform && b == e) {
      lo = std::min(lo, -val[s]);
      hi = std::max(hi, -val[s]);
      val[s] = 0.0;
      continue;
    }
    double best = -std::numeric_limits<double>::infinity();
    RowIndex best_row = b;
    for (RowIndex k = b; k < e; ++k) {
      const auto [j, j_end] = row_range<N>(nz, k);
      const double q = r[k] + gamma * row_dot(prob, next, val, j, j_end, last);
      if (q > best) {
        best = q;
        best_row = k;
      }
    }
    const double d = best - val[s];
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    val[s] = best;
    if (greedy[s] != best_row) {
      greedy[s] = best_row;
      ++changes;
    }
  }
  min_change = lo;
  max_change = hi;
  return changes;
}

}  // namespace

std::int64_t gauss_seidel_sweep(const Mdp& m, std::vector<double>& v, Policy& greedy,
                                double& min_change, double& max_change) {
  const bool uniform = m.uniform_rows() > 0;
  return with_row_length(m.uniform_row_nonzeros(), [&](auto n) {
    constexpr int N = decltype(n)::value;
    if constexpr (N > 0)
      if (uniform) return gauss_seidel_states<N, true>(m, v, greedy, min_change, max_change);
    return gauss_seidel_states<N, false>(m, v, greedy, min_change, max_change);
  });
}

Solution gauss_seidel(const Mdp& m, const SolveOptions& options,
                      const std::vector<double>* initial) {
  const double gamma = m.discount();
  if (!(gamma < 1.0))
    throw SolverError(
        "Gauss-Seidel value iteration with a certified bound needs a discount below 1; this "
        "model has discount 1 (use mdp::solve, which handles it)");
  if (!(options.epsilon > 0.0))
    throw InvalidArgument("epsilon must be positive, got " + sci(options.epsilon));
  const auto S = static_cast<std::size_t>(m.num_states());
  Stopwatch clock;
  Solution sol;
  sol.method = SolveMethod::gauss_seidel;
  std::vector<double> v = huge_page_vector(S, 0.0), w = huge_page_vector(S, 0.0);
  if (initial) {
    if (initial->size() != S)
      throw InvalidArgument("the initial value vector has " + std::to_string(initial->size()) +
                            " entries for " + std::to_string(S) + " states");
    v = *initial;
  }
  Policy greedy(S, kNoRow), jacobi_greedy(S, kNoRow);
  const double c = gamma / (1.0 - gamma);
  std::int64_t next_check = 1, gap = 1;
  for (std::int64_t n = 1;; ++n) {
    double lo = 0.0, hi = 0.0;
    const auto changes = gauss_seidel_sweep(m, v, greedy, lo, hi);
    if (!std::isfinite(lo) || !std::isfinite(hi))
      throw SolverError("Gauss-Seidel value iteration diverged at sweep " + std::to_string(n));
    IterationRecord rec;
    rec.iteration = n;
    rec.max_change = std::max(std::abs(lo), std::abs(hi));
    rec.span = hi - lo;
    rec.policy_changes = changes;
    rec.bound = c * rec.max_change;  // the max-norm contraction bound of the Gauss–Seidel step
    rec.seconds = clock.seconds();
    const bool stop = options.observer && !options.observer(rec);
    const bool capped = n >= options.max_iterations;
    const bool trigger = c * rec.span < options.epsilon || rec.bound < options.epsilon / 2;
    if ((trigger && n >= next_check) || stop || capped) {
      // One Jacobi backup of the Gauss–Seidel iterate: the MacQueen bounds hold for any v.
      bellman_sweep(m, v, w, jacobi_greedy);
      const double rho = backup_rounding(m, w);
      double rounding = 0.0;
      const double half = macqueen_half_width(m, v, w, rho, &rounding);
      rec.bound = std::min(rec.bound, half);
      // The greedy policy is ε-optimal when γ/(1−γ) sp(Tv − v) < ε, i.e. half-width < ε/2.
      const bool certified = 2.0 * half < options.epsilon;
      if (!certified && !stop && 2.0 * rounding >= options.epsilon)
        throw SolverError("epsilon " + sci(options.epsilon) +
                          " is below what double precision can certify for this model (about " +
                          sci(2.0 * rounding) + " at discount " + sci(gamma) +
                          "); use a larger epsilon");
      if (certified || stop || capped) {
        if (options.record_trace) sol.trace.push_back(rec);
        if (!certified && !stop)
          throw SolverError("Gauss-Seidel value iteration reached the iteration cap (" +
                                std::to_string(n) + " sweeps) with error bound " + sci(half) +
                                ", above epsilon " + sci(options.epsilon) +
                                "; raise max_iterations or epsilon",
                            {OptionField::max_iterations, OptionField::epsilon});
        macqueen_certificate(m, v, w, rho, sol);
        sol.policy = jacobi_greedy;
        sol.iterations = n;
        sol.partial = !certified;
        break;
      }
      // Not yet: continue from the better iterate w = Tv and check again later.
      std::swap(v, w);
      gap = std::min<std::int64_t>(2 * gap, 16);
      next_check = n + gap;
    }
    if (options.record_trace) sol.trace.push_back(rec);
  }
  sol.seconds = clock.seconds();
  return sol;
}

}  // namespace mdp
