#pragma once
/// @file
/// Where a model comes from — a Cassandra file or a problem of the library — and the model
/// read or built from it, with what its reader had to say.

#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/problems/registry.hpp"

namespace mdp::lab {

/// A model source: exactly one of `file` and `problem` is set.
struct ModelSource {
  std::string file;                  ///< a Cassandra .mdp/.pomdp file
  std::string problem;               ///< a problem spec `NAME[:key=value,...]`
  double file_row_tolerance = 1e-5;  ///< files: rows summing to within this of 1 are renormalised
  std::optional<double> discount;    ///< files: supplies or overrides the file's discount
  std::size_t max_memory_bytes = std::size_t{8} << 30;  ///< files: the reader's memory budget
};

/// A model ready to solve, with what the user should be told about how it was read.
struct LoadedModel {
  Mdp mdp;                                   ///< the model
  std::optional<problems::GridLayout> grid;  ///< layout, for grid problems
  std::vector<std::string> notes;            ///< warnings and remarks (file:line: ...)
  std::string source;                        ///< the file name or problem spec
  bool is_pomdp = false;                     ///< read from a POMDP file
  /// Games: the afterstate of each row (see `problems::Problem::afterstates`).
  std::shared_ptr<const AfterstateMap> afterstates{};
};

/// Reads or builds the model. Throws `InvalidArgument` unless exactly one source is given or
/// when a discount is given for a problem (a problem takes it as its `gamma` parameter), and
/// `mdp::Error` for a bad file or problem spec.
LoadedModel load_model(const ModelSource& source);

/// The notes as a JSON array of strings.
nlohmann::json notes_json(const LoadedModel& model);

}  // namespace mdp::lab
