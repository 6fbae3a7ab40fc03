#pragma once
/// @file
/// The cart-pole study (cartpole_experiment.hpp) as a document: the JSON of
/// `mdplab experiment cartpole --format json` and its text.

#include <nlohmann/json.hpp>
#include <string>

#include "mdp/lab/cartpole_experiment.hpp"

namespace mdp::lab {

/// The result as JSON: the settings, and per configuration the curves and the summary.
nlohmann::json cartpole_result_json(const CartPoleExperimentResult& r);

/// The result as text: the settings and the summary table.
std::string cartpole_result_text(const CartPoleExperimentResult& r);

}  // namespace mdp::lab
