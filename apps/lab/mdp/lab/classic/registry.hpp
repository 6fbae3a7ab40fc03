#pragma once
/// @file
/// The named experiments: each reproduces one of Sutton & Barto's classic figures with the
/// book's settings and returns its numbers beside the published ones. `mdplab experiment NAME`
/// runs them; other parts of mdplab (the pendulum's cart-pole study) add theirs with
/// `register_classic_experiment`.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/lab/classic/report.hpp"

namespace mdp::classic {

/// One published reference number, as listed without running the experiment.
struct PublishedValue {
  std::string quantity;  ///< what it is ("Sarsa's sum of rewards per episode")
  std::string value;     ///< the number or statement ("about −25", "0.16")
  std::string kind;      ///< "exact", "text" (a statement of the book) or "reading" (of a figure)
  std::string source;    ///< where, with the reading precision ("Example 6.6 graph, ±5")
};

/// A named experiment.
struct ExperimentInfo {
  std::string name;         ///< the command-line name (`td-vs-mc`)
  std::string title;        ///< a human title
  std::string source;       ///< the book's example and figure
  std::string description;  ///< a paragraph: what is run and what the figure shows
  /// Independent runs per configuration by default (the book's count, or what runs in
  /// reasonable time); 0 for the deterministic dynamic-programming experiments.
  int default_runs = 0;
  /// Roughly how long the default run takes on 2 idle cores (documentation, not a promise).
  std::string typical_time;
  /// The published reference numbers its checks compare with.
  std::vector<PublishedValue> published;
  /// Runs the experiment. Throws `InvalidArgument` for bad options.
  std::function<Result(const RunOptions&)> run;
};

/// The header of a result of `info`: its name and title, the full `source` (the book's section
/// as a reader cites it), the runs per configuration and the seed.
Result start_result(const ExperimentInfo& info, std::string source, int runs, std::uint64_t seed);

/// Every named experiment, in the order of the book.
const std::vector<ExperimentInfo>& classic_experiments();

/// The experiment called `name`; throws `InvalidArgument` listing the known names if unknown.
const ExperimentInfo& find_classic_experiment(std::string_view name);

/// Adds an experiment (e.g. from a part of mdplab above this library). Throws
/// `InvalidArgument` if the name is taken or empty, or it has no run function.
void register_classic_experiment(ExperimentInfo info);

/// Checks the run count of `options` and returns the one to use (`default_runs` when 0).
/// Throws `InvalidArgument` when it is negative, or positive for an experiment without runs.
int resolve_runs(const RunOptions& options, int default_runs, std::string_view name);

}  // namespace mdp::classic
