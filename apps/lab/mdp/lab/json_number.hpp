#pragma once
/// @file
/// Numbers in the JSON documents: JSON has no infinity or NaN, so a number that is not finite
/// (an unbounded side of an interval, a quantity not measured) is written as null.

#include <cmath>
#include <nlohmann/json.hpp>

namespace mdp::lab {

/// `x` as JSON, or null when it is not finite.
inline nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace mdp::lab
