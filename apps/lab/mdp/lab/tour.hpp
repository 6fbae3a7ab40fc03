#pragma once
/// @file
/// The tour: the first thing a new user runs. Three classic problems, each solved exactly and
/// then learnt by model-free learners that are measured against the exact answer, and the
/// pendulum, whose exact solve is of a model learned from its simulator — with the commands
/// that go deeper.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "mdp/lab/tour_text.hpp"

namespace mdp::lab {

/// How the tour runs and is written.
struct TourOptions {
  bool quick = false;        ///< fewer runs and episodes (a few seconds)
  std::uint64_t seed = 0;    ///< the seed of every run
  int threads = 0;           ///< worker threads of the learners (0: one per core)
  Style style{false, true};  ///< colours and glyphs of the text
  /// Whether the front end offers command `name` (the tour points only at commands that
  /// exist); all do when unset.
  std::function<bool(const std::string& name)> has_command;
};

/// Progress of part `part` of the tour ("tour 2/4 gridworld"): `done` of `total` units of
/// `stage` (a count alone when `total` is 0). Returning false stops the tour (partial).
using TourProgress = std::function<bool(const std::string& part, const std::string& stage,
                                        std::int64_t done, std::int64_t total)>;

/// What the tour produced besides its text.
struct TourResult {
  bool partial = false;  ///< stopped early
  nlohmann::json json;   ///< the whole tour as data (`mdplab tour --format json`)
};

/// Runs the tour. Its text goes to `text_sink` piece by piece as each section is ready (when
/// set); the data is returned. Results depend on `seed` only, never on the thread count.
TourResult run_tour(const TourOptions& options, const TourProgress& progress = {},
                    const std::function<void(const std::string&)>& text_sink = {});

}  // namespace mdp::lab
