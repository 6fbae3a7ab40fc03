#pragma once
/// @file
/// The report of `mdplab learn` for an approximate learner on a continuous task: per run the
/// training episodes (return, length), the greedy evaluations (mean return with its 95%
/// interval on the true dynamics, mean length, success rate), environment steps, updates and
/// seconds; over runs the final greedy performance. As text and as JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mdp/env/vector_environment.hpp"
#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/vector_run.hpp"
#include "mdp/learn/vector_learner.hpp"

namespace mdp::lab {

/// Everything the report shows (pointers owned by the caller).
struct VectorLearnReport {
  std::string problem;                        ///< the task spec as given
  const VectorEnvironment* env = nullptr;     ///< the task
  const VectorAlgorithmInfo* info = nullptr;  ///< the algorithm
  ParameterValues settings;                   ///< the settings given (the rest: defaults)
  std::string features;                       ///< what the features are (may be empty)
  const VectorRunResult* result = nullptr;    ///< the runs
  std::uint64_t seed = 0;                     ///< --seed
  bool step_mode = false;                     ///< budget in steps
  std::int64_t budget = 0;                    ///< episodes or steps per run
  std::int64_t eval_every = 0;                ///< evaluation period (episodes)
  int eval_episodes = 0;                      ///< episodes per evaluation
  std::vector<std::string> notes;             ///< lines printed before the results
};

/// Over the runs that were evaluated at the end: the final greedy mean return, mean length
/// and the rates of termination and success (each a mean over runs with a 95% interval).
struct FinalGreedy {
  Summary mean_return;      ///< of the runs' last evaluation
  Summary mean_length;      ///< of the runs' last evaluation
  Summary terminated_rate;  ///< of the runs' last evaluation
  /// Of the runs' last evaluation, by the task's `termination_meaning()`; n = 0 and a NaN mean
  /// for a neutral task.
  Summary success_rate;
  int runs = 0;  ///< runs with an evaluation
};

/// The final-evaluation summary of `result`.
FinalGreedy final_greedy(const VectorRunResult& result);

/// The text report.
std::string vector_learn_text(const VectorLearnReport& report);

/// The JSON document (docs/approximation.md lists the fields).
nlohmann::json vector_learn_json(const VectorLearnReport& report);

}  // namespace mdp::lab
