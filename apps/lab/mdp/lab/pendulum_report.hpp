#pragma once
/// @file
/// A pendulum study as a document: the JSON of `mdplab pendulum --format json` (shared with
/// the pendulum section of the tour, so that both describe a study the same way) and its text.

#include <nlohmann/json.hpp>
#include <string>

#include "mdp/lab/pendulum_study.hpp"

namespace mdp::lab {

/// The whole study as `mdplab pendulum --format json` prints it.
nlohmann::json pendulum_result_json(const PendulumStudyResult& r);

/// The study as `mdplab pendulum` prints it; `options` are the options it ran with.
std::string pendulum_result_text(const PendulumStudyResult& r, const PendulumStudyOptions& options);

}  // namespace mdp::lab
