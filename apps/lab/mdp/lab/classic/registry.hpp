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

/// Where a published reference comes from.
enum class PublishedKind {
  exact,   ///< printed by the book, or in closed form from its setting
  text,    ///< a statement of the book's text
  reading  ///< read off one of its figures, to a stated precision
};

/// The name of a kind: "exact", "text" or "reading".
std::string to_string(PublishedKind kind);

/// A number read off one of the book's figures, stated once: the experiment's published list
/// (`as_published`) and the statistical check that judges it both read this record.
struct FigureReading {
  std::string quantity;    ///< what it is ("Sarsa's sum of rewards per episode")
  double value = 0.0;      ///< the reading ("−25")
  double precision = 0.0;  ///< how far off the reading may be (± this)
  std::string source;      ///< the figure ("Example 6.6 graph")
  bool percent = false;    ///< a fraction the figure shows in percent (shown as "70%")
};

/// The precision of a reading as text: "±5", or "±8%" for a percentage.
std::string precision_text(const FigureReading& reading);

/// One published reference number, as listed without running the experiment.
struct PublishedValue {
  std::string quantity;                       ///< what it is ("Sarsa's sum of rewards per episode")
  std::string value;                          ///< the number or statement ("about −25", "0.16")
  PublishedKind kind = PublishedKind::exact;  ///< where it comes from
  std::string source;  ///< where, with the reading precision ("Example 6.6 graph, ±5")
};

/// The published-list entry of a reading: "about −25" (or "about 70%"), source
/// "Example 6.6 graph, ±5".
PublishedValue as_published(const FigureReading& reading);

/// The statistical check of a mean over runs against `reading` (its value and precision; see
/// `statistical_check`), sourced "<figure> (read ±p<note>)", e.g. "Figure 7.2 (read ±0.02)".
Check reading_check(std::string id, std::string quantity, const FigureReading& reading,
                    const Summary& measured, int book_runs, std::string_view note = "");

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

/// Checks the run count of `options` and returns the one to use (`default_runs` when absent).
/// Throws `InvalidArgument` when it is below 1, or given for an experiment without runs
/// (`default_runs` = 0).
int resolve_runs(const RunOptions& options, int default_runs, std::string_view name);

}  // namespace mdp::classic
