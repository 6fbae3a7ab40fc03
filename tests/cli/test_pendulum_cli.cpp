// mdplab pendulum and mdplab experiment cartpole, run as a user runs them.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

using mdptest::run_mdplab;

TEST_CASE("mdplab pendulum balance prints the comparison as json", "[cli][pendulum]") {
  // A reduced run: N = 3, 20 flights of 30 s, Q(λ) budget 300 episodes.
  const auto r = run_mdplab({"pendulum", "--task", "balance", "--samples", "3", "--flights", "20",
                             "--seconds", "30", "--q-episodes", "300", "--format", "json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["states"] == 1324);
  CHECK(j["actions"] == 5);
  CHECK(j["nonzeros"].get<long long>() > 6615);
  CHECK(j["transitions_sampled"] == 1323 * 5 * 3);
  CHECK(j["solve_seconds"].get<double>() >= 0.0);
  CHECK(j["success_rate"].get<double>() >= 0.9);
  CHECK(j["flight"]["flights"] == 20);
  REQUIRE(j.contains("q_lambda"));
  const auto& q = j["q_lambda"];
  CHECK(q["states"] == 1324);
  CHECK(q["actions"] == 5);
  CHECK(q["episodes"].get<long long>() <= 300);
  CHECK(q["transitions_sampled"].get<long long>() > 0);
  CHECK(q.contains("success_rate"));
  CHECK(q["nonzeros"].is_null());  // a model-free learner has no model
  CHECK(q["solve_seconds"].is_null());
  CHECK(q["learners"] == 1);
  CHECK(q["per_learner"].size() == 1);
  CHECK(q["per_learner"][0]["episodes"] == q["episodes"]);
  CHECK(j["partial"] == false);
}

TEST_CASE("mdplab pendulum with several Q(lambda) learners reports medians", "[cli][pendulum]") {
  const auto r = run_mdplab({"pendulum", "--task", "swingup", "--samples", "20", "--flights", "10",
                             "--q-learners", "3", "--q-episodes", "50", "--format", "json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto q = nlohmann::json::parse(r.out)["q_lambda"];
  CHECK(q["learners"] == 3);
  REQUIRE(q["per_learner"].size() == 3);
  // 50 episodes of 200 steps each, for every learner: the median is 10 000 too.
  for (const auto& l : q["per_learner"]) CHECK(l["transitions_sampled"] == 10000);
  CHECK(q["transitions_sampled"] == 10000);
  CHECK(q.contains("median_time_to_upright"));
}

TEST_CASE("mdplab pendulum swingup text and json", "[cli][pendulum]") {
  const auto r = run_mdplab({"pendulum", "--task", "swingup", "--samples", "50", "--flights", "10",
                             "--no-q-lambda", "--method", "pi", "--format", "json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["states"] == 126);
  CHECK(j["method"] == "pi");
  CHECK(j["median_time_to_upright"].is_number());
  CHECK_FALSE(j.contains("q_lambda"));
  const auto t = run_mdplab(
      {"pendulum", "--task", "swingup", "--samples", "20", "--flights", "5", "--no-q-lambda"});
  REQUIRE(t.exit_code == 0);
  CHECK_THAT(t.out, Catch::Contains("median time to upright"));
  CHECK(t.err.empty());  // no progress output when stderr is not a terminal
}

TEST_CASE("mdplab pendulum fitted reports the identified plant", "[cli][pendulum]") {
  const auto r = run_mdplab({"pendulum", "--model", "fitted", "--samples", "3", "--flights", "10",
                             "--seconds", "20", "--no-q-lambda", "--format", "json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.contains("fit"));
  CHECK(j["fit"]["relative_error"]["l"].get<double>() < 0.05);
  CHECK(j["transitions_sampled"] == 100);  // 2 × 5 s of recorded data
  CHECK(j["model_transitions"] == 1323 * 5 * 3);
}

TEST_CASE("mdplab pendulum rejects bad input", "[cli][pendulum]") {
  CHECK(run_mdplab({"pendulum", "--task", "spin"}).exit_code == 2);
  const auto r = run_mdplab({"pendulum", "--forces", "1/x", "--no-q-lambda"});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::StartsWith("mdplab: error:"));
  CHECK(run_mdplab({"pendulum", "--angle-cells", "62", "--no-q-lambda"}).exit_code == 2);
  CHECK(run_mdplab({"pendulum", "--help"}).exit_code == 0);
  const auto swing = run_mdplab({"pendulum", "--task", "swingup", "--reward", "lspi"});
  CHECK(swing.exit_code == 2);
  CHECK_THAT(swing.err, Catch::Contains("--task balance only"));
  CHECK(run_mdplab({"pendulum", "--episodes", "10", "--no-q-lambda"}).exit_code == 2);
}

TEST_CASE("mdplab solve accepts the learned pendulum problems", "[cli][pendulum]") {
  const auto r = run_mdplab({"solve", "--problem",
                             "pendulum-balance:samples=2,angle_cells=11,velocity_cells=5",
                             "--format", "json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["states"].size() == 56);
  CHECK(j["policy"].back().is_null());  // FAIL is terminal
}

TEST_CASE("mdplab experiment cartpole", "[cli][cartpole]") {
  const auto r =
      run_mdplab({"experiment", "cartpole", "--runs", "2", "--episodes", "30", "--format", "json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["configs"].size() == 4);
  CHECK(j["configs"][0]["moving_average"].size() == 30);
  CHECK(j["states"] == 6 * 6 * 6 * 6 + 1);
  const auto t = run_mdplab({"experiment", "cartpole", "--runs", "2", "--episodes", "20"});
  REQUIRE(t.exit_code == 0);
  CHECK_THAT(t.out, Catch::Contains("moving-average return"));
}
