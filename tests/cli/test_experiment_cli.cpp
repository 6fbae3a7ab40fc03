// mdplab experiment: listing, the published-vs-measured output in every format, plots, errors,
// thread independence and Ctrl-C, through the real binary.

#include <signal.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run.hpp"

using mdptest::run_mdplab;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("mdplab experiment --list names every experiment", "[cli][experiment]") {
  auto r = run_mdplab({"experiment", "--list"});
  REQUIRE(r.exit_code == 0);
  for (const char* n : {"policy-evaluation", "gambler", "blackjack", "td-vs-mc", "cliff",
                        "max-bias", "n-step", "dyna-maze", "td-lambda", "Figure 8.2"})
    CHECK(r.out.find(n) != std::string::npos);
  auto j = run_mdplab({"experiment", "--list", "--format", "json"});
  REQUIRE(j.exit_code == 0);
  const auto list = nlohmann::json::parse(j.out);
  REQUIRE(list.size() >= 9);
  for (const auto& e : list) {
    CHECK(e.contains("name"));
    CHECK(e["published"].size() >= 1);
  }
}

TEST_CASE("mdplab experiment prints the published numbers beside the measured ones",
          "[cli][experiment]") {
  auto r = run_mdplab({"experiment", "gambler"});
  REQUIRE(r.exit_code == 0);
  for (const char* s : {"Published vs measured", "V*(50)", "within", "holds", "Settings",
                        "How each row was judged", "Final policy"})
    CHECK(r.out.find(s) != std::string::npos);
  CHECK(r.out.find("OUTSIDE") == std::string::npos);

  auto j = run_mdplab({"experiment", "cliff", "--runs", "20", "--format", "json"});
  REQUIRE(j.exit_code == 0);
  const auto doc = nlohmann::json::parse(j.out);
  CHECK(doc["experiment"] == "cliff");
  CHECK(doc["runs"] == 20);
  CHECK(doc["failed"] == 0);
  CHECK(doc["partial"] == false);
  bool found = false;
  for (const auto& c : doc["checks"])
    if (c["id"] == "sarsa-level") {
      found = true;
      CHECK(c["published_value"] == -25.0);
      CHECK(c["pass"] == true);
      CHECK(c["tolerance"].get<double>() > 5.0);
    }
  CHECK(found);
  CHECK(doc["plots"][0]["curves"].size() == 2);
  CHECK(doc["plots"][0]["curves"][0]["y"].size() == 500);

  auto csv = run_mdplab({"experiment", "policy-evaluation", "--format", "csv"});
  REQUIRE(csv.exit_code == 0);
  CHECK(csv.out.rfind("experiment,id,kind,quantity,published,measured", 0) == 0);
  CHECK(csv.out.find("policy-evaluation,values-k-inf,exact,") != std::string::npos);

  auto pub = run_mdplab({"experiment", "cliff", "--published"});
  REQUIRE(pub.exit_code == 0);
  CHECK(pub.out.find("about −25") != std::string::npos);
}

TEST_CASE("mdplab experiment --plot writes every curve of the figure", "[cli][experiment]") {
  const std::string path = "/tmp/mdplab-experiment-plot-" + std::to_string(getpid()) + ".svg";
  auto r = run_mdplab({"experiment", "td-vs-mc", "--runs", "10", "--plot", path});
  REQUIRE(r.exit_code == 0);
  const std::string svg = slurp(path);
  std::remove(path.c_str());
  CHECK(svg.rfind("<svg xmlns=", 0) == 0);
  CHECK(svg.find("Example 6.2 (right)") != std::string::npos);
  CHECK(svg.find("Example 6.2 (left)") != std::string::npos);
  CHECK(svg.find("MC α=0.04") != std::string::npos);
}

TEST_CASE("mdplab experiment reports bad input on one line with exit code 2", "[cli][experiment]") {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"experiment", "clif"}, "unknown experiment 'clif'"},
      {{"experiment"}, "give an experiment name"},
      {{"experiment", "cliff", "--list"}, "not both"},
      {{"experiment", "gambler", "--runs", "5"}, "no runs"},
      {{"experiment", "cliff", "--runs", "0"}, "--runs"},
      {{"experiment", "cliff", "--format", "xml"}, "--format"},
      {{"experiment", "cliff", "--runs", "2", "--plot", "/nonexistent-dir/x.svg"}, "plot file"}};
  for (const auto& [args, message] : cases) {
    auto r = run_mdplab(args);
    INFO(args.back() << " → " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("mdplab: error:", 0) == 0);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE("mdplab experiment gives the same numbers for any thread count", "[cli][experiment]") {
  auto a =
      run_mdplab({"experiment", "max-bias", "--runs", "500", "--threads", "1", "--format", "json"});
  auto b =
      run_mdplab({"experiment", "max-bias", "--runs", "500", "--threads", "2", "--format", "json"});
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  CHECK(ja["checks"] == jb["checks"]);
  CHECK(ja["plots"] == jb["plots"]);
  CHECK(ja["tables"] == jb["tables"]);
}

TEST_CASE("Ctrl-C stops mdplab experiment with a partial result and exit code 130",
          "[cli][experiment]") {
  mdptest::RunOptions o;
  o.interrupt_after_ms = 700;  // the full run would take minutes; 700 ms has it under way
  const auto r = run_mdplab({"experiment", "td-lambda", "--runs", "1000", "--format", "json"}, o);
  CHECK(r.exit_code == 130);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["partial"] == true);
  CHECK(j["experiment"] == "td-lambda");
}
