#pragma once
/// @file
/// The step-through page of a walkthrough (`mdplab walkthrough NAME --format html`): one
/// self-contained XHTML file — inline CSS, SVG and a small plain script, no external resource —
/// that holds the narration's trace and lets a reader step through it: first / previous / next
/// / last, a slider, play/pause with a speed, the keyboard, and `FILE.html#step=K` to open at
/// step K. Each step shows its `StepView` (a grid heat map with the greedy arrows or a table of
/// values, the updated state or transition highlighted, the computation written out, the
/// pseudocode line executing); a walkthrough without views shows each step's text. Without
/// JavaScript the first and last steps are static content. The page builder is generic: a new
/// walkthrough gets a drawn page by filling `Narration::page`, `NarrationSection::pseudocode`
/// and `NarrationStep::view` (docs/walkthroughs/README.md).

#include <string>

#include "mdp/lab/walkthrough.hpp"

namespace mdp::lab {

/// The step-through of a narration as parts of another XHTML page (the compare report): the
/// CSS for its style element, and the markup — the viewer, the static first and last steps, the
/// embedded data and the script. One per page (the ids are fixed).
struct StepThrough {
  std::string style;  ///< CSS rules of the viewer
  std::string body;   ///< the markup, to place inside the body element
};

/// The step-through of `n` (empty markup when it has no steps).
StepThrough step_through(const Narration& n);

/// The page of `n`, with every step of every section (steps are numbered 1.. across sections).
/// The embedded trace is `narration_json(n, 0)`, the same numbers as `--format json`.
std::string walkthrough_page(const Narration& n);

}  // namespace mdp::lab
