#pragma once
// The fourth section of `mdplab tour`: the pendulum on a cart, where there is no P to
// read, only a simulator. Tabular models are learned from the simulator with N samples per
// (cell, force), each solved exactly and its greedy policy flown on the true noisy simulator,
// beside Watkins's Q(λ) trained on the simulator directly — all through
// `mdp::lab::run_pendulum_study`, the same loop as `mdplab pendulum`.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mdp/lab/pendulum_study.hpp"
#include "mdp/lab/tour_text.hpp"

namespace mdp::lab {

/// What the pendulum section runs: the full tour, or the `--quick` one for tests.
struct TourPendulumSettings {
  bool quick = false;      ///< the small settings, for tests
  std::uint64_t seed = 0;  ///< the seed of every study
};

/// The section's numbers and the sentences written from them.
struct TourPendulum {
  mdp::lab::PendulumStudyOptions options;  ///< the settings of every study (but `samples`)
  std::vector<std::int64_t> samples;       ///< N of each learned model, ascending
  /// One study per N that ran (the last may be partial); the last one also trained Q(λ).
  std::vector<mdp::lab::PendulumStudyResult> studies;
  bool partial = false;               ///< interrupted
  std::vector<std::string> findings;  ///< computed from the numbers
  std::vector<std::string> deeper;    ///< real command lines that go further
};

/// Runs the section; `observer` gets each stage's progress and may stop it (Ctrl-C).
/// `has_command` says whether the tool has a subcommand (to point only at those that exist).
TourPendulum run_tour_pendulum(const TourPendulumSettings& settings,
                               const mdp::lab::StageObserver& observer,
                               const std::function<bool(const std::string&)>& has_command);

/// The section as the tour prints it (number `index` counts from 0).
std::string tour_pendulum_text(const TourPendulum& p, std::size_t index, const Style& style);

/// The section as the tour's `--format json` gives it.
nlohmann::json tour_pendulum_json(const TourPendulum& p);

}  // namespace mdp::lab
