#pragma once
// What `mdplab learn` reports: the JSON document and the text summary of an experiment.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/lab/format.hpp"
#include "mdp/lab/model_source.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/learn/learner.hpp"

namespace mdp::lab {

/// Everything a report is made of (pointers to the command's own objects).
struct LearnReport {
  const LoadedModel* lm = nullptr;                ///< the model as loaded
  const mdp::Mdp* m = nullptr;                    ///< the model learnt (with --gamma applied)
  const mdp::AlgorithmInfo* info = nullptr;       ///< the algorithm
  const mdp::LearnerConfig* config = nullptr;     ///< its configuration
  const mdp::MdpEnvironment* env = nullptr;       ///< the environment (episode limit)
  const mdp::ExperimentResult* result = nullptr;  ///< the runs
  const mdp::ExactReference* ref = nullptr;       ///< the exact reference, if any
  const mdp::MetricsSummary* summary = nullptr;   ///< the metrics, when there is a reference
  std::vector<std::string> notes;                 ///< remarks for the user
  std::string policy_name;                        ///< prediction: the policy evaluated
  bool step_mode = false;                         ///< trained for a number of steps
  std::int64_t budget = 0;                        ///< episodes or steps per run
  std::uint64_t seed = 0;                         ///< the experiment's seed
  bool optimistic = false;  ///< the initial value exceeds every achievable return
  bool render = false;      ///< draw grid problems
};

/// A one-line description of the parameters the algorithm uses.
std::string learner_parameters_text(const mdp::LearnerConfig& c, const mdp::AlgorithmInfo& info,
                                    bool optimistic);

/// The JSON document of `mdplab learn --format json` (docs/learners.md lists the fields).
nlohmann::json learn_json(const LearnReport& report);

/// The text summary of `mdplab learn`; grids (when `report.render`) are drawn in `style`.
std::string learn_text(const LearnReport& report, const RenderStyle& style);

}  // namespace mdp::lab
