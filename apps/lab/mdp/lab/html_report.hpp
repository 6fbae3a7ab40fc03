#pragma once
// The report of `mdplab compare --report FILE.html`: one self-contained page — inline SVG and
// CSS, no external resource — with every learning curve, the final numbers, the exact V* and
// π*, grid heat maps with policy arrows, the settings and command that reproduce it, and for
// grid problems a step-through of the learners' greedy policies and value errors across the
// checkpoints (the viewer of walkthrough_page.hpp, a small plain script). The page is
// well-formed XML (XHTML), so XML tools can check it.

#include <string>

#include "mdp/lab/compare_report.hpp"

namespace mdp::lab {

/// The HTML page of a study.
std::string html_report(const Study& study);

}  // namespace mdp::lab
