#include "mdp/solve/value_iteration.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "mdp/model/error.hpp"
#include "mdp/solve/blocked_apply.hpp"
#include "mdp/solve/bounds.hpp"
#include "mdp/solve/parallel.hpp"
#include "mdp/solve/row_dot.hpp"
#include "mdp/solve/sweep_threads.hpp"
#include "mdp/util/huge_pages.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp {

namespace {

// The discount with enough digits that 1 - 1e-9 does not print as 1.
std::string discount_text(double gamma) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", gamma);
  return buf;
}

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

std::int64_t bellman_sweep(const Mdp& m, const std::vector<double>& v, std::vector<double>& out,
                           Policy& greedy) {
  return bellman_sweep(m, v, out, greedy, parallel_sweep(m));
}

namespace {

// The Jacobi sweep's state loop. N > 0 for a model whose rows all have N nonzeros: row k's
// nonzeros start at k·N (computed, not loaded) and the inner product's trip count is a
// constant, so the compiler unrolls it. Uniform when every state also has the same number A of
// rows (uniform_rows, so N > 0 and no terminal state): state s's rows are s·A … s·A + A − 1, not
// loaded either. On random 10⁶ × 4 × 8 the two offset arrays are 40 MB of the 480 MB a sweep
// streams, and a dependent load in front of every row's gathers. Every instance adds the same
// terms in the same order.
template <int N, bool Uniform>
std::int64_t jacobi_states(const Mdp& m, const double* vin, std::vector<double>& out,
                           Policy& greedy, bool parallel) {
  static_assert(!Uniform || N > 0);
  const StateIndex S = m.num_states();
  const RowIndex A = Uniform ? m.uniform_rows() : 0;
  const double gamma = m.discount();
  const RowIndex* rows = m.state_rows().data();
  const NonzeroIndex* nz = m.row_nonzeros().data();
  const StateIndex* next = m.next_states().data();
  const double* prob = m.probabilities().data();
  const double* r = m.expected_rewards().data();
  const NonzeroIndex last = m.num_nonzeros() - 1;
  std::int64_t changes = 0;
#pragma omp parallel for schedule(static) reduction(+ : changes) if (parallel)
  for (StateIndex s = 0; s < S; ++s) {
    RowIndex b, e;
    if constexpr (Uniform) {
      b = static_cast<RowIndex>(s) * A;
      e = b + A;
    } else {
      b = rows[s];
      e = rows[s + 1];
      if (b == e) {
        out[s] = 0.0;
        continue;
      }
    }
    double best = -std::numeric_limits<double>::infinity();
    RowIndex best_row = b;
    // Whether every prefetch of this state's rows stays inside the model (no clamp needed).
    const bool inside = row_range<N>(nz, e - 1).second + kGatherPrefetch <= last + 1;
    for (RowIndex k = b; k < e; ++k) {
      const auto [j, j_end] = row_range<N>(nz, k);
      const double d = inside ? row_dot_inside(prob, next, vin, j, j_end)
                              : row_dot(prob, next, vin, j, j_end, last);
      const double q = r[k] + gamma * d;
      if (q > best) {
        best = q;
        best_row = k;
      }
    }
    out[s] = best;
    if (greedy[s] != best_row) {
      greedy[s] = best_row;
      ++changes;
    }
  }
  return changes;
}

}  // namespace

std::int64_t bellman_sweep(const Mdp& m, const std::vector<double>& v, std::vector<double>& out,
                           Policy& greedy, bool parallel) {
  // The unrolled kernel for the model's row length when there is one, with computed row
  // offsets when the rows per state are uniform too; else the general.
  const bool uniform = m.uniform_rows() > 0;
  return with_row_length(m.uniform_row_nonzeros(), [&](auto n) {
    constexpr int N = decltype(n)::value;
    if constexpr (N > 0)
      if (uniform) return jacobi_states<N, true>(m, v.data(), out, greedy, parallel);
    return jacobi_states<N, false>(m, v.data(), out, greedy, parallel);
  });
}

std::int64_t bellman_sweep(const Mdp& m, const BlockedRows& blocked, const std::vector<double>& v,
                           std::vector<double>& out, Policy& greedy) {
  return bellman_sweep(m, blocked, v, out, greedy, parallel_sweep(m));
}

std::int64_t bellman_sweep(const Mdp& m, const BlockedRows& blocked, const std::vector<double>& v,
                           std::vector<double>& out, Policy& greedy, bool parallel) {
  const double gamma = m.discount();
  const RowIndex* rows = m.state_rows().data();
  const double* r = m.expected_rewards().data();
  double* o = out.data();
  RowIndex* g = greedy.data();
  // Every row is an entry (BlockedRows::all_rows), so entry e is row e.
  return blocked.apply(
      v.data(), parallel,
      [&](StateIndex s0, StateIndex s1, std::size_t e0, const double* acc) -> std::int64_t {
        std::int64_t changes = 0;
        for (StateIndex s = s0; s < s1; ++s) {
          const RowIndex b = rows[s], e = rows[s + 1];
          if (b == e) {
            o[s] = 0.0;
            continue;
          }
          double best = -std::numeric_limits<double>::infinity();
          RowIndex best_row = b;
          for (RowIndex k = b; k < e; ++k) {
            const double q = r[k] + gamma * acc[static_cast<std::size_t>(k) - e0];
            if (q > best) {
              best = q;
              best_row = k;
            }
          }
          o[s] = best;
          if (g[s] != best_row) {
            g[s] = best_row;
            ++changes;
          }
        }
        return changes;
      });
}

Solution value_iteration(const Mdp& m, const SolveOptions& options,
                         const std::vector<double>* initial) {
  const double gamma = m.discount();
  if (!(gamma < 1.0))
    throw SolverError(
        "value iteration with a certified bound needs a discount below 1; this model has "
        "discount 1 (use the stochastic-shortest-path solver)");
  if (!(options.epsilon > 0.0))
    throw InvalidArgument("epsilon must be positive, got " + sci(options.epsilon));
  const auto S = static_cast<std::size_t>(m.num_states());

  Stopwatch clock;
  Solution sol;
  sol.method = SolveMethod::value_iteration;
  std::vector<double> v = huge_page_vector(S, 0.0), next = huge_page_vector(S, 0.0);
  if (initial) {
    if (initial->size() != S)
      throw InvalidArgument("the initial value vector has " + std::to_string(initial->size()) +
                            " entries for " + std::to_string(S) + " states");
    v = *initial;
    for (std::size_t s = 0; s < S; ++s)
      if (m.is_terminal(static_cast<StateIndex>(s))) v[s] = 0.0;
  }
  Policy greedy(S, kNoRow);
  const double threshold = options.epsilon * (1.0 - gamma) / gamma;
  const double factor = gamma / (1.0 - gamma);

  // Built once per solve; the sweeps below only read it.
  std::optional<BlockedRows> blocked;
  if (use_blocked_layout(options.sweep, m.num_nonzeros()))
    blocked.emplace(BlockedRows::all_rows(m, options.sweep));

  // Serial or parallel sweeps, measured as the solve runs (sweep_threads.hpp). Each sweep and
  // its span are timed together: both loops follow the same choice.
  // They start parallel when the team finds idle cores (read once; then the floor is lower).
  const std::int64_t work = m.num_nonzeros() + m.num_rows();
  const int team = omp_get_max_threads();
  const bool idle = options.threads == SweepThreads::automatic && team >= 2 &&
                    work >= kIdleParallelWork && cores_idle_for(team);
  AdaptiveSweeps schedule(work, options.threads, team, idle);
  for (std::int64_t n = 1;; ++n) {
    const bool parallel = schedule.parallel();
    const auto t0 = std::chrono::steady_clock::now();
    const auto changes = blocked ? bellman_sweep(m, *blocked, v, next, greedy, parallel)
                                 : bellman_sweep(m, v, next, greedy, parallel);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const bool parallel_span = parallel && S >= static_cast<std::size_t>(kParallelVector);
#pragma omp parallel for schedule(static) reduction(min : lo) reduction(max : hi) if (parallel_span)
    for (std::size_t s = 0; s < S; ++s) {
      const double d = next[s] - v[s];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    schedule.record(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const double span = hi - lo;
    IterationRecord rec;
    rec.iteration = n;
    rec.max_change = std::max(std::abs(lo), std::abs(hi));
    rec.span = span;
    rec.policy_changes = changes;
    rec.bound = factor * span / 2.0;
    rec.seconds = clock.seconds();
    if (options.record_trace) sol.trace.push_back(rec);
    // v_n is kept for the greedy policy's guarantee; v_{n+1} carries the bounds.
    std::swap(v, next);
    const bool done = span < threshold;
    bool stop = false;
    if (options.observer && !options.observer(rec)) stop = true;
    if (!std::isfinite(span))
      throw SolverError("value iteration diverged at sweep " + std::to_string(n) +
                        " (values are no longer finite)");
    if (done || stop || n >= options.max_iterations) {
      // The bounds assume exact arithmetic: widen them by the rounding of the last backup
      // (bounds.hpp), which is what limits how small an epsilon can be certified. The blocked
      // sweep sums each row's terms in another fixed order, still one term at a time from 0,
      // so the same bound holds: recursive summation of n terms errs by at most γ_n Σ|terms|
      // whatever their order (Higham §4.2), and backup_rounding charges exactly that.
      const double rho = backup_rounding(m, v);
      // v holds v_{n+1} = T v_n and next holds v_n after the swap above.
      const double bound = macqueen_certificate(m, next, v, rho, sol);
      rec.bound = bound;
      if (options.record_trace) sol.trace.back().bound = bound;
      if (done && bound > options.epsilon)
        throw SolverError("epsilon " + sci(options.epsilon) +
                          " is below what double precision can certify for this model (about " +
                          sci(bound) + " at discount " + discount_text(gamma) +
                          "); use a larger epsilon");
      if (!done && !stop)
        throw SolverError("value iteration reached the iteration cap (" + std::to_string(n) +
                              " sweeps) with error bound " + sci(bound) + ", above epsilon " +
                              sci(options.epsilon) + "; raise max_iterations or epsilon",
                          {OptionField::max_iterations, OptionField::epsilon});
      sol.policy = std::move(greedy);
      sol.iterations = n;
      sol.partial = stop && !done;
      break;
    }
  }
  sol.sweep_threads = schedule.report();
  sol.seconds = clock.seconds();
  return sol;
}

}  // namespace mdp
