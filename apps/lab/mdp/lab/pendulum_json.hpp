#pragma once
// The JSON document of `mdplab pendulum --format json`, shared with the pendulum section of
// `mdplab tour` so that both describe a pendulum study the same way.

#include <nlohmann/json.hpp>

#include "mdp/lab/pendulum_study.hpp"

namespace mdp::lab {

/// The whole study as `mdplab pendulum --format json` prints it.
nlohmann::json pendulum_result_json(const mdp::lab::PendulumStudyResult& r);

}  // namespace mdp::lab
