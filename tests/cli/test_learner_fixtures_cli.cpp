// The learners against results recorded before their per-step interface existed
// (tests/data/learner-fixtures/learners.jsonl, see scripts/record-learner-fixtures.sh): every
// seeded command must give the same episodes, values and greedy actions, bit for bit.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "support/run.hpp"

using mdptest::run_mdplab;

namespace {

std::vector<nlohmann::json> fixtures() {
  std::ifstream in(std::string(MDPLAB_TEST_DATA_DIR) + "/learner-fixtures/learners.jsonl");
  REQUIRE(in);
  std::vector<nlohmann::json> all;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) all.push_back(nlohmann::json::parse(line));
  return all;
}

}  // namespace

TEST_CASE("the recorded learner fixtures cover all 19 algorithms", "[cli][learn][fixtures]") {
  std::set<std::string> algorithms;
  for (const auto& f : fixtures()) algorithms.insert(f["expect"]["algorithm"].get<std::string>());
  CHECK(algorithms.size() == 19);
}

TEST_CASE("seeded learners give the recorded results bit for bit", "[cli][learn][fixtures]") {
  for (const auto& f : fixtures()) {
    const auto args = f["args"].get<std::vector<std::string>>();
    std::string command = "mdplab";
    for (const auto& a : args) command += " " + a;
    INFO(command);
    const auto r = run_mdplab(args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto out = nlohmann::json::parse(r.out);
    for (const auto& [key, expected] : f["expect"].items()) {
      INFO("field " << key);
      REQUIRE(out.contains(key));
      // nlohmann compares doubles with ==: the numbers must be the recorded ones exactly.
      CHECK(out[key] == expected);
    }
  }
}
