#pragma once
// The JSON document of `mdplab pendulum --format json`, shared with the pendulum section of
// `mdplab tour` so that both describe a pendulum study the same way.

#include <nlohmann/json.hpp>

#include "problems/pendulum_study.hpp"

namespace mdplab {

/// The whole study as `mdplab pendulum --format json` prints it.
nlohmann::json pendulum_result_json(const mdp::problems::PendulumStudyResult& r);

}  // namespace mdplab
