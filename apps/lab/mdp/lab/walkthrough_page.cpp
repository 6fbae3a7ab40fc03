// The step-through page of a walkthrough: the narration's steps as data for a small script,
// and the first and last steps as static content for a reader without JavaScript.

#include "mdp/lab/walkthrough_page.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "mdp/lab/format.hpp"
#include "mdp/lab/svg_plot.hpp"
#include "mdp/lab/walkthrough_page_script.hpp"

namespace mdp::lab {

namespace {

using plot::escape;

const char* const kPageStyle = R"(
:root { --ink: #1f2328; --muted: #59636e; --line: #d8dee4; --soft: #f6f8fa; --hl: #cf222e; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--ink); background: #ffffff;
  font: 15px/1.5 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", Helvetica, Arial, sans-serif; }
main { max-width: 1240px; margin: 0 auto; padding: 24px 28px 56px; }
h1 { font-size: 26px; margin: 0 0 8px; border-bottom: 3px solid #4e79a7; padding-bottom: 8px; }
h2 { font-size: 19px; margin: 18px 0 6px; }
h3 { font-size: 15px; margin: 14px 0 6px; color: var(--muted); }
pre { background: var(--soft); border: 1px solid var(--line); border-radius: 6px; padding: 10px 12px;
  font: 13px/1.45 ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace; white-space: pre-wrap;
  overflow-x: auto; margin: 0; }
#wt-computation { max-height: 560px; overflow-y: auto; }
)";

// The viewer's own rules (also used inside the compare report).
const char* const kViewerStyle = R"(
.controls { position: sticky; top: 0; background: #ffffffee; padding: 8px 0; display: flex;
  flex-wrap: wrap; gap: 8px; align-items: center; border-bottom: 1px solid var(--line); z-index: 1; }
.controls button { font: inherit; padding: 4px 12px; border: 1px solid #8c959f; border-radius: 6px;
  background: var(--soft); cursor: pointer; }
.controls button:focus-visible, .controls input:focus-visible, .controls select:focus-visible {
  outline: 3px solid #0969da; outline-offset: 1px; }
.controls input[type=range] { flex: 1 1 240px; min-width: 160px; }
#wt-status { font-variant-numeric: tabular-nums; min-width: 9em; font-weight: 600; }
.keys { color: var(--muted); font-size: 13px; }
.panes { display: flex; flex-wrap: wrap; gap: 18px; align-items: flex-start; }
.panes > div, .panes > figure { flex: 1 1 360px; min-width: 300px; margin: 0; }
figure svg { max-width: 100%; height: auto; display: block; }
.panes > figure#wt-drawing { flex: 0 1 auto; }
ol.code { font: 13px/1.5 ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace;
  background: #0d1117; color: #c9d1d9; border-radius: 6px; padding: 10px 10px 10px 42px; margin: 0; }
ol.code li { white-space: pre-wrap; padding: 0 4px; }
ol.code li.current { background: #bf8700; color: #ffffff; font-weight: 700; border-radius: 3px; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; }
th, td { padding: 3px 10px; border-bottom: 1px solid var(--line); text-align: left; }
td.num, th.num { text-align: right; white-space: nowrap; }
tr.hl th, tr.hl td { background: #ffebe9; }
td.mark { color: var(--hl); font-weight: 600; }
.muted { color: var(--muted); }
.static-step { border-top: 2px solid var(--line); margin-top: 16px; }
)";

// A value as the page shows it (the script's `fmt` writes the same 4 significant digits).
std::string shown(double x) {
  return std::isnan(x) ? "—" : wnum(x, 4);
}

// The exact value, as the script writes `data-v` (both round-trip the double).
std::string exact(double x) {
  return std::isnan(x) ? "" : fmt::format("{}", x);
}

nlohmann::json grid_json(const problems::GridLayout& g) {
  nlohmann::json moves = nlohmann::json::object();
  for (const auto& [a, m] : g.action_moves) moves[a] = {m.first, m.second};
  nlohmann::json labels = nlohmann::json::object();
  for (const auto& [a, l] : g.action_labels) labels[a] = l;
  return {{"rows", g.rows},        {"cols", g.cols},
          {"cells", g.cell_state}, {"kinds", std::string(g.cell_kind.begin(), g.cell_kind.end())},
          {"moves", moves},        {"labels", labels}};
}

struct FlatStep {
  std::size_t section;
  std::size_t index;
};

std::vector<FlatStep> flat_steps(const Narration& n) {
  std::vector<FlatStep> out;
  for (std::size_t s = 0; s < n.sections.size(); ++s)
    for (std::size_t i = 0; i < n.sections[s].steps.size(); ++i) out.push_back({s, i});
  return out;
}

nlohmann::json page_data(const Narration& n, const std::vector<FlatStep>& flat) {
  nlohmann::json j;
  j["name"] = n.name;
  j["states"] = n.page.states;
  j["columns"] = n.page.columns;
  j["grid"] = n.page.grid ? grid_json(*n.page.grid) : nlohmann::json();
  nlohmann::json palette = nlohmann::json::array();
  for (int i = 0; i <= 32; ++i) palette.push_back(plot::heat_colour(i / 32.0));
  j["palette"] = palette;
  nlohmann::json sections = nlohmann::json::array();
  for (const NarrationSection& s : n.sections)
    sections.push_back(
        {{"key", s.key},
         {"heading", split_lines(s.heading).empty() ? std::string() : split_lines(s.heading)[0]},
         {"pseudocode", s.pseudocode}});
  j["sections"] = sections;
  nlohmann::json steps = nlohmann::json::array();
  for (const FlatStep& f : flat) {
    const NarrationStep& st = n.sections[f.section].steps[f.index];
    nlohmann::json o{{"s", f.section}, {"i", f.index}};
    if (st.view) {
      const StepView& v = *st.view;
      o["title"] = v.title;
      o["values"] = v.values;  // NaN is written as null
      o["arrows"] = v.arrows;
      o["hl"] = v.highlight;
      o["mark"] = v.mark;
      o["tr"] = v.transition ? nlohmann::json{v.transition->first, v.transition->second}
                             : nlohmann::json();
      o["comp"] = v.computation;
      o["line"] = v.line;
    } else {
      o["title"] = split_lines(st.text).empty() ? std::string() : split_lines(st.text)[0];
      o["text"] = st.text;
      o["line"] = -1;
    }
    steps.push_back(std::move(o));
  }
  j["steps"] = steps;
  j["trace"] = narration_json(n, 0);
  return j;
}

// JSON inside a <script> of a page that is both HTML and XML: no '<', '>' or '&' at all (they
// only occur inside strings, where \u escapes mean the same).
std::string script_safe_json(const nlohmann::json& j) {
  const std::string raw = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(raw.size());
  for (char c : raw) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

std::string static_grid(const Narration& n, const StepView& v) {
  const problems::GridLayout& g = *n.page.grid;
  plot::HeatMap h;
  h.rows = g.rows;
  h.cols = g.cols;
  h.kinds = g.cell_kind;
  h.values.assign(g.cell_state.size(), std::nan(""));
  h.labels.assign(g.cell_state.size(), "");
  h.arrows.assign(g.cell_state.size(), {});
  const std::set<StateIndex> hl(v.highlight.begin(), v.highlight.end());
  for (std::size_t c = 0; c < g.cell_state.size(); ++c) {
    const StateIndex s = g.cell_state[c];
    if (s < 0) continue;
    const auto i = static_cast<std::size_t>(s);
    if (!v.values.empty() && i < v.values[0].size()) {
      h.values[c] = v.values[0][i];
      h.labels[c] = (hl.count(s) ? "▶" : "") + shown(v.values[0][i]);
    }
    if (i < v.arrows.size() && !v.arrows[i].empty()) {
      const auto it = g.action_moves.find(v.arrows[i]);
      if (it != g.action_moves.end()) h.arrows[c].push_back(it->second);
    }
  }
  std::string names;
  for (StateIndex s : v.highlight)
    names += (names.empty() ? "" : ", ") + n.page.states[static_cast<std::size_t>(s)];
  return fmt::format(
      "<figure role=\"img\" aria-label=\"{}\">\n{}</figure>\n",
      escape(fmt::format("Grid of {} by {} cells: heat map of {}{}. The table lists every value.",
                         g.rows, g.cols, n.page.columns.empty() ? "" : n.page.columns[0],
                         names.empty() ? "" : "; updated (marked ▶): " + names)),
      plot::heat_map(h, false));
}

std::string static_table(const Narration& n, const StepView& v) {
  const std::set<StateIndex> hl(v.highlight.begin(), v.highlight.end());
  const bool arrows = !v.arrows.empty();
  std::string t = "<table>\n<thead><tr><th scope=\"col\">state</th>";
  for (const std::string& c : n.page.columns)
    t += "<th scope=\"col\" class=\"num\">" + escape(c) + "</th>";
  t += std::string(arrows ? "<th scope=\"col\">greedy</th>" : "") + "<th scope=\"col\"></th>";
  t += "</tr></thead>\n<tbody>\n";
  for (std::size_t s = 0; s < n.page.states.size(); ++s) {
    const bool h = hl.count(static_cast<StateIndex>(s)) > 0;
    t += std::string(h ? "<tr class=\"hl\">" : "<tr>") + "<th scope=\"row\">" +
         escape(n.page.states[s]) + "</th>";
    for (std::size_t c = 0; c < n.page.columns.size(); ++c) {
      const double x =
          c < v.values.size() && s < v.values[c].size() ? v.values[c][s] : std::nan("");
      t += fmt::format("<td class=\"num\" data-state=\"{}\" data-col=\"{}\" data-v=\"{}\">{}</td>",
                       s, c, exact(x), escape(shown(x)));
    }
    if (arrows) t += "<td>" + escape(s < v.arrows.size() ? v.arrows[s] : "") + "</td>";
    t += std::string("<td class=\"mark\">") + (h ? "◀ " + escape(v.mark) : std::string()) +
         "</td></tr>\n";
  }
  return t + "</tbody>\n</table>\n";
}

std::string static_step(const Narration& n, const std::vector<FlatStep>& flat, std::size_t k,
                        const char* which) {
  const FlatStep& f = flat[k];
  const NarrationSection& sec = n.sections[f.section];
  const NarrationStep& st = sec.steps[f.index];
  std::string out = fmt::format(
      "<section class=\"static-step\" id=\"wt-static-{}\" data-step=\"{}\" data-section=\"{}\" "
      "data-index=\"{}\">\n<h2>{} step ({} of {}): {}</h2>\n",
      which, k + 1, escape(sec.key), f.index, which[0] == 'f' ? "First" : "Last", k + 1,
      flat.size(),
      escape(st.view ? st.view->title
                     : (split_lines(st.text).empty() ? std::string() : split_lines(st.text)[0])));
  if (!st.view) return out + "<pre>" + escape(st.text) + "</pre>\n</section>\n";
  const StepView& v = *st.view;
  out += "<div class=\"panes\">\n";
  if (n.page.grid && !v.values.empty()) out += "<div>" + static_grid(n, v) + "</div>\n";
  std::string comp;
  for (const std::string& l : v.computation) comp += l + "\n";
  out += "<div><h3>Computation</h3>\n<pre>" + escape(comp) + "</pre></div>\n";
  if (!sec.pseudocode.empty()) {
    out += "<div><h3>Algorithm</h3>\n<ol class=\"code\">\n";
    for (std::size_t i = 0; i < sec.pseudocode.size(); ++i)
      out += (static_cast<int>(i) == v.line ? "<li class=\"current\" aria-current=\"step\">"
                                            : "<li>") +
             escape(sec.pseudocode[i]) + "</li>\n";
    out += "</ol></div>\n";
  }
  out += "</div>\n";
  if (!v.values.empty() && !n.page.columns.empty())
    out += "<h3>Values after the step</h3>\n" + static_table(n, v);
  return out + "</section>\n";
}

constexpr const char* kViewerFormat =
    "<section id=\"wt-viewer\" hidden=\"hidden\" aria-label=\"Step-through of the {} "
    "steps\">\n"
    "<div class=\"controls\" role=\"toolbar\" aria-label=\"Step controls\">\n"
    "<button type=\"button\" id=\"wt-first\" aria-label=\"First step\">« First</button>\n"
    "<button type=\"button\" id=\"wt-prev\" aria-label=\"Previous step\">◀ Prev</button>\n"
    "<button type=\"button\" id=\"wt-play\" aria-pressed=\"false\">▶ Play</button>\n"
    "<button type=\"button\" id=\"wt-next\" aria-label=\"Next step\">Next ▶</button>\n"
    "<button type=\"button\" id=\"wt-last\" aria-label=\"Last step\">Last »</button>\n"
    "<label>Speed <select id=\"wt-speed\">"
    "<option value=\"0.5\">0.5 steps/s</option><option value=\"1\">1 step/s</option>"
    "<option value=\"2\" selected=\"selected\">2 steps/s</option>"
    "<option value=\"5\">5 steps/s</option><option value=\"20\">20 steps/s</option>"
    "<option value=\"100\">100 steps/s</option></select></label>\n"
    "<input type=\"range\" id=\"wt-slider\" min=\"1\" max=\"{}\" value=\"1\" "
    "aria-label=\"Step\"/>\n"
    "<span id=\"wt-status\" role=\"status\" aria-live=\"polite\">Step 1 of {}</span>\n"
    "<span class=\"keys\">Keys: ← → step · Home/End · Space play/pause</span>\n"
    "</div>\n"
    "<div id=\"wt-step\" data-step=\"1\">\n"
    "<p class=\"muted\" id=\"wt-section\"></p>\n<h2 id=\"wt-title\"></h2>\n"
    "<div class=\"panes\">\n"
    "<figure id=\"wt-drawing\"><svg xmlns=\"http://www.w3.org/2000/svg\" id=\"wt-grid\" "
    "role=\"img\" aria-label=\"grid\"></svg></figure>\n"
    "<div><h3>Computation</h3>\n<pre id=\"wt-computation\"></pre></div>\n"
    "<div id=\"wt-code-box\"><h3>Algorithm</h3>\n<ol class=\"code\" id=\"wt-code\"></ol>"
    "</div>\n</div>\n"
    "<div id=\"wt-values-box\"><h3>Values after the step</h3>\n<table id=\"wt-values\">"
    "</table></div>\n</div>\n</section>\n";

}  // namespace

StepThrough step_through(const Narration& n) {
  const std::vector<FlatStep> flat = flat_steps(n);
  StepThrough st;
  st.style = kViewerStyle;
  if (flat.empty()) return st;
  std::string& out = st.body;
  // The viewer, shown by the script; the static steps below are what a reader without
  // JavaScript sees (the script hides them).
  out += fmt::format(kViewerFormat, flat.size(), flat.size(), flat.size());
  out +=
      "<section id=\"wt-static\">\n<p class=\"muted\">Without JavaScript this page shows "
      "the first and the last step; with it, every step can be stepped through.</p>\n";
  out += static_step(n, flat, 0, "first");
  if (flat.size() > 1) out += static_step(n, flat, flat.size() - 1, "last");
  out += "</section>\n";
  out += "<script type=\"application/json\" id=\"wt-data\">" +
         script_safe_json(page_data(n, flat)) + "</script>\n";
  out +=
      std::string("<script>//<![CDATA[\n") + page_detail::kWalkthroughScript + "//]]>\n</script>\n";
  return st;
}

std::string walkthrough_page(const Narration& n) {
  const StepThrough parts = step_through(n);
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE html>\n"
      "<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\" xml:lang=\"en\">\n<head>\n"
      "<meta charset=\"UTF-8\"/>\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n";
  out += "<title>mdplab walkthrough: " + escape(n.name) + "</title>\n<style>" + kPageStyle +
         parts.style + "</style>\n</head>\n<body>\n<main>\n";
  out += "<h1>Walkthrough: " + escape(n.name) + "</h1>\n";
  out += "<details open=\"open\"><summary>About this run</summary>\n<pre>" + escape(n.intro) +
         "</pre></details>\n";
  out += parts.body.empty() ? "<p>This run has no steps.</p>\n" : parts.body;
  out += "<h2>Conclusion</h2>\n<pre>" + escape(n.conclusion) + "</pre>\n";
  out +=
      "<p class=\"muted\">Generated by mdplab; the data of every step is embedded in the "
      "page (the same numbers as <code>--format json</code>).</p>\n</main>\n";
  return out + "</body>\n</html>\n";
}

}  // namespace mdp::lab
