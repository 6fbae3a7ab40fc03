#include "mdp/solve/backup_trace.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "mdp/model/error.hpp"
#include "mdp/solve/bounds.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/solve/value_iteration.hpp"

namespace mdp {

StateBackup trace_backup(const Mdp& m, const std::vector<double>& v, StateIndex s) {
  StateBackup b;
  b.state = s;
  if (m.is_terminal(s)) return b;
  const double gamma = m.discount();
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  const auto rew = m.rewards();
  double best = -std::numeric_limits<double>::infinity();
  for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
    ActionBackup a;
    a.row = k;
    a.expected_reward = m.expected_rewards()[k];
    // The same accumulation order as bellman_sweep, so that `q` is bit-for-bit the solver's.
    double acc = 0.0;
    for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j) {
      a.terms.push_back({next[j], prob[j], rew[j], v[next[j]]});
      acc += prob[j] * v[next[j]];
    }
    a.q = a.expected_reward + gamma * acc;
    if (a.q > best) {
      best = a.q;
      b.best_row = k;
    }
    b.actions.push_back(std::move(a));
  }
  b.value = best;
  return b;
}

ValueIterationTrace trace_value_iteration(const Mdp& m, const SolveOptions& options) {
  SolveOptions o = options;
  o.record_trace = true;
  ValueIterationTrace t;
  t.solution = value_iteration(m, o);
  const double gamma = m.discount();
  t.epsilon = o.epsilon;
  t.threshold = o.epsilon * (1.0 - gamma) / gamma;

  // Replay the solver's sweeps from v_0 = 0 with the function it uses.
  const auto S = static_cast<std::size_t>(m.num_states());
  std::vector<double> v(S, 0.0), w(S, 0.0);
  Policy greedy(S, kNoRow);
  for (std::int64_t n = 1; n <= t.solution.iterations; ++n) {
    ValueIterationSweep sw;
    sw.record = t.solution.trace.at(static_cast<std::size_t>(n - 1));
    sw.before = v;
    for (StateIndex s = 0; s < m.num_states(); ++s) sw.backups.push_back(trace_backup(m, v, s));
    bellman_sweep(m, v, w, greedy);
    sw.after = w;
    sw.delta_min = std::numeric_limits<double>::infinity();
    sw.delta_max = -sw.delta_min;
    for (std::size_t s = 0; s < S; ++s) {
      sw.delta_min = std::min(sw.delta_min, w[s] - v[s]);
      sw.delta_max = std::max(sw.delta_max, w[s] - v[s]);
    }
    sw.stops = sw.delta_max - sw.delta_min < t.threshold;
    t.sweeps.push_back(std::move(sw));
    std::swap(v, w);
  }
  if (!t.sweeps.empty()) {
    const auto& last = t.sweeps.back();
    macqueen_half_width(m, last.before, last.after, backup_rounding(m, last.after),
                        &t.rounding_allowance);
  }
  return t;
}

namespace {

std::vector<LinearEquation> policy_system_equations(const Mdp& m, const Policy& pi) {
  const double gamma = m.discount();
  std::vector<LinearEquation> eqs;
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    LinearEquation e;
    e.state = s;
    e.row = pi[static_cast<std::size_t>(s)];
    std::map<StateIndex, double> coef{{s, 1.0}};
    if (e.row != kNoRow) {
      e.rhs = m.expected_rewards()[e.row];
      for (NonzeroIndex j = m.nz_begin(e.row); j < m.nz_end(e.row); ++j)
        coef[m.next_states()[j]] -= gamma * m.probabilities()[j];
    }
    for (const auto& [col, c] : coef)
      if (c != 0.0) e.coefficients.emplace_back(col, c);
    eqs.push_back(std::move(e));
  }
  return eqs;
}

}  // namespace

PolicyIterationTrace trace_policy_iteration(const Mdp& m, const SolveOptions& options) {
  const double gamma = m.discount();
  if (!(gamma < 1.0))
    throw InvalidArgument(
        "the policy-iteration trace needs a discount below 1 (this model has discount 1)");
  SolveOptions o = options;
  o.record_trace = true;
  o.evaluation = EvaluationMethod::direct;
  PolicyIterationTrace t;
  t.solution = policy_iteration(m, o);

  // Replay: the same initial policy (greedy with respect to v = 0), exact evaluation, and
  // Howard's improvement with the solver's margin.
  const auto S = static_cast<std::size_t>(m.num_states());
  Policy pi(S, kNoRow);
  {
    std::vector<double> zero(S, 0.0), w(S, 0.0);
    bellman_sweep(m, zero, w, pi);
  }
  EvaluationOptions eo;
  eo.method = EvaluationMethod::direct;
  std::vector<double> w(S, 0.0);
  for (std::int64_t n = 1; n <= t.solution.iterations; ++n) {
    PolicyIterationStep step;
    step.iteration = n;
    step.record = t.solution.trace.at(static_cast<std::size_t>(n - 1));
    step.policy = pi;
    step.system = policy_system_equations(m, pi);
    step.evaluation = evaluate_policy(m, pi, eo);
    const std::vector<double>& v = step.evaluation.value;
    for (StateIndex s = 0; s < m.num_states(); ++s) step.backups.push_back(trace_backup(m, v, s));
    step.margin = 2.0 * backup_rounding(m, v) + 2.0 * gamma * step.evaluation.error_bound;
    improve_policy(m, v, pi, w, step.margin);
    step.improved = pi;
    for (std::size_t s = 0; s < S; ++s)
      if (step.improved[s] != step.policy[s]) step.changed.push_back(static_cast<StateIndex>(s));
    t.steps.push_back(std::move(step));
  }
  // The replay must end where the solver did: on the policy it certified.
  if (t.steps.empty() || t.steps.back().policy != t.solution.policy)
    throw std::logic_error("policy-iteration trace: the replay did not reproduce the solver");
  return t;
}

}  // namespace mdp
