#pragma once
/// @file
/// Learned afterstate values as a text file (`mdplab learn --algo td0-afterstate --save FILE`),
/// read back by `mdplab play tic-tac-toe --against learned:FILE`.
///
/// The format: `#` comment lines, then one afterstate per line, its name (a board such as
/// `x...o....`) and its value, separated by a space.

#include <map>
#include <string>
#include <vector>

#include "mdp/env/afterstate_environment.hpp"
#include "mdp/model/mdp.hpp"

namespace mdp::lab {

/// The file's text for the values `q` (one per row of `m`, as a learner's `action_values()` on
/// the model's environment: W of each row's afterstate) under `map`, headed by `comment`.
/// Afterstates no row of the model reaches are not written.
std::string afterstate_values_text(const Mdp& m, const AfterstateMap& map,
                                   const std::vector<double>& q, const std::string& comment);

/// Reads a file written by `afterstate_values_text`: name → value. Throws `ParseError`
/// (file:line) for a malformed line or a name given twice, `InvalidArgument` when the file
/// cannot be read or holds no value.
std::map<std::string, double> read_afterstate_values(const std::string& path);

}  // namespace mdp::lab
