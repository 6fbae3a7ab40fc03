#include "mdp/experiment/metrics.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "mdp/model/error.hpp"

namespace mdp {

RunMetrics MetricsEvaluator::prediction(std::span<const double> v) const {
  const Mdp& m = *m_;
  RunMetrics r;
  double sq = 0.0;
  std::int64_t n = 0;
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    const double e = std::abs(v[s] - ref_->v[s]);
    sq += e * e;
    r.max_error = std::max(r.max_error, e);
    ++n;
  }
  r.rms_error = n > 0 ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  return r;
}

RunMetrics MetricsEvaluator::control(std::span<const double> q, std::span<const int> greedy) {
  const Mdp& m = *m_;
  RunMetrics r;
  double sq = 0.0;
  std::int64_t n = 0, optimal = 0, states = 0;
  Policy policy(static_cast<std::size_t>(m.num_states()), kNoRow);
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    ++states;
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
      const double e = std::abs(q[k] - ref_->q[k]);
      sq += e * e;
      r.max_error = std::max(r.max_error, e);
      ++n;
    }
    const RowIndex k = m.row_begin(s) + greedy[s];
    policy[s] = k;
    const auto& best = ref_->optimal_rows[s];
    optimal += std::find(best.begin(), best.end(), k) != best.end();
  }
  r.rms_error = n > 0 ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  // Only the states the greedy policy can reach from the start matter to its value there.
  // Elsewhere substitute an optimal action, so that a state the learner never visited (whose
  // arbitrary greedy action may loop forever when γ = 1) does not make the policy improper.
  std::vector<char> reached(static_cast<std::size_t>(m.num_states()), 0);
  std::vector<StateIndex> stack;
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (ref_->start[s] > 0.0) reached[s] = 1, stack.push_back(s);
  while (!stack.empty()) {
    const StateIndex s = stack.back();
    stack.pop_back();
    if (m.is_terminal(s)) continue;
    for (NonzeroIndex j = m.nz_begin(policy[s]); j < m.nz_end(policy[s]); ++j) {
      const StateIndex t = m.next_states()[j];
      if (!reached[t]) reached[t] = 1, stack.push_back(t);
    }
  }
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (!reached[s] && !m.is_terminal(s)) policy[s] = ref_->optimal_rows[s].front();
  r.optimal_action_fraction =
      states > 0 ? static_cast<double>(optimal) / static_cast<double>(states) : 1.0;
  r.greedy_optimal = optimal == states;
  std::optional<std::optional<double>> value;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(policy); it != cache_.end()) value = it->second;
  }
  if (!value) {
    value = policy_start_value(m, policy, ref_->start);
    std::lock_guard<std::mutex> lock(mutex_);
    cache_.emplace(policy, *value);
  }
  r.greedy_proper = value->has_value();
  if (r.greedy_proper) {
    r.greedy_value = **value;
    r.greedy_value_gap = ref_->start_value - r.greedy_value;
  } else {
    r.greedy_value = -std::numeric_limits<double>::infinity();
    r.greedy_value_gap = std::numeric_limits<double>::infinity();
  }
  return r;
}

RunMetrics MetricsEvaluator::of(const RunRecord& run) {
  if (ref_->kind == LearnerKind::prediction) return prediction(run.v);
  if (run.q.empty())
    throw InvalidArgument("a control reference needs a control learner's action values");
  return control(run.q, run.greedy);
}

RunMetrics MetricsEvaluator::of(const Learner& learner) {
  if (ref_->kind == LearnerKind::prediction) return prediction(learner.state_values());
  const std::vector<double> q = learner.action_values();
  if (q.empty())
    throw InvalidArgument("a control reference needs a control learner's action values");
  return control(q, learner.greedy_actions());
}

double student_t95(std::size_t dof) noexcept {
  // Two-sided 95% quantiles t_{0.975, dof} for dof = 1 .. 30.
  static constexpr double table[] = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof == 0) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return table[dof - 1];
  // Cornish–Fisher expansion around the normal quantile (error < 1e-4 beyond 30 dof).
  const double z = 1.959963984540054, d = static_cast<double>(dof);
  return z + (z * z * z + z) / (4 * d) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * d * d);
}

double Summary::standard_error() const noexcept {
  return n > 0 ? stddev / std::sqrt(static_cast<double>(n)) : 0.0;
}

Summary summarize(std::span<const double> values) {
  Summary s;
  s.n = values.size();
  if (s.n == 0) return s;
  for (double x : values) s.mean += x;
  s.mean /= static_cast<double>(s.n);
  if (s.n > 1 && std::isfinite(s.mean)) {
    double sq = 0.0;
    for (double x : values) sq += (x - s.mean) * (x - s.mean);
    s.stddev = std::sqrt(sq / static_cast<double>(s.n - 1));
    s.ci95 = student_t95(s.n - 1) * s.stddev / std::sqrt(static_cast<double>(s.n));
  }
  return s;
}

MetricsSummary summarize_runs(const Mdp& m, const ExactReference& ref,
                              const ExperimentResult& result) {
  MetricsEvaluator eval(m, ref);
  // A control run's metrics include an exact evaluation of its greedy policy (a linear solve
  // per run), which on a large model costs as much as the learning. The runs are evaluated on
  // the experiment's own number of threads, each into its own slot, so that `--threads` speeds
  // this part up too and the summary (gathered below in run order) does not depend on it.
  std::vector<RunMetrics> metrics(result.runs.size());
  {
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto worker = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < result.runs.size();) {
        if (!result.runs[i].started) continue;
        try {
          metrics[i] = eval.of(result.runs[i]);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    const std::size_t threads = std::max<std::size_t>(
        1, std::min(static_cast<std::size_t>(std::max(result.threads, 1)), result.runs.size()));
    // With the runs spread over the threads, each evaluation keeps to its own thread: the
    // solver's OpenMP loops would otherwise start a team per worker (a new thread's team size
    // is the process default, not the caller's), two or more threads per core.
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t)
      pool.emplace_back([&] {
        omp_set_num_threads(1);
        worker();
      });
    const int caller_team = omp_get_max_threads();
    if (threads > 1) omp_set_num_threads(1);
    worker();
    omp_set_num_threads(caller_team);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }
  MetricsSummary out;
  std::vector<double> rms, max, gaps, fractions;
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    if (!result.runs[i].started) continue;
    const RunMetrics& x = metrics[i];
    out.per_run.push_back(x);
    ++out.runs;
    rms.push_back(x.rms_error);
    max.push_back(x.max_error);
    if (ref.kind == LearnerKind::control) {
      out.optimal_runs += x.greedy_optimal;
      out.improper_runs += !x.greedy_proper;
      if (x.greedy_proper) gaps.push_back(x.greedy_value_gap);
      fractions.push_back(x.optimal_action_fraction);
    }
  }
  out.rms_error = summarize(rms);
  out.max_error = summarize(max);
  out.greedy_value_gap = summarize(gaps);
  out.optimal_action_fraction = summarize(fractions);
  return out;
}

std::vector<int> majority_greedy(const ExperimentResult& result) {
  const RunRecord* first = nullptr;
  for (const auto& r : result.runs)
    if (r.started) {
      first = &r;
      break;
    }
  if (!first || first->greedy.empty()) return {};
  const std::size_t S = first->greedy.size();
  std::vector<int> out(S, -1);
  std::vector<int> votes;
  for (std::size_t s = 0; s < S; ++s) {
    if (first->greedy[s] < 0) continue;
    votes.clear();
    for (const auto& r : result.runs) {
      if (!r.started) continue;
      const int a = r.greedy[s];
      if (a >= static_cast<int>(votes.size())) votes.resize(static_cast<std::size_t>(a) + 1, 0);
      ++votes[a];
    }
    out[s] = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
  }
  return out;
}

namespace {
std::vector<double> mean_of(const ExperimentResult& result,
                            const std::vector<double> RunRecord::*field) {
  std::vector<double> m;
  std::size_t n = 0;
  for (const auto& r : result.runs) {
    if (!r.started) continue;
    const auto& x = r.*field;
    if (m.empty()) m.assign(x.size(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) m[i] += x[i];
    ++n;
  }
  for (double& x : m) x /= static_cast<double>(n);
  return m;
}
}  // namespace

std::vector<double> mean_state_values(const ExperimentResult& result) {
  return mean_of(result, &RunRecord::v);
}

std::vector<double> mean_action_values(const ExperimentResult& result) {
  return mean_of(result, &RunRecord::q);
}

}  // namespace mdp
