#pragma once
/// @file
/// The catalogue of vector (approximate control) learners: every `VectorAlgorithmInfo`, in one
/// list that `mdplab learn`, `mdplab learners` and the run harness read. Adding a learner
/// family is one line in vector_catalogue.cpp.

#include <string_view>
#include <vector>

#include "mdp/learn/vector_learner.hpp"

namespace mdp {

/// Every vector learner: the linear ones (lib/mdp/learn/linear_control.hpp), then the rest.
const std::vector<VectorAlgorithmInfo>& vector_algorithms();

/// The entry named `name`, or null.
const VectorAlgorithmInfo* find_vector_algorithm(std::string_view name);

/// The entry named `name`; throws `InvalidArgument` listing the names otherwise.
const VectorAlgorithmInfo& vector_algorithm_info(std::string_view name);

/// Makes a learner of `info` for `env` from the values given (checked against its declared
/// parameters: an undeclared key is refused), drawing any initial weights from `init_rng`.
std::unique_ptr<VectorLearner> make_vector_learner(const VectorAlgorithmInfo& info,
                                                   const VectorEnvironment& env,
                                                   const ParameterValues& values, Rng& init_rng);

}  // namespace mdp
