#include "mdp/solve/linear_programming.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mdp/model/error.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp {

LpResult solve_lp(const Mdp& m, const Policy* start_policy) {
  const StateIndex S = m.num_states();
  const double gamma = m.discount();
  // Columns: the non-terminal states.
  std::vector<int> column(static_cast<std::size_t>(S), -1);
  int ncols = 0;
  for (StateIndex s = 0; s < S; ++s)
    if (!m.is_terminal(s)) column[s] = ncols++;
  LpResult res;
  res.value.assign(static_cast<std::size_t>(S), 0.0);
  res.policy.assign(static_cast<std::size_t>(S), kNoRow);
  res.report.weights.assign(static_cast<std::size_t>(S), 0.0);
  res.report.occupancy.assign(static_cast<std::size_t>(m.num_rows()), 0.0);
  if (ncols == 0) return res;
  if (m.num_rows() > std::numeric_limits<int>::max() ||
      m.num_nonzeros() + m.num_rows() > std::numeric_limits<CoinBigIndex>::max())
    throw SolverError("the model is too large for the LP solver");
  const int nrows = static_cast<int>(m.num_rows());
  // Clp works to absolute tolerances (1e-10 here); with rewards of astronomical size it loses
  // all precision, and on values near the double range it aborts. Refuse before calling it.
  double max_reward = 0.0;
  for (double x : m.expected_rewards()) max_reward = std::max(max_reward, std::abs(x));
  constexpr double kLargestReward = 1e12;
  if (max_reward > kLargestReward) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", max_reward);
    throw SolverError(std::string("the LP solver (Clp) works to absolute tolerances and cannot "
                                  "handle expected rewards as large as ") +
                      buf + "; scale the rewards, or use vi, gs, pi or mpi");
  }

  // One constraint per state–action row: coefficient 1 − γP(s|s,a) on v_s and −γP(s'|s,a) on
  // each other successor; terminal successors drop out (v = 0).
  std::vector<CoinBigIndex> start(static_cast<std::size_t>(nrows) + 1, 0);
  std::vector<int> length(static_cast<std::size_t>(nrows), 0);
  std::vector<int> index;
  std::vector<double> element;
  index.reserve(static_cast<std::size_t>(m.num_nonzeros() + m.num_rows()));
  element.reserve(index.capacity());
  std::vector<double> rowlb(static_cast<std::size_t>(nrows));
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  const auto r = m.expected_rewards();
  for (StateIndex s = 0; s < S; ++s) {
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
      start[k] = static_cast<CoinBigIndex>(index.size());
      double self = 1.0;
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j) {
        const StateIndex t = next[j];
        if (t == s)
          self -= gamma * prob[j];
        else if (column[t] >= 0) {
          index.push_back(column[t]);
          element.push_back(-gamma * prob[j]);
        }
      }
      index.push_back(column[s]);
      element.push_back(self);
      length[k] = static_cast<int>(index.size() - static_cast<std::size_t>(start[k]));
      rowlb[k] = r[k];
    }
  }
  start[nrows] = static_cast<CoinBigIndex>(index.size());
  CoinPackedMatrix matrix(false, ncols, nrows, static_cast<CoinBigIndex>(index.size()),
                          element.data(), index.data(), start.data(), length.data());
  const double inf = COIN_DBL_MAX;
  std::vector<double> collb(static_cast<std::size_t>(ncols), -inf),
      colub(static_cast<std::size_t>(ncols), inf), obj(static_cast<std::size_t>(ncols)),
      rowub(static_cast<std::size_t>(nrows), inf);
  const double alpha = 1.0 / ncols;
  std::fill(obj.begin(), obj.end(), alpha);

  ClpSimplex lp;
  lp.setLogLevel(0);  // the library never prints
  lp.messageHandler()->setLogLevel(0);
  lp.loadProblem(matrix, collb.data(), colub.data(), obj.data(), rowlb.data(), rowub.data());
  lp.setOptimizationDirection(1.0);
  lp.setPrimalTolerance(1e-10);
  lp.setDualTolerance(1e-10);
  if (start_policy) {
    // The basis of a policy π: every v_s basic, the slack of π's row in each state at its
    // bound (the row tight), every other slack basic. Its basic solution is v_π, and its row
    // duals are π's discounted occupancy under α — non-negative, so the basis is dual
    // feasible and the dual simplex starts from it; each dual pivot brings one improving row
    // into the tight set (a single-switch policy-iteration step). From a near-optimal policy
    // only a few pivots remain, against one pivot per state from the all-slack basis.
    lp.createStatus();
    for (int j = 0; j < ncols; ++j) lp.setColumnStatus(j, ClpSimplex::basic);
    for (int k = 0; k < nrows; ++k) lp.setRowStatus(k, ClpSimplex::basic);
    for (StateIndex s = 0; s < S; ++s)
      if (column[s] >= 0 && (*start_policy)[s] != kNoRow)
        lp.setRowStatus(static_cast<int>((*start_policy)[s]), ClpSimplex::atLowerBound);
    res.report.warm_start = true;
  }
  lp.dual();
  if (!lp.isProvenOptimal()) {
    // A second attempt with the primal algorithm from where dual stopped.
    lp.primal(1);
  }
  if (!lp.isProvenOptimal())
    throw SolverError("Clp did not prove the LP optimal (status " + std::to_string(lp.status()) +
                      ", secondary status " + std::to_string(lp.secondaryStatus()) +
                      "); use another method");

  const double* v = lp.primalColumnSolution();
  const double* y = lp.dualRowSolution();
  for (StateIndex s = 0; s < S; ++s)
    if (column[s] >= 0) {
      res.value[s] = v[column[s]];
      res.report.weights[s] = alpha;
    }
  // Clp's row duals of a minimisation with ≥ rows are ≥ 0: the occupancy measure. Tiny
  // negative values are Clp's tolerance at work and are clipped.
  double dual_obj = 0.0;
  for (RowIndex k = 0; k < m.num_rows(); ++k) {
    const double x = std::max(0.0, y[k]);
    res.report.occupancy[k] = x;
    dual_obj += r[k] * x;
  }
  res.report.primal_objective = lp.objectiveValue();
  res.report.dual_objective = dual_obj;
  res.report.relative_duality_gap = std::abs(res.report.primal_objective - dual_obj) /
                                    std::max(1.0, std::abs(res.report.primal_objective));
  res.report.simplex_iterations = lp.numberIterations();

  // The flow equations Σ_a x(s,a) − γ Σ_{s',a} P(s|s',a) x(s',a) = α_s, and the policy.
  std::vector<double> flow(static_cast<std::size_t>(S), 0.0);
  for (StateIndex s = 0; s < S; ++s) {
    double best = -1.0;
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
      const double x = res.report.occupancy[k];
      flow[s] += x;
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
        flow[next[j]] -= gamma * prob[j] * x;
      if (x > best) {
        best = x;
        res.policy[s] = k;
      }
    }
  }
  double flow_res = 0.0;
  for (StateIndex s = 0; s < S; ++s)
    if (column[s] >= 0) flow_res = std::max(flow_res, std::abs(flow[s] - alpha));
  res.report.flow_residual = flow_res;
  return res;
}

Solution linear_programming(const Mdp& m, const SolveOptions& options) {
  if (!(m.discount() < 1.0))
    throw SolverError(
        "the LP solver needs a discount below 1 here; this model has discount 1 (use "
        "mdp::solve, which handles it)");
  Stopwatch clock;
  // The simplex's starting basis: the policy greedy with respect to a cheap value estimate
  // (value iteration to a loose tolerance, a few dozen sweeps — each costs one pass over the
  // nonzeros, where a simplex pivot on this LP costs a sparse LU update). See docs/solvers.md.
  Policy start;
  std::int64_t warm_sweeps = 0;
  {
    std::vector<double> v(static_cast<std::size_t>(m.num_states()), 0.0), next(v.size(), 0.0);
    Policy greedy(static_cast<std::size_t>(m.num_states()), kNoRow);
    double span_r = 0.0;
    {
      const auto r = m.expected_rewards();
      if (!r.empty()) {
        const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
        span_r = *hi - *lo;
      }
    }
    const double gamma = m.discount();
    // Stop when the span of the change certifies the greedy policy to within 1e-3 of the
    // reward span's scale, or after a budget of sweeps: any policy is a valid start, a
    // better one only saves pivots.
    const double target = 1e-3 * std::max(span_r, 1e-300) / (1.0 - gamma);
    const int budget = 200;
    for (int k = 0; k < budget; ++k) {
      bellman_sweep(m, v, next, greedy);
      ++warm_sweeps;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (std::size_t s = 0; s < v.size(); ++s) {
        const double d = next[s] - v[s];
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      v.swap(next);
      if ((hi - lo) * gamma / (1.0 - gamma) <= target) break;
    }
    start = std::move(greedy);
  }
  LpResult lp = solve_lp(m, &start);
  lp.report.warm_start_sweeps = warm_sweeps;
  SolveOptions polish = options;
  polish.observer = nullptr;  // the LP itself reports no iterations; keep the observer quiet
  Solution sol = policy_iteration(m, polish, &lp.policy);
  sol.method = SolveMethod::linear_programming;
  sol.polish_steps = sol.iterations;
  sol.iterations = lp.report.simplex_iterations + sol.polish_steps;
  double dev = 0.0;
  for (std::size_t s = 0; s < sol.value.size(); ++s)
    dev = std::max(dev, std::abs(lp.value[s] - sol.value[s]));
  lp.report.lp_value_deviation = dev;
  sol.lp = std::move(lp.report);
  sol.seconds = clock.seconds();
  if (options.observer) {
    IterationRecord rec;
    rec.iteration = sol.iterations;
    rec.bound = sol.error_bound;
    rec.seconds = sol.seconds;
    options.observer(rec);
  }
  return sol;
}

}  // namespace mdp
