#pragma once
/// @file
/// How far a learner's result is from the exact one: per-run errors, greedy-policy quality,
/// and summaries over runs.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "mdp/experiment/reference.hpp"
#include "mdp/experiment/run.hpp"

namespace mdp {

/// The errors of one run's final (or checkpoint) estimate against the exact reference.
struct RunMetrics {
  /// RMS error over non-terminal states (prediction: V − V^π) or over the rows of
  /// non-terminal states (control: Q − Q*).
  double rms_error = 0.0;
  /// Max error over the same entries.
  double max_error = 0.0;
  // Control only:
  /// Whether the greedy policy terminates (always true for γ < 1).
  bool greedy_proper = true;
  /// V^greedy(start) = Σ_s start(s)·V^greedy(s), evaluated exactly (when proper). Only the
  /// states reachable from the start under the greedy policy matter; elsewhere an optimal
  /// action is substituted before the evaluation, so that states the learner never saw do not
  /// make an otherwise terminating policy improper.
  double greedy_value = 0.0;
  /// V*(start) − V^greedy(start) ≥ 0 (up to the reference's bound); +∞ when improper.
  double greedy_value_gap = 0.0;
  /// Fraction of non-terminal states whose greedy action is one of the optimal ones.
  double optimal_action_fraction = 0.0;
  /// Whether the greedy action is optimal in every non-terminal state (ties allowed).
  bool greedy_optimal = false;
};

/// Evaluates estimates against `ref`, caching the exact value of each distinct greedy policy
/// (runs that agree cost one evaluation). Thread-safe: one evaluator may serve the checkpoint
/// callbacks of every run (evaluations run outside the cache's lock).
class MetricsEvaluator {
 public:
  /// An evaluator for model `m` and its reference (both must outlive it).
  MetricsEvaluator(const Mdp& m, const ExactReference& ref) : m_(&m), ref_(&ref) {}

  /// Metrics of a prediction estimate `v` (per state).
  RunMetrics prediction(std::span<const double> v) const;
  /// Metrics of a control estimate: `q` per row, `greedy` action position per state (-1 for
  /// terminal states), as `Learner::action_values` and `Learner::greedy_actions` give them.
  RunMetrics control(std::span<const double> q, std::span<const int> greedy);
  /// Metrics of a run record (prediction or control according to the reference).
  RunMetrics of(const RunRecord& run);
  /// Metrics of a learner's current estimate (e.g. at a checkpoint).
  RunMetrics of(const Learner& learner);

 private:
  const Mdp* m_;
  const ExactReference* ref_;
  std::mutex mutex_;
  std::map<Policy, std::optional<double>> cache_;
};

/// A mean over independent runs with its spread: the one statistics type of the comparisons,
/// the reports and the classic experiments' verdicts.
struct Summary {
  double mean = 0.0;    ///< sample mean
  double stddev = 0.0;  ///< sample standard deviation (n − 1 denominator; 0 when n < 2)
  double ci95 = 0.0;    ///< half-width of the 95% Student-t confidence interval of the mean
  std::size_t n = 0;    ///< number of values
  /// The standard error of the mean, s/√n (0 with no values).
  double standard_error() const noexcept;
};

/// The summary of `values` (a non-finite value makes the mean non-finite).
Summary summarize(std::span<const double> values);

/// The two-sided 95% quantile of Student's t distribution with `dof` degrees of freedom.
double student_t95(std::size_t dof) noexcept;

/// The metrics of every run of an experiment against a reference, summarised over runs.
struct MetricsSummary {
  std::vector<RunMetrics> per_run;  ///< one entry per run that began, in run order
  Summary rms_error;                ///< over runs
  Summary max_error;                ///< over runs
  /// Control: V*(start) − V^greedy(start) over the runs whose greedy policy terminates.
  Summary greedy_value_gap;
  Summary optimal_action_fraction;  ///< control: over runs
  int runs = 0;                     ///< runs that began
  int optimal_runs = 0;             ///< control: runs whose greedy policy is optimal everywhere
  int improper_runs = 0;            ///< control: runs whose greedy policy does not terminate
};

/// Evaluates every run of `result` that began against `ref` (on model `m`) and summarises.
MetricsSummary summarize_runs(const Mdp& m, const ExactReference& ref,
                              const ExperimentResult& result);

/// The greedy action most runs chose in each state (ties: the smallest position), -1 for
/// terminal states; runs that did not start are ignored.
std::vector<int> majority_greedy(const ExperimentResult& result);

/// The mean over the runs that began of each state's V.
std::vector<double> mean_state_values(const ExperimentResult& result);

/// The mean over the runs that began of each slot's Q (empty for prediction).
std::vector<double> mean_action_values(const ExperimentResult& result);

}  // namespace mdp
