#pragma once
/// @file
/// The walkthroughs' documents: a `Narration` is the text and the data of every step of one
/// narrated run (a sweep, an iteration, an episode, a transition), built from the traces the
/// library returns (backup_trace.hpp, prediction_trace.hpp, control_trace.hpp). This file
/// renders it as text or JSON; the front end decides where it goes (and whether it is paged).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mdp::lab {

/// One step of a narration (a sweep, an iteration, an episode, a transition, a time step).
struct NarrationStep {
  std::string text;     ///< what the text output shows for the step
  nlohmann::json data;  ///< the same numbers as data
};

/// A run of steps with its own heading (Sarsa's episode, then Q-learning's).
struct NarrationSection {
  std::string key;      ///< JSON key of the section ("sweeps", "sarsa", ...)
  std::string heading;  ///< text shown before the steps (may be empty)
  std::string noun;     ///< what a step is, plural ("sweeps", "steps"), for the "not shown" line
  std::vector<NarrationStep> steps;  ///< the steps
  std::string footer;                ///< text shown after the steps (may be empty)
  nlohmann::json summary;            ///< data shown in the footer (may be null)
};

/// A whole walkthrough.
struct Narration {
  std::string name;                        ///< the walkthrough's name ("value-iteration")
  std::string intro;                       ///< text before the sections
  nlohmann::json setup;                    ///< the setup as data (model, parameters, inputs)
  std::vector<NarrationSection> sections;  ///< the sections, in order
  std::string conclusion;                  ///< text after the sections
  nlohmann::json result;                   ///< the conclusion as data
};

/// A piece of the text of a narration, in order; a pager may pause after the steps.
struct NarrationChunk {
  std::string text;          ///< the text of the piece
  bool pause_after = false;  ///< true after a step (where an interactive reader pauses)
};

/// The text of `n` in pieces: the intro, each section's heading, its first `steps_limit` steps
/// (all when 0) and a line saying how many were left out, its footer, and the conclusion.
std::vector<NarrationChunk> narration_chunks(const Narration& n, std::int64_t steps_limit);

/// The text of `n`: the pieces of `narration_chunks` joined.
std::string narration_text(const Narration& n, std::int64_t steps_limit);

/// `n` as data: its setup, each section's first `steps_limit` steps (all when 0) with the
/// totals and its summary, and its result.
nlohmann::json narration_json(const Narration& n, std::int64_t steps_limit);

}  // namespace mdp::lab
