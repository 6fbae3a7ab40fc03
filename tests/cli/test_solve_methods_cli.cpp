// mdplab solve: every method, the comparison table, Q values, traces, horizons, caps, and the
// discount-1 models (the real binary, through run_mdplab).

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "support/run.hpp"
#include "support/shared_data.hpp"

using mdptest::run_mdplab;
using nlohmann::json;

namespace {
// The recycling robot with its defaults (alpha 0.9, beta 0.6, gamma 0.9): search in high and
// recharge in low, V(high) = 2 / (1 - 0.81 - 0.081) = 2 / 0.109 and V(low) = 0.9 V(high).
const double kHigh = 2.0 / 0.109, kLow = 0.9 * 2.0 / 0.109;
}  // namespace

TEST_CASE("mdplab solve: every method gives the robot's closed-form values", "[cli][solve]") {
  for (const char* method : {"vi", "gs", "pi", "mpi", "lp"}) {
    auto r = run_mdplab({"solve", "-p", "recycling-robot", "--method", method, "--epsilon", "1e-9",
                         "--format", "json"});
    INFO(method << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const json j = json::parse(r.out);
    CHECK(j["method"] == method);
    const double bound = j["error_bound"].get<double>();
    CHECK(bound <= 1e-9);
    CHECK(std::abs(j["value"][0].get<double>() - kHigh) <= bound + 1e-12);
    CHECK(std::abs(j["value"][1].get<double>() - kLow) <= bound + 1e-12);
    CHECK(j["policy"] == json({"search", "recharge"}));
    CHECK(j["optimal_actions"] == json({{"search"}, {"recharge"}}));
    CHECK(j["lower"][0].get<double>() <= kHigh + 1e-12);
    CHECK(j["upper"][0].get<double>() >= kHigh - 1e-12);
  }
}

TEST_CASE("mdplab solve --method all compares every method with exact policy iteration",
          "[cli][solve]") {
  auto t = run_mdplab({"solve", "-p", "recycling-robot", "--method", "all"});
  REQUIRE(t.exit_code == 0);
  for (const char* m : {"vi ", "gs ", "pi ", "mpi ", "lp "})
    CHECK(t.out.find(m) != std::string::npos);
  CHECK(t.out.find("max |V - V_pi|") != std::string::npos);
  CHECK(t.out.find("NO") == std::string::npos);

  auto r = run_mdplab({"solve", "-p", "recycling-robot", "--method", "all", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["methods"].size() == 5);
  for (const auto& m : j["methods"]) {
    INFO(m["method"]);
    CHECK(m["within_bounds"] == true);
    CHECK(m["policy_differs_states"] == 0);
    CHECK(m["max_abs_diff"].get<double>() <= m["error_bound"].get<double>() + 1e-12);
  }
  CHECK(j["reference"] == "pi");
}

TEST_CASE("mdplab solve --q prints Q values that satisfy the Bellman equation", "[cli][solve]") {
  auto r =
      run_mdplab({"solve", "-p", "recycling-robot", "--method", "pi", "--q", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  // Q(high, wait) = 1 + 0.9 V(high); Q(low, search) = 0.6 * 2 + 0.4 * (-3) + 0.9 (0.4 V(high) +
  // 0.6 V(low)); Q(low, recharge) = 0.9 V(high) = V(low).
  CHECK(j["q"][0]["wait"].get<double>() == Approx(1 + 0.9 * kHigh).epsilon(1e-12));
  CHECK(j["q"][0]["search"].get<double>() == Approx(kHigh).epsilon(1e-12));
  CHECK(j["q"][1]["search"].get<double>() ==
        Approx(0.0 + 0.9 * (0.4 * kHigh + 0.6 * kLow)).epsilon(1e-12));
  CHECK(j["q"][1]["recharge"].get<double>() == Approx(kLow).epsilon(1e-12));
  CHECK(!j["q"][0].contains("recharge"));  // high has no recharge action
  auto t = run_mdplab({"solve", "-p", "recycling-robot", "--q"});
  CHECK(t.out.find("Q(recharge)") != std::string::npos);
}

TEST_CASE("mdplab solve --trace records every iteration in text and JSON", "[cli][solve]") {
  auto r = run_mdplab(
      {"solve", "-p", "recycling-robot", "--method", "vi", "--trace", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["trace"].size() == j["iterations"].get<std::size_t>());
  for (const char* key : {"iteration", "max_change", "span", "policy_changes", "bound", "seconds"})
    CHECK(j["trace"][0].contains(key));
  // The span shrinks to below epsilon (1 - gamma) / gamma at the last sweep.
  CHECK(j["trace"].back()["span"].get<double>() < 1e-6 * 0.1 / 0.9);
  auto t = run_mdplab({"solve", "-p", "recycling-robot", "--trace"});
  CHECK(t.out.find("policy changes") != std::string::npos);
}

TEST_CASE("mdplab solve --horizon gives the backward-induction values by hand", "[cli][solve]") {
  auto r = run_mdplab({"solve", "-p", "recycling-robot", "--horizon", "2", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["stages"].size() == 3);
  // One step to go: the best immediate reward, 2 (search) in high, 1 (wait) in low, since
  // searching when low earns 0.6 * 2 + 0.4 * (-3) = 0.
  CHECK(j["stages"][1]["value"] == json({2.0, 1.0}));
  CHECK(j["stages"][1]["policy"] == json({"search", "wait"}));
  // Two steps: high searches, 2 + 0.9 (0.9 * 2 + 0.1 * 1) = 3.71; low waits, 1 + 0.9 = 1.9,
  // which beats recharging (0.9 * 2 = 1.8) and searching (0.9 (0.4 * 2 + 0.6 * 1) = 1.26).
  CHECK(j["value"][0].get<double>() == Approx(3.71).epsilon(1e-14));
  CHECK(j["value"][1].get<double>() == Approx(1.9).epsilon(1e-14));
  CHECK(j["policy"] == json({"search", "wait"}));
  CHECK(j["stages"][2]["value"] == json({0.0, 0.0}));
  CHECK(j["error_bound"].get<double>() < 1e-13);
}

TEST_CASE("mdplab solve --max-iterations stops with the bound reached", "[cli][solve]") {
  for (const char* method : {"vi", "gs", "mpi"}) {
    auto r = run_mdplab({"solve", "-p", "recycling-robot", "--method", method, "--max-iterations",
                         "2", "--mpi-sweeps", "1"});
    INFO(method);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("mdplab: error: ", 0) == 0);
    CHECK(r.err.find("iteration cap (2 ") != std::string::npos);
    CHECK(r.err.find("with error bound") != std::string::npos);
    CHECK(r.err.find("--max-iterations") != std::string::npos);
  }
}

TEST_CASE("mdplab solve handles the discount-1 Cassandra files", "[cli][solve][shared]") {
  const auto dir = mdptest::shared_data_dir();
  if (!dir) {
    WARN("skipped: " MDPLAB_SHARED_DATA_DIR " is absent");
    return;
  }
  const std::string concert = (*dir / "cassandra" / "concert.POMDP").string();
  auto r = run_mdplab({"solve", "-m", concert, "--method", "pi", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["value"] == json({0.0, 0.0}));
  CHECK(j["total_reward"]["zero_reward_components"] ==
        json::array({json::array({"interested", "bored"})}));
  CHECK(j["optimal_actions"][1] == json({"nothing"}));
  auto e = run_mdplab({"solve", "-m", (*dir / "cassandra" / "ejs1.POMDP").string()});
  CHECK(e.exit_code == 2);
  CHECK(e.err.find("can collect reward forever without terminating") != std::string::npos);
}

TEST_CASE("mdplab solve --method rejects unknown methods", "[cli][solve]") {
  auto r = run_mdplab({"solve", "-p", "recycling-robot", "--method", "simplex"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.rfind("mdplab: error:", 0) == 0);
}

TEST_CASE("mdplab solve --time-limit stops after the iteration that passes it, with its bound",
          "[cli][solve]") {
  // A limit of 1 µs has passed by the end of the first improvement step; this model's policy
  // iteration needs several, so the run stops early and says so.
  auto r = run_mdplab({"solve", "-p", "random:states=2000,gamma=0.99", "--method", "pi",
                       "--time-limit", "0.000001", "--format", "json"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.rfind("mdplab: error: pi stopped at the time limit of 1e-06 s after 1 iterations",
                    0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  const json j = json::parse(r.out);
  CHECK(j["partial"] == true);
  CHECK(j["stopped_by"] == "time_limit");
  CHECK(j["iterations"] == 1);
  CHECK(j["error_bound"].is_number());
  auto ok = run_mdplab({"solve", "-p", "recycling-robot", "--time-limit", "60"});
  CHECK(ok.exit_code == 0);
}
