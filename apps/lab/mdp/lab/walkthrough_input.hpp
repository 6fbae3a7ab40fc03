#pragma once
// The experience the prediction walkthroughs read: episodes and transitions, from the command
// line or a file, with line-numbered errors.
//
// Format (one episode or transition per line of a file, or per command-line argument):
//
//   episode     S0,R1,S1,R2,...,S(T-1),RT     state, reward, state, reward, ..., reward
//   transition  S,R,S'                         (td0 only) S' may be `terminal`
//
// - Fields are separated by commas; spaces and tabs around a field are ignored.
// - A state is any name that is not a number and not `terminal` (reserved for the end).
// - A reward is a decimal number with an optional sign: -2, +3, 0.5, 1e-3 (a Unicode minus
//   "−" is read as "-").
// - An episode has an even number of fields and ends with a reward: the episode ends in the
//   terminal state after it. `A,-2,B,+3,A,-2` is A →(−2) B →(+3) A →(−2) terminal.
// - In a file, blank lines are skipped and `#` starts a comment to the end of the line.
// - States are numbered by their first appearance, over all lines.

#include <string>
#include <vector>

#include "mdp/env/trajectory_environment.hpp"
#include "mdp/learn/prediction_trace.hpp"

namespace mdp::lab {

/// Where each line came from (for error messages and the narration).
struct InputLine {
  std::string text;    ///< the line as given
  std::string origin;  ///< "FILE:LINE" or "argument N"
};

/// Parsed episodes.
struct EpisodeInput {
  std::vector<std::string> states;             ///< state names, by first appearance
  std::vector<mdp::RecordedEpisode> episodes;  ///< one per line
  std::vector<InputLine> lines;                ///< the source of each episode
};

/// Parsed TD(0) input: transitions (episodes are expanded into theirs).
struct TransitionInput {
  std::vector<std::string> states;       ///< state names, by first appearance
  std::vector<mdp::ObservedStep> steps;  ///< the transitions, in order
  std::vector<InputLine> lines;          ///< the source line of each transition
};

/// Reads episodes from `args` (command-line items) or `file` (exactly one of them non-empty;
/// `defaults` are used when both are empty). Throws `mdp::ParseError` (FILE:LINE: ...) for a
/// bad file line and `mdp::InvalidArgument` (argument N: ...) for a bad argument.
EpisodeInput read_episodes(const std::vector<std::string>& args, const std::string& file,
                           const std::vector<std::string>& defaults);

/// Reads TD(0) transitions (or episodes, expanded) the same way.
TransitionInput read_transitions(const std::vector<std::string>& args, const std::string& file,
                                 const std::vector<std::string>& defaults);

/// The format description shown by `--help`.
std::string input_format_help(bool transitions);

}  // namespace mdp::lab
