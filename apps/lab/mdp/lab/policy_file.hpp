#pragma once
// Policies given on the command line: a name (uniform, first) or a policy file.
//
// Policy files (docs/solvers.md, "Policy files"): '#' starts a comment; blank lines are
// skipped. Either every line is positional — the action of the next state in order, `-` for a
// terminal state — or every line is keyed, `STATE: ACTION`, in any order (terminal states may be
// left out). Instead of one action, a line may give a distribution `ACTION=P ACTION=P ...`
// (probabilities summing to 1): the policy is then stochastic. Every error is a ParseError with
// the file and line.

#include <string>

#include "mdp/model/policy.hpp"

namespace mdp::lab {

/// A policy from the command line: deterministic unless some state has a distribution.
struct PolicyInput {
  bool stochastic = false;             ///< some state has a distribution
  mdp::Policy deterministic;           ///< the row per state (kNoRow where stochastic/terminal)
  mdp::StochasticPolicy distribution;  ///< π(a|s) per row (always filled)
  std::string description;             ///< what the user gave, for display
};

/// `uniform`, `first`, or a policy file for model `m` (throws mdp::ParseError for a bad file).
PolicyInput load_policy(const mdp::Mdp& m, const std::string& spec);

}  // namespace mdp::lab
