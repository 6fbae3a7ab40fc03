#include "mdp/lab/classic/document.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mdp/lab/format.hpp"
#include "mdp/lab/json_number.hpp"
#include "mdp/lab/svg_plot.hpp"
#include "mdp/model/error.hpp"

namespace mdp::classic {

using lab::csv_field;
using lab::finite_or_null;

namespace {

std::string verdict(const Check& c) {
  if (c.inconclusive) return "inconclusive";
  if (!c.pass) return "info";
  if (c.kind == CheckKind::claim) return *c.pass ? "holds" : "FAILS";
  return *c.pass ? "within" : "OUTSIDE";
}

nlohmann::json published_json(const ExperimentInfo& e) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : e.published)
    a.push_back({{"quantity", p.quantity},
                 {"value", p.value},
                 {"kind", to_string(p.kind)},
                 {"source", p.source}});
  return a;
}

std::string csv_number(double x) {
  return std::isfinite(x) ? fmt::format("{:.17g}", x) : "";
}

}  // namespace

nlohmann::json info_json(const ExperimentInfo& e) {
  return {{"name", e.name},
          {"title", e.title},
          {"source", e.source},
          {"description", e.description},
          {"default_runs", e.default_runs},
          {"typical_time", e.typical_time},
          {"published", published_json(e)}};
}

nlohmann::json result_json(const Result& r) {
  nlohmann::json j;
  j["experiment"] = r.name;
  j["title"] = r.title;
  j["source"] = r.source;
  j["runs"] = r.runs;
  j["seed"] = r.seed;
  j["threads"] = r.threads;
  j["seconds"] = r.seconds;
  j["partial"] = r.partial;
  j["passed"] = r.passed();
  j["failed"] = r.failed();
  j["inconclusive"] = r.inconclusive();
  nlohmann::json settings = nlohmann::json::object();
  for (const auto& s : r.settings) settings[s.name] = s.value;
  j["settings"] = settings;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : r.checks)
    checks.push_back({{"id", c.id},
                      {"quantity", c.quantity},
                      {"kind", to_string(c.kind)},
                      {"published", c.published},
                      {"measured", c.measured},
                      {"published_value", finite_or_null(c.published_value)},
                      {"measured_value", finite_or_null(c.measured_value)},
                      {"tolerance", finite_or_null(c.tolerance)},
                      {"pass", c.pass ? nlohmann::json(*c.pass) : nlohmann::json(nullptr)},
                      {"inconclusive", c.inconclusive},
                      {"source", c.source},
                      {"basis", c.basis}});
  j["checks"] = checks;
  nlohmann::json tables = nlohmann::json::array();
  for (const auto& t : r.tables) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& row : t.rows) {
      nlohmann::json cells = nlohmann::json::array();
      for (const auto& cell : row)
        cells.push_back(std::isfinite(cell.value) ? nlohmann::json(cell.value)
                                                  : nlohmann::json(cell.text));
      rows.push_back(cells);
    }
    tables.push_back({{"id", t.id}, {"title", t.title}, {"columns", t.columns}, {"rows", rows}});
  }
  j["tables"] = tables;
  nlohmann::json plots = nlohmann::json::array();
  for (const auto& p : r.plots) {
    nlohmann::json curves = nlohmann::json::array();
    for (const auto& c : p.curves) {
      nlohmann::json y = nlohmann::json::array(), lo = nlohmann::json::array(),
                     hi = nlohmann::json::array();
      for (double v : c.y) y.push_back(finite_or_null(v));
      for (double v : c.lo) lo.push_back(finite_or_null(v));
      for (double v : c.hi) hi.push_back(finite_or_null(v));
      nlohmann::json cj{{"name", c.name}, {"x", c.x}, {"y", y}};
      if (!c.lo.empty()) cj["lo"] = lo, cj["hi"] = hi;
      curves.push_back(cj);
    }
    nlohmann::json pj{{"id", p.id},           {"title", p.title}, {"x_label", p.x_label},
                      {"y_label", p.y_label}, {"log_x", p.log_x}, {"log_y", p.log_y},
                      {"curves", curves}};
    if (p.reference) pj["reference"] = *p.reference, pj["reference_label"] = p.reference_label;
    plots.push_back(pj);
  }
  j["plots"] = plots;
  j["notes"] = r.notes;
  return j;
}

std::string result_csv(const Result& r) {
  std::ostringstream out;
  out << "experiment,id,kind,quantity,published,measured,published_value,measured_value,"
         "tolerance,pass,inconclusive,source,basis\n";
  for (const auto& c : r.checks)
    out << csv_field(r.name) << ',' << csv_field(c.id) << ',' << to_string(c.kind) << ','
        << csv_field(c.quantity) << ',' << csv_field(c.published) << ',' << csv_field(c.measured)
        << ',' << csv_number(c.published_value) << ',' << csv_number(c.measured_value) << ','
        << csv_number(c.tolerance) << ',' << (c.pass ? (*c.pass ? "true" : "false") : "") << ','
        << csv_field(c.source) << ',' << csv_field(c.basis) << '\n';
  return out.str();
}

std::string result_text(const Result& r) {
  std::ostringstream out;
  out << r.title << (r.partial ? "  [PARTIAL: interrupted]" : "") << '\n'
      << r.source << " — "
      << (r.runs > 0
              ? std::to_string(r.runs) + " runs, seed " + std::to_string(r.seed) + ", " +
                    std::to_string(r.threads) + " thread" + (r.threads == 1 ? "" : "s") + ", "
              : std::string("exact dynamic programming, "))
      << fmt::format("{:.2f} s", r.seconds) << "\n\nSettings\n";
  for (const auto& s : r.settings) out << "  " << s.name << ": " << s.value << '\n';

  out << "\nPublished vs measured\n";
  std::vector<std::vector<std::string>> rows{{"#", "check", "published", "measured", "verdict"}};
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const auto& c = r.checks[i];
    rows.push_back({std::to_string(i + 1), c.quantity, c.published.empty() ? "-" : c.published,
                    c.measured, verdict(c)});
  }
  out << lab::table(rows);
  int judged = 0;
  for (const auto& c : r.checks) judged += c.pass.has_value();
  out << fmt::format("{} of {} verdicts within the published values' tolerance", r.passed(),
                     judged);
  if (r.failed() > 0) out << fmt::format(" — {} OUTSIDE or FAILS", r.failed());
  if (r.inconclusive() > 0)
    out << fmt::format("; {} claim{} inconclusive at these runs (|margin| < 3 SE)",
                       r.inconclusive(), r.inconclusive() == 1 ? "" : "s");
  out << "\n\nHow each row was judged\n";
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const auto& c = r.checks[i];
    out << fmt::format("  {:>2}. [{}] {}", i + 1, to_string(c.kind),
                       c.source.empty() ? std::string("-") : c.source);
    if (!c.basis.empty()) out << "; " << c.basis;
    out << '\n';
  }

  for (const auto& t : r.tables) {
    // The full α grids are for JSON readers; the text shows the summaries.
    if (t.id.size() >= 4 && t.id.compare(t.id.size() - 4, 4, "grid") == 0) continue;
    out << '\n' << t.title << '\n';
    std::vector<std::vector<std::string>> tr{t.columns};
    for (const auto& row : t.rows) {
      std::vector<std::string> cells;
      for (const auto& cell : row) cells.push_back(cell.text);
      tr.push_back(std::move(cells));
    }
    out << lab::table(tr);
  }
  if (!r.notes.empty()) {
    out << "\nNotes\n";
    for (const auto& n : r.notes) out << "  - " << n << '\n';
  }
  return out.str();
}

std::string result_svg(const Result& r) {
  if (r.plots.empty())
    throw mdp::InvalidArgument("experiment '" + r.name + "' has no curves to plot");
  std::string body;
  int y = 0, width = 0;
  for (const auto& p : r.plots) {
    lab::plot::Chart chart;
    chart.title = p.title;
    chart.x_label = p.x_label;
    chart.y_label = p.y_label;
    chart.log_x = p.log_x;
    chart.log_y = p.log_y;
    chart.width = 900;
    if (p.reference)
      chart.has_reference = true, chart.reference = *p.reference,
      chart.reference_label = p.reference_label;
    std::vector<lab::plot::Series> series;
    for (const auto& c : p.curves) {
      lab::plot::Series s{c.name, c.x, c.y, c.lo, c.hi};
      // The book clips its curves to its axes; so do we (values are clamped to the range).
      auto clamp = [&](std::vector<double>& v) {
        for (double& x : v) {
          if (p.y_min && x < *p.y_min) x = *p.y_min;
          if (p.y_max && x > *p.y_max) x = *p.y_max;
        }
      };
      clamp(s.y);
      clamp(s.lo);
      clamp(s.hi);
      series.push_back(std::move(s));
    }
    body += fmt::format("<g transform=\"translate(0 {})\">\n", y);
    body += lab::plot::line_chart(chart, series, false);
    body += "</g>\n";
    y += chart.height;
    width = std::max(width, chart.width);
  }
  return fmt::format(
             "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
             "viewBox=\"0 0 {} {}\">\n",
             width, y, width, y) +
         body + "</svg>\n";
}

nlohmann::json experiment_list_json() {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : classic_experiments()) j.push_back(info_json(e));
  return j;
}

std::string experiment_list_csv() {
  std::ostringstream out;
  out << "name,source,default_runs,typical_time,title\n";
  for (const auto& e : classic_experiments())
    out << csv_field(e.name) << ',' << csv_field(e.source) << ',' << e.default_runs << ','
        << csv_field(e.typical_time) << ',' << csv_field(e.title) << '\n';
  return out.str();
}

std::string experiment_list_text() {
  std::vector<std::vector<std::string>> rows{{"name", "reproduces", "runs", "time", "title"}};
  for (const auto& e : classic_experiments())
    rows.push_back({e.name, e.source, e.default_runs > 0 ? std::to_string(e.default_runs) : "exact",
                    e.typical_time, e.title});
  return lab::table(rows) +
         "\nRun one with `mdplab experiment NAME`; `--published` lists the book's numbers "
         "it is judged against.\n";
}

std::string published_csv(const ExperimentInfo& e) {
  std::ostringstream out;
  out << "experiment,quantity,value,kind,source\n";
  for (const auto& p : e.published)
    out << csv_field(e.name) << ',' << csv_field(p.quantity) << ',' << csv_field(p.value) << ','
        << csv_field(to_string(p.kind)) << ',' << csv_field(p.source) << '\n';
  return out.str();
}

std::string published_text(const ExperimentInfo& e) {
  std::ostringstream out;
  out << e.title << "\n" << e.source << "\n\n" << e.description << "\n\n";
  std::vector<std::vector<std::string>> rows{{"quantity", "published", "kind", "source"}};
  for (const auto& p : e.published)
    rows.push_back({p.quantity, p.value, to_string(p.kind), p.source});
  out << lab::table(rows);
  return out.str();
}

}  // namespace mdp::classic
