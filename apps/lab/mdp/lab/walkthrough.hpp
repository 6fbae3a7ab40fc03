#pragma once
/// @file
/// The walkthroughs' documents: a `Narration` is the text and the data of every step of one
/// narrated run (a sweep, an iteration, an episode, a transition), built from the traces the
/// library returns (backup_trace.hpp, prediction_trace.hpp, control_trace.hpp). This file
/// renders it as text or JSON; the front end decides where it goes (and whether it is paged).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mdp/model/types.hpp"
#include "mdp/problems/registry.hpp"

namespace mdp::lab {

/// What the step-through page (walkthrough_page.hpp) draws at one step: the algorithm's state
/// after the step, what the step updated and its computation. A walkthrough that fills it gets
/// a page with drawings; one that does not gets a page of its steps' text.
struct StepView {
  std::string title;  ///< one line naming the step ("Sweep 3", "t = 4: A → B")
  /// The state of the algorithm after the step: per column of `PageLayout::columns`, one value
  /// per state of `PageLayout::states` (NaN: no value yet). Column 0 is the heat map's.
  std::vector<std::vector<double>> values;
  std::vector<std::string> arrows;    ///< per state: the greedy action drawn ("" for none)
  std::vector<StateIndex> highlight;  ///< the states the step updated
  std::string mark = "updated";       ///< what the table says beside a highlighted state
  /// The transition the step follows (from, to), drawn as an arrow on a grid.
  std::optional<std::pair<StateIndex, StateIndex>> transition;
  std::vector<std::string> computation;  ///< the step's computation with its numbers, by line
  int line = -1;  ///< the pseudocode line (0-based, of the section's box) the step executes
};

/// One step of a narration (a sweep, an iteration, an episode, a transition, a time step).
struct NarrationStep {
  std::string text;              ///< what the text output shows for the step
  nlohmann::json data;           ///< the same numbers as data
  std::optional<StepView> view;  ///< what the page draws (none: the page shows `text`)
};

/// A run of steps with its own heading (Sarsa's episode, then Q-learning's).
struct NarrationSection {
  std::string key;      ///< JSON key of the section ("sweeps", "sarsa", ...)
  std::string heading;  ///< text shown before the steps (may be empty)
  std::string noun;     ///< what a step is, plural ("sweeps", "steps"), for the "not shown" line
  std::vector<NarrationStep> steps;  ///< the steps
  std::string footer;                ///< text shown after the steps (may be empty)
  nlohmann::json summary;            ///< data shown in the footer (may be null)
  /// The algorithm's box, one line per entry, that `StepView::line` points into (the page).
  std::vector<std::string> pseudocode;
};

/// What the page needs to draw the steps' views: the states and the value columns, and the grid
/// when the model is a grid problem.
struct PageLayout {
  std::vector<std::string> states;   ///< the state names, indexed as `StepView` indexes them
  std::vector<std::string> columns;  ///< the names of the value columns ("V", "Q(s,up)", ...)
  std::optional<problems::GridLayout> grid;  ///< the layout of a grid problem
};

/// A whole walkthrough.
struct Narration {
  std::string name;                        ///< the walkthrough's name ("value-iteration")
  std::string intro;                       ///< text before the sections
  nlohmann::json setup;                    ///< the setup as data (model, parameters, inputs)
  std::vector<NarrationSection> sections;  ///< the sections, in order
  std::string conclusion;                  ///< text after the sections
  nlohmann::json result;                   ///< the conclusion as data
  PageLayout page;                         ///< the layout of the steps' views (page only)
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

/// The lines of a step's text without the blank lines that end it: a `StepView::computation`
/// that is the narration's own text.
std::vector<std::string> computation_lines(const std::string& text);

/// `n` as data: its setup, each section's first `steps_limit` steps (all when 0) with the
/// totals and its summary, and its result.
nlohmann::json narration_json(const Narration& n, std::int64_t steps_limit);

}  // namespace mdp::lab
