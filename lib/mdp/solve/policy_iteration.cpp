#include "mdp/solve/policy_iteration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mdp/model/error.hpp"
#include "mdp/solve/bounds.hpp"
#include "mdp/solve/end_components.hpp"
#include "mdp/solve/parallel.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/row_dot.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp {

namespace {
std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}
}  // namespace

std::int64_t improve_policy(const Mdp& m, const std::vector<double>& v, Policy& policy,
                            std::vector<double>& backup, double margin) {
  const StateIndex S = m.num_states();
  const double gamma = m.discount();
  const RowIndex* rows = m.state_rows().data();
  const NonzeroIndex* nz = m.row_nonzeros().data();
  const StateIndex* next = m.next_states().data();
  const double* prob = m.probabilities().data();
  const double* r = m.expected_rewards().data();
  const double* x = v.data();
  const NonzeroIndex last = m.num_nonzeros() - 1;
  std::int64_t changes = 0;
#pragma omp parallel for schedule(static) reduction(+ : changes) if (parallel_sweep(m))
  for (StateIndex s = 0; s < S; ++s) {
    const RowIndex b = rows[s], e = rows[s + 1];
    if (b == e) {
      backup[s] = 0.0;
      continue;
    }
    double best = -std::numeric_limits<double>::infinity(), current = best;
    RowIndex best_row = b;
    for (RowIndex k = b; k < e; ++k) {
      const double q = r[k] + gamma * row_dot(prob, next, x, nz[k], nz[k + 1], last);
      if (q > best) {
        best = q;
        best_row = k;
      }
      if (k == policy[s]) current = q;
    }
    backup[s] = best;
    if (best > current + margin) {
      policy[s] = best_row;
      ++changes;
    }
  }
  return changes;
}

Solution policy_iteration(const Mdp& m, const SolveOptions& options, const Policy* initial) {
  if (!(options.epsilon > 0.0))
    throw InvalidArgument("epsilon must be positive, got " + sci(options.epsilon));
  const double gamma = m.discount();
  const auto S = static_cast<std::size_t>(m.num_states());
  Stopwatch clock;
  Solution sol;
  sol.method = SolveMethod::policy_iteration;
  Policy pi;
  if (initial) {
    validate_policy(m, *initial);
    pi = *initial;
  } else if (gamma < 1.0) {
    // The myopic policy: greedy with respect to v = 0.
    std::vector<double> zero(S, 0.0), w(S);
    pi.assign(S, kNoRow);
    bellman_sweep(m, zero, w, pi);
  } else {
    pi = proper_policy(m);
  }

  EvaluationOptions eo;
  eo.method = options.evaluation;
  // Inexact evaluation while far from the optimum (an iterative solver only): the tolerance
  // follows 1e-3 of the previous step's certified bound, never below `floor`, and drops to the
  // floor once the policy is stable. Every improvement still uses the margin of the bound the
  // evaluation actually certified, so no switch is spurious.
  double floor = options.epsilon / 4;
  double last_bound = 0.0;  // the first step: the scale max|r|/(1−γ) of the values
  if (gamma < 1.0)
    for (double r : m.expected_rewards())
      last_bound = std::max(last_bound, std::abs(r) / (1.0 - gamma));
  std::vector<double> prev(S, 0.0), w(S, 0.0);
  Evaluation ev;
  for (std::int64_t n = 1;; ++n) {
    eo.initial_guess = n > 1 ? std::span<const double>(prev) : std::span<const double>();
    eo.tolerance = std::max(floor, std::isfinite(last_bound) ? 1e-3 * last_bound : floor);
    ev = evaluate_policy(m, pi, eo);
    // The policies of one model fill in alike: keep the linear solver the first automatic
    // choice made rather than paying for UMFPACK's symbolic analysis at every step.
    if (eo.method == EvaluationMethod::automatic) eo.method = ev.method;
    const std::vector<double>& v = ev.value;
    const double rho = backup_rounding(m, v);
    const double margin = 2.0 * rho + 2.0 * gamma * ev.error_bound;
    const Policy before = pi;
    const auto changes = improve_policy(m, v, pi, w, margin);

    IterationRecord rec;
    rec.iteration = n;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t s = 0; s < S; ++s) {
      const double d = v[s] - prev[s];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    rec.max_change = std::max(std::abs(lo), std::abs(hi));
    rec.span = hi - lo;
    rec.policy_changes = changes;
    if (gamma < 1.0)
      rec.bound = std::max(macqueen_half_width(m, v, w, rho), ev.error_bound);
    else
      rec.bound = changes == 0 ? ev.error_bound : std::numeric_limits<double>::infinity();
    rec.seconds = clock.seconds();
    last_bound = rec.bound;
    prev = v;
    const bool stable = changes == 0;
    const bool stop = options.observer && !options.observer(rec);
    const bool capped = n >= options.max_iterations;
    if (!(stable || stop || capped)) {
      if (options.record_trace) sol.trace.push_back(rec);
      continue;
    }

    // Certify the policy we evaluated (`before`), whose value is v.
    sol.policy = before;
    sol.value = v;
    sol.lower.assign(S, 0.0);
    sol.upper.assign(S, 0.0);
    double bound = 0.0;
    if (gamma < 1.0) {
      Solution mac;
      macqueen_certificate(m, v, w, rho, mac);
      for (std::size_t s = 0; s < S; ++s) {
        if (m.is_terminal(static_cast<StateIndex>(s))) continue;
        sol.lower[s] = std::max(v[s] - ev.error_bound, mac.lower[s]);
        sol.upper[s] = mac.upper[s];
        bound = std::max({bound, v[s] - sol.lower[s], sol.upper[s] - v[s]});
      }
    } else {
      bound = stable ? ev.error_bound : std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < S; ++s) {
        if (m.is_terminal(static_cast<StateIndex>(s))) continue;
        sol.lower[s] = v[s] - bound;
        sol.upper[s] = v[s] + bound;
      }
    }
    rec.bound = bound;
    if (stable && !stop && bound > options.epsilon) {
      // An iterative evaluation can be made more accurate; a direct one cannot.
      if (ev.method == EvaluationMethod::iterative && eo.tolerance > floor) {
        last_bound = 0.0;  // re-evaluate the same policy at the floor
        if (options.record_trace) sol.trace.push_back(rec);
        if (!capped) continue;
      }
      if (ev.method == EvaluationMethod::iterative && ev.error_bound <= eo.tolerance &&
          floor > 1e-300) {
        floor = std::min(floor, ev.error_bound) / 100;
        last_bound = 0.0;
        if (options.record_trace) sol.trace.push_back(rec);
        if (!capped) continue;
      }
      throw SolverError("epsilon " + sci(options.epsilon) +
                        " is below what double precision can certify for this model with "
                        "policy iteration (about " +
                        sci(bound) + "); use a larger epsilon");
    }
    if (options.record_trace) sol.trace.push_back(rec);
    if (!stable && !stop)
      throw SolverError("policy iteration reached the iteration cap (" + std::to_string(n) +
                            " improvement steps) with error bound " + sci(bound) +
                            ", above epsilon " + sci(options.epsilon) + " (" +
                            std::to_string(changes) +
                            " states still changing); raise max_iterations",
                        {OptionField::max_iterations});
    sol.error_bound = bound;
    sol.iterations = n;
    sol.partial = !stable;
    break;
  }
  sol.evaluation_method = ev.method;
  if (gamma == 1.0) {
    TotalRewardReport report;
    report.max_expected_steps = ev.inverse_norm;
    sol.total_reward = std::move(report);
  }
  sol.seconds = clock.seconds();
  return sol;
}

}  // namespace mdp
