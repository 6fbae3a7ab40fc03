#pragma once
/// @file
/// The registry of continuous-observation tasks (`VectorEnvironment`s): cart-pole, mountain
/// car and the two pendulum tasks, each with its parameters declared once. A task is selected
/// with a spec `NAME[:key=value,...]` (`cartpole:max_steps=200`), as the finite problems are.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/env/vector_environment.hpp"
#include "mdp/util/parameters.hpp"

namespace mdp::problems {

/// One continuous task's entry.
struct ContinuousProblemInfo {
  std::string name;                       ///< the name used on the command line
  std::string description;                ///< one line, with the source
  std::vector<ParameterSpec> parameters;  ///< the accepted keys, with defaults
  /// Builds the task from checked parameters.
  std::function<std::unique_ptr<VectorEnvironment>(const ParameterSet&)> make;
};

/// Every continuous task, sorted by name.
const std::vector<ContinuousProblemInfo>& continuous_problems();

/// Whether `name` (without parameters) is a continuous task.
bool is_continuous_problem(std::string_view name);

/// The entry of continuous task `name`; throws `InvalidArgument` listing the known names.
const ContinuousProblemInfo& continuous_problem_info(std::string_view name);

/// Builds the task of a spec `NAME[:key=value,...]`. Throws `InvalidArgument` for an unknown
/// name (listing the known ones), an unknown key (listing the accepted ones) or a bad value.
std::unique_ptr<VectorEnvironment> make_vector_environment(std::string_view spec);

}  // namespace mdp::problems
