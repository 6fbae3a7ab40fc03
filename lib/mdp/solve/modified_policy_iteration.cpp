#include "mdp/solve/modified_policy_iteration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mdp/model/error.hpp"
#include "mdp/solve/bounds.hpp"
#include "mdp/solve/parallel.hpp"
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

void policy_sweep(const Mdp& m, const Policy& policy, const std::vector<double>& in,
                  std::vector<double>& out) {
  const StateIndex S = m.num_states();
  const double gamma = m.discount();
  const NonzeroIndex* nz = m.row_nonzeros().data();
  const StateIndex* next = m.next_states().data();
  const double* prob = m.probabilities().data();
  const double* r = m.expected_rewards().data();
  const double* x = in.data();
#pragma omp parallel for schedule(static) if (parallel_sweep(m))
  for (StateIndex s = 0; s < S; ++s) {
    const RowIndex k = policy[s];
    if (k == kNoRow) {
      out[s] = 0.0;
      continue;
    }
    // Only the policy's rows are read, so the next nonzeros in memory are mostly other
    // actions' and prefetching them (row_dot) would fetch lines this sweep never uses.
    double acc = 0.0;
    for (NonzeroIndex j = nz[k]; j < nz[k + 1]; ++j) acc += prob[j] * x[next[j]];
    out[s] = r[k] + gamma * acc;
  }
}

std::vector<double> mpi_initial_values(const Mdp& m) {
  // T v0 ≥ v0 for v0 = c·1 when c ≤ 0 and max_a r(s,a) ≥ (1−γ)c in every state (successors that
  // are terminal contribute 0 ≥ c).
  double worst_best = std::numeric_limits<double>::infinity();
  const auto r = m.expected_rewards();
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    double best = -std::numeric_limits<double>::infinity();
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) best = std::max(best, r[k]);
    worst_best = std::min(worst_best, best);
  }
  const double gamma = m.discount();
  double c = 0.0;
  if (std::isfinite(worst_best) && worst_best < 0.0 && gamma < 1.0) c = worst_best / (1.0 - gamma);
  std::vector<double> v = huge_page_vector(static_cast<std::size_t>(m.num_states()), c);
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (m.is_terminal(s)) v[s] = 0.0;
  return v;
}

Solution modified_policy_iteration(const Mdp& m, const SolveOptions& options) {
  const double gamma = m.discount();
  if (!(gamma < 1.0))
    throw SolverError(
        "modified policy iteration with a certified bound needs a discount below 1; this model "
        "has discount 1 (use mdp::solve, which handles it)");
  if (!(options.epsilon > 0.0))
    throw InvalidArgument("epsilon must be positive, got " + sci(options.epsilon));
  if (options.mpi_sweeps < 0)
    throw InvalidArgument("the number of partial-evaluation sweeps must be non-negative");
  const auto S = static_cast<std::size_t>(m.num_states());
  Stopwatch clock;
  Solution sol;
  sol.method = SolveMethod::modified_policy_iteration;
  std::vector<double> v = mpi_initial_values(m), w = huge_page_vector(S, 0.0),
                      u = huge_page_vector(S, 0.0);
  Policy greedy(S, kNoRow);
  const double c = gamma / (1.0 - gamma);
  for (std::int64_t n = 1;; ++n) {
    const auto changes = bellman_sweep(m, v, w, greedy);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
#pragma omp parallel for schedule(static) reduction(min   \
                                                    : lo) \
    reduction(max                                         \
              : hi) if (S >= static_cast <std::size_t>(kParallelVector))
    for (std::size_t s = 0; s < S; ++s) {
      const double d = w[s] - v[s];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    if (!std::isfinite(hi - lo))
      throw SolverError("modified policy iteration diverged at iteration " + std::to_string(n));
    IterationRecord rec;
    rec.iteration = n;
    rec.max_change = std::max(std::abs(lo), std::abs(hi));
    rec.span = hi - lo;
    rec.policy_changes = changes;
    rec.bound = c * rec.span / 2.0;
    rec.seconds = clock.seconds();
    const bool done = c * rec.span < options.epsilon;
    const bool stop = options.observer && !options.observer(rec);
    if (done || stop || n >= options.max_iterations) {
      const double bound = macqueen_certificate(m, v, w, backup_rounding(m, w), sol);
      rec.bound = bound;
      if (options.record_trace) sol.trace.push_back(rec);
      if (done && bound > options.epsilon)
        throw SolverError("epsilon " + sci(options.epsilon) +
                          " is below what double precision can certify for this model (about " +
                          sci(bound) + " at discount " + sci(gamma) + "); use a larger epsilon");
      if (!done && !stop)
        throw SolverError("modified policy iteration reached the iteration cap (" +
                              std::to_string(n) + " iterations) with error bound " + sci(bound) +
                              ", above epsilon " + sci(options.epsilon) +
                              "; raise max_iterations or epsilon",
                          {OptionField::max_iterations, OptionField::epsilon});
      sol.policy = greedy;
      sol.iterations = n;
      sol.partial = stop && !done;
      break;
    }
    if (options.record_trace) sol.trace.push_back(rec);
    // Partial evaluation of the greedy policy: v_{n+1} = T_π^m w.
    for (int k = 0; k < options.mpi_sweeps; ++k) {
      policy_sweep(m, greedy, w, u);
      std::swap(w, u);
    }
    std::swap(v, w);
  }
  sol.seconds = clock.seconds();
  return sol;
}

}  // namespace mdp
