#pragma once
// `mdplab walkthrough NAME`: step-by-step narrations of the algorithms with the real numbers.
//
// Each walkthrough turns a trace returned by the library (backup_trace.hpp, prediction_trace.hpp,
// control_trace.hpp) into a `Narration`: text and JSON for the same steps. `emit` prints it as
// text (paged on a terminal) or as JSON, honouring `--steps`.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli.hpp"

namespace mdplab {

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

/// The options every walkthrough takes.
struct NarrationOptions {
  std::int64_t steps = 0;  ///< --steps K: show the first K steps of each section (0: all)
  Format format = Format::text;
  bool no_pager = false;  ///< --no-pager: never pause or page
};

/// Adds `--steps`, `--format` and `--no-pager` to `cmd`.
void add_narration_options(CLI::App* cmd, NarrationOptions& options);

/// Prints `n`: as JSON (the steps limited by --steps, with the totals), or as text — paged
/// when stdout and stdin are both terminals: through $PAGER when it is set, otherwise with a
/// pause after each step (Enter: next, a: all, q: quit). Never waits when piped.
void emit(const Narration& n, const NarrationOptions& options);

/// The walkthroughs, each building its narration from its options (registered by
/// cmd_walkthrough.cpp).
void add_value_iteration_walkthrough(CLI::App& parent);
/// `policy-iteration`.
void add_policy_iteration_walkthrough(CLI::App& parent);
/// `monte-carlo`.
void add_monte_carlo_walkthrough(CLI::App& parent);
/// `td0`.
void add_td0_walkthrough(CLI::App& parent);
/// `sarsa-vs-q`.
void add_sarsa_vs_q_walkthrough(CLI::App& parent);
/// `learned-model`.
void add_learned_model_walkthrough(CLI::App& parent);

/// Number formatting for narrations: up to 6 significant digits, and "−0" never shown.
std::string wnum(double x, int precision = 6);
/// A reward or increment with its sign: "+3", "-2", "+0".
std::string signed_num(double x, int precision = 6);
/// `x` as a factor inside an expression: parenthesised when negative ("(-3)").
std::string factor(double x, int precision = 6);
/// The lines of `text` (without their newlines).
std::vector<std::string> split_lines(const std::string& text);
/// The display width of UTF-8 text (code points).
std::size_t text_width(const std::string& s);
/// `s` padded with spaces on the right to display width `w`.
std::string pad_to(const std::string& s, std::size_t w);

}  // namespace mdplab
