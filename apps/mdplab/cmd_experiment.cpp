// mdplab experiment: Sutton & Barto's classic figures, reproduced with the book's settings, each
// number printed beside the published one with a verdict.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "commands.hpp"
#include "mdp/lab/classic/registry.hpp"
#include "mdp/lab/svg_plot.hpp"
#include "mdp/model/error.hpp"

namespace mdplab {

namespace {

namespace classic = mdp::classic;

struct ExperimentArgs {
  std::string name;
  bool list = false;
  bool published = false;
  int runs = 0;
  std::uint64_t seed = 0;
  int threads = 0;
  Format format = Format::text;
  std::string plot;
};

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

std::string verdict(const classic::Check& c) {
  if (c.inconclusive) return "inconclusive";
  if (!c.pass) return "info";
  if (c.kind == classic::CheckKind::claim) return *c.pass ? "holds" : "FAILS";
  return *c.pass ? "within" : "OUTSIDE";
}

nlohmann::json published_json(const classic::ExperimentInfo& e) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : e.published)
    a.push_back(
        {{"quantity", p.quantity}, {"value", p.value}, {"kind", p.kind}, {"source", p.source}});
  return a;
}

nlohmann::json info_json(const classic::ExperimentInfo& e) {
  return {{"name", e.name},
          {"title", e.title},
          {"source", e.source},
          {"description", e.description},
          {"default_runs", e.default_runs},
          {"typical_time", e.typical_time},
          {"published", published_json(e)}};
}

nlohmann::json result_json(const classic::Result& r) {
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
                      {"kind", classic::to_string(c.kind)},
                      {"published", c.published},
                      {"measured", c.measured},
                      {"published_value", number_or_null(c.published_value)},
                      {"measured_value", number_or_null(c.measured_value)},
                      {"tolerance", number_or_null(c.tolerance)},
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
      for (double v : c.y) y.push_back(number_or_null(v));
      for (double v : c.lo) lo.push_back(number_or_null(v));
      for (double v : c.hi) hi.push_back(number_or_null(v));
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

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_number(double x) {
  return std::isfinite(x) ? fmt::format("{:.17g}", x) : "";
}

void print_csv(const classic::Result& r) {
  std::cout << "experiment,id,kind,quantity,published,measured,published_value,measured_value,"
               "tolerance,pass,inconclusive,source,basis\n";
  for (const auto& c : r.checks)
    std::cout << csv_field(r.name) << ',' << csv_field(c.id) << ',' << classic::to_string(c.kind)
              << ',' << csv_field(c.quantity) << ',' << csv_field(c.published) << ','
              << csv_field(c.measured) << ',' << csv_number(c.published_value) << ','
              << csv_number(c.measured_value) << ',' << csv_number(c.tolerance) << ','
              << (c.pass ? (*c.pass ? "true" : "false") : "") << ',' << csv_field(c.source) << ','
              << csv_field(c.basis) << '\n';
}

void print_text(const classic::Result& r) {
  std::cout << r.title << (r.partial ? "  [PARTIAL: interrupted]" : "") << '\n'
            << r.source << " — "
            << (r.runs > 0
                    ? std::to_string(r.runs) + " runs, seed " + std::to_string(r.seed) + ", " +
                          std::to_string(r.threads) + " thread" + (r.threads == 1 ? "" : "s") + ", "
                    : std::string("exact dynamic programming, "))
            << fmt::format("{:.2f} s", r.seconds) << "\n\nSettings\n";
  for (const auto& s : r.settings) std::cout << "  " << s.name << ": " << s.value << '\n';

  std::cout << "\nPublished vs measured\n";
  std::vector<std::vector<std::string>> rows{{"#", "check", "published", "measured", "verdict"}};
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const auto& c = r.checks[i];
    rows.push_back({std::to_string(i + 1), c.quantity, c.published.empty() ? "-" : c.published,
                    c.measured, verdict(c)});
  }
  std::cout << table(rows);
  int judged = 0;
  for (const auto& c : r.checks) judged += c.pass.has_value();
  std::cout << fmt::format("{} of {} verdicts within the published values' tolerance", r.passed(),
                           judged);
  if (r.failed() > 0) std::cout << fmt::format(" — {} OUTSIDE or FAILS", r.failed());
  if (r.inconclusive() > 0)
    std::cout << fmt::format("; {} claim{} inconclusive at these runs (|margin| < 3 SE)",
                             r.inconclusive(), r.inconclusive() == 1 ? "" : "s");
  std::cout << "\n\nHow each row was judged\n";
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const auto& c = r.checks[i];
    std::cout << fmt::format("  {:>2}. [{}] {}", i + 1, classic::to_string(c.kind),
                             c.source.empty() ? std::string("-") : c.source);
    if (!c.basis.empty()) std::cout << "; " << c.basis;
    std::cout << '\n';
  }

  for (const auto& t : r.tables) {
    // The full α grids are for JSON readers; the text shows the summaries.
    if (t.id.size() >= 4 && t.id.compare(t.id.size() - 4, 4, "grid") == 0) continue;
    std::cout << '\n' << t.title << '\n';
    std::vector<std::vector<std::string>> tr{t.columns};
    for (const auto& row : t.rows) {
      std::vector<std::string> cells;
      for (const auto& cell : row) cells.push_back(cell.text);
      tr.push_back(std::move(cells));
    }
    std::cout << table(tr);
  }
  if (!r.notes.empty()) {
    std::cout << "\nNotes\n";
    for (const auto& n : r.notes) std::cout << "  - " << n << '\n';
  }
}

// One SVG with every plot of the result stacked vertically, to `out` (opened on `path`).
void write_plots(const classic::Result& r, const std::string& path, std::ofstream& out) {
  if (r.plots.empty())
    throw mdp::InvalidArgument("experiment '" + r.name + "' has no curves to plot");
  std::string body;
  int y = 0, width = 0;
  for (const auto& p : r.plots) {
    plot::Chart chart;
    chart.title = p.title;
    chart.x_label = p.x_label;
    chart.y_label = p.y_label;
    chart.log_x = p.log_x;
    chart.log_y = p.log_y;
    chart.width = 900;
    if (p.reference)
      chart.has_reference = true, chart.reference = *p.reference,
      chart.reference_label = p.reference_label;
    std::vector<plot::Series> series;
    for (const auto& c : p.curves) {
      plot::Series s{c.name, c.x, c.y, c.lo, c.hi};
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
    body += plot::line_chart(chart, series, false);
    body += "</g>\n";
    y += chart.height;
    width = std::max(width, chart.width);
  }
  out << fmt::format(
             "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
             "viewBox=\"0 0 {} {}\">\n",
             width, y, width, y)
      << body << "</svg>\n";
  if (!out) throw mdp::InvalidArgument("could not write the plot file '" + path + "'");
}

void list_experiments(Format format) {
  const auto& all = classic::classic_experiments();
  if (format == Format::json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : all) j.push_back(info_json(e));
    std::cout << j.dump(2) << '\n';
    return;
  }
  if (format == Format::csv) {
    std::cout << "name,source,default_runs,typical_time,title\n";
    for (const auto& e : all)
      std::cout << csv_field(e.name) << ',' << csv_field(e.source) << ',' << e.default_runs << ','
                << csv_field(e.typical_time) << ',' << csv_field(e.title) << '\n';
    return;
  }
  std::vector<std::vector<std::string>> rows{{"name", "reproduces", "runs", "time", "title"}};
  for (const auto& e : all)
    rows.push_back({e.name, e.source, e.default_runs > 0 ? std::to_string(e.default_runs) : "exact",
                    e.typical_time, e.title});
  std::cout << table(rows)
            << "\nRun one with `mdplab experiment NAME`; `--published` lists the book's numbers "
               "it is judged against.\n";
}

void print_published(const classic::ExperimentInfo& e, Format format) {
  if (format == Format::json) {
    std::cout << info_json(e).dump(2) << '\n';
    return;
  }
  if (format == Format::csv) {
    std::cout << "experiment,quantity,value,kind,source\n";
    for (const auto& p : e.published)
      std::cout << csv_field(e.name) << ',' << csv_field(p.quantity) << ',' << csv_field(p.value)
                << ',' << csv_field(p.kind) << ',' << csv_field(p.source) << '\n';
    return;
  }
  std::cout << e.title << "\n" << e.source << "\n\n" << e.description << "\n\n";
  std::vector<std::vector<std::string>> rows{{"quantity", "published", "kind", "source"}};
  for (const auto& p : e.published) rows.push_back({p.quantity, p.value, p.kind, p.source});
  std::cout << table(rows);
}

void run_experiment_command(const ExperimentArgs& a, const CLI::App& cmd) {
  // An experiment with options of its own (`cartpole`) is a subcommand, which has run.
  if (!cmd.get_subcommands().empty()) return;
  if (a.list) {
    if (!a.name.empty()) throw mdp::InvalidArgument("give an experiment name or --list, not both");
    list_experiments(a.format);
    return;
  }
  if (a.name.empty())
    throw mdp::InvalidArgument("give an experiment name (see mdplab experiment --list)");
  const classic::ExperimentInfo& e = classic::find_classic_experiment(a.name);
  if (a.published) {
    print_published(e, a.format);
    return;
  }
  // Open the plot file first, so that a bad path is reported before a long run.
  std::ofstream plot_file;
  if (!a.plot.empty()) {
    plot_file.open(a.plot);
    if (!plot_file) throw mdp::InvalidArgument("cannot write the plot file '" + a.plot + "'");
  }
  classic::RunOptions o;
  o.runs = a.runs;
  o.seed = a.seed;
  o.threads = a.threads;
  Progress progress("experiment " + e.name);
  o.on_progress = [&](double f) {
    progress.update(f, 1.0);
    return !interrupted();
  };
  const classic::Result r = e.run(o);
  progress.clear();
  if (!a.plot.empty()) write_plots(r, a.plot, plot_file);
  if (a.format == Format::json)
    std::cout << result_json(r).dump(2) << '\n';
  else if (a.format == Format::csv)
    print_csv(r);
  else
    print_text(r);
  if (r.partial) exit_code() = kExitInterrupted;
}

}  // namespace

void add_experiment_command(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  auto* cmd = app.add_subcommand(
      "experiment",
      "Reproduce one of Sutton & Barto's classic figures with the book's settings, printing "
      "every measured number beside the published one with a verdict");
  std::string names;
  for (const auto& e : classic::classic_experiments())
    names += (names.empty() ? "" : ", ") + e.name;
  cmd->add_option("name", args->name, "The experiment: " + names);
  cmd->add_flag("--list,-l", args->list, "List the experiments");
  cmd->add_flag("--published", args->published,
                "Print the published numbers the experiment is judged against, without running it");
  cmd->add_option("--runs,-r", args->runs,
                  "Independent runs per configuration (default: the book's count; see --list)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed,-s", args->seed, "The seed: run i draws from Rng(seed, i)")
      ->default_val(0);
  add_threads_option(cmd, args->threads);
  cmd->add_option("--plot", args->plot, "Write the experiment's curves to this SVG file");
  add_format_option(cmd, args->format, true);
  cmd->footer(
      "Verdicts: exact rows must match within the printed precision or the certified bound; "
      "statistical rows within 3 standard errors (of ours and the book's runs) plus the "
      "figure-reading precision; claims test a statement of the book. Output is identical for "
      "any --threads. See docs/experiments.md.");
  cmd->callback([args, cmd] { run_experiment_command(*args, *cmd); });
}

}  // namespace mdplab
