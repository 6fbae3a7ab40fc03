// The HTML report of `mdplab compare`: well-formed, self-contained, and rendered by a real
// browser (headless Chromium) without errors.

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "mdp/lab/compare_report.hpp"
#include "mdp/lab/html_report.hpp"
#include "mdp/problems/registry.hpp"

using namespace mdp::lab;

namespace {

Study small_study(const std::string& problem, const std::string& learners, bool steps,
                  std::int64_t budget, int runs) {
  auto p = mdp::problems::make_problem(problem);
  StudySetup s;
  s.source = problem;
  s.m = std::make_shared<const mdp::Mdp>(std::move(p.mdp));
  s.grid = std::move(p.grid);
  LearnerParams params;
  params.alpha = "0.5";
  s.learners = parse_learner_specs(learners, params);
  s.training.continuing = s.m->num_terminal_states() == 0;
  s.training.step_mode = steps;
  s.training.budget = budget;
  s.training.limit = s.training.continuing ? 1000 : 10'000;
  s.runs = runs;
  s.seed = 5;
  s.command = "mdplab compare --problem " + problem + " --learners " + learners;
  return run_study(std::move(s), {});
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool have(const char* program) {
  return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0;
}

// Runs headless Chromium on a file with the flags that work on a closed network (no
// background connections, a fresh profile), returning its exit status.
int chromium(const std::string& what, const std::string& file, const std::string& out) {
  const std::string profile = "/tmp/mdplab-chromium-" + std::to_string(getpid());
  const std::string cmd =
      "timeout 90 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--hide-scrollbars --user-data-dir=" +
      profile + " " + what + " 'file://" + file + "' > '" + out + ".stdout' 2> '" + out +
      ".stderr'; status=$?; rm -rf " + profile + "; exit $status";
  return std::system(cmd.c_str());
}

}  // namespace

TEST_CASE("the report is well-formed self-contained XHTML with every section", "[apps][report]") {
  const Study st = small_study("cliff-walk", "q-learning,sarsa", false, 40, 3);
  const std::string html = html_report(st);
  CHECK(html.rfind("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\"", 0) == 0);
  // The only scripts are the checkpoint step-through's: its data and its inline code.
  CHECK(count(html, "<script") == 2);
  CHECK(html.find("<script type=\"application/json\" id=\"wt-data\">") != std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("src=") == std::string::npos);
  CHECK(count(html, "http") == count(html, "http://www.w3.org/"));
  // Five curves, the exact V* with π*, and one grid per learner; every SVG is namespaced so
  // that the page also parses as XML.
  // … and the empty drawing of the checkpoint step-through, filled by its script.
  CHECK(count(html, "<svg xmlns=\"http://www.w3.org/2000/svg\"") == 5 + 1 + 2 + 1);
  for (const char* id : {"settings", "curves", "final", "exact", "learned"})
    CHECK(html.find(std::string("<h2 id=\"") + id + "\"") != std::string::npos);
  CHECK(html.find("mdplab compare --problem cliff-walk") != std::string::npos);  // reproducible
  CHECK(html.find("Seed</th><td>5 ") != std::string::npos);
  // No NaN or infinity printed anywhere (improper greedy policies are counted, not averaged).
  CHECK(html.find("nan") == std::string::npos);
  for (const char* bad : {"inf<", "inf ", "inf,", "inf\""})
    CHECK(html.find(bad) == std::string::npos);
  if (!have("xmllint")) {
    WARN("xmllint (libxml2-utils) is absent: well-formedness not checked");
    return;
  }
  const std::string path = "/tmp/mdplab-report-" + std::to_string(getpid()) + ".xhtml";
  write(path, html);
  const int status = std::system(("xmllint --noout '" + path + "' 2>/dev/null").c_str());
  std::remove(path.c_str());
  CHECK(status == 0);
}

TEST_CASE("a report of a problem without a grid has state tables instead of heat maps",
          "[apps][report]") {
  const Study st = small_study("recycling-robot", "q-learning,expected-sarsa", true, 3000, 2);
  const std::string html = html_report(st);
  CHECK(count(html, "<svg xmlns") == 5);  // the curves only
  CHECK(html.find("<td>high</td>") != std::string::npos);
  CHECK(html.find("<td>search</td>") != std::string::npos);  // π*(high)
  CHECK(html.find("online reward/step") != std::string::npos);
}

TEST_CASE("headless Chromium renders the report without errors", "[apps][report][chromium]") {
  if (!have("chromium")) {
    WARN("chromium is absent (scripts/install-deps.sh installs it): the render test is skipped");
    return;
  }
  const Study st = small_study("cliff-walk", "q-learning,sarsa,expected-sarsa", false, 60, 3);
  const std::string html = html_report(st);
  const std::string base = "/tmp/mdplab-report-" + std::to_string(getpid());
  write(base + ".html", html);
  write(base + ".xhtml", html);  // the same page through the browser's strict XML parser

  // The DOM as the HTML parser builds it: every SVG present, no parser complaint.
  REQUIRE(chromium("--dump-dom", base + ".html", base + "-html") == 0);
  const std::string dom = slurp(base + "-html.stdout");
  // Outer charts hold a nested clip viewport; the checkpoint step-through adds its drawing and
  // the heat maps of its static first and last steps.
  CHECK(count(dom, "<svg") == 5 + 1 + 3 + 5 + 1 + 2);
  CHECK(count(dom, "<figure>") == 5 + 1 + 3);
  CHECK(dom.find("parsererror") == std::string::npos);
  CHECK(dom.find("What the learners ended with") != std::string::npos);

  // As XHTML, one malformed tag anywhere would replace the page with a <parsererror>.
  REQUIRE(chromium("--dump-dom", base + ".xhtml", base + "-xhtml") == 0);
  const std::string xdom = slurp(base + "-xhtml.stdout");
  CHECK(xdom.find("parsererror") == std::string::npos);
  CHECK(count(xdom, "<polyline") == 5 * 3);  // five charts, one line per learner

  // And it paints: a screenshot is a real PNG of some size.
  REQUIRE(chromium("--window-size=1200,3000 --screenshot=" + base + ".png", base + ".html",
                   base + "-shot") == 0);
  const std::string png = slurp(base + ".png");
  CHECK(png.size() > 50'000);
  CHECK(png.rfind("\x89PNG\r\n\x1a\n", 0) == 0);
  for (const char* f : {".html", ".xhtml", ".png", "-html.stdout", "-html.stderr", "-xhtml.stdout",
                        "-xhtml.stderr", "-shot.stdout", "-shot.stderr"})
    std::remove((base + f).c_str());
}
