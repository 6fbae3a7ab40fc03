// mdplab learn with the approximate learners on continuous tasks: the JSON document, thread
// independence, refused flags, Ctrl-C.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

using mdptest::run_mdplab;

TEST_CASE("mdplab learn --algo sarsa-linear on mountain car", "[cli][learn][vector]") {
  const std::vector<std::string> args{"learn",
                                      "--problem",
                                      "mountain-car",
                                      "--algo",
                                      "sarsa-linear",
                                      "--alpha",
                                      "0.5",
                                      "--epsilon",
                                      "0",
                                      "--episodes",
                                      "20",
                                      "--runs",
                                      "3",
                                      "--eval-every",
                                      "10",
                                      "--eval-episodes",
                                      "3",
                                      "--format",
                                      "json"};
  auto with_threads = [&](const char* n) {
    auto a = args;
    a.push_back("--threads");
    a.push_back(n);
    return a;
  };
  const auto r = run_mdplab(with_threads("1"));
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["algorithm"] == "sarsa-linear");
  CHECK(j["settings"]["alpha"] == "0.5");
  CHECK(j["settings"]["features"] == "tiles:tilings=8,tiles=8");
  CHECK(j["partial"] == false);
  REQUIRE(j["per_run"].size() == 3);
  const auto& run0 = j["per_run"][0];
  REQUIRE(run0["episode_return"].size() == 20);
  REQUIRE(run0["episode_length"].size() == 20);
  // Mountain car pays −1 a step: every return is minus its length, and the steps add up.
  long long steps = 0;
  for (std::size_t e = 0; e < 20; ++e) {
    CHECK(run0["episode_return"][e].get<double>() == -run0["episode_length"][e].get<double>());
    steps += run0["episode_length"][e].get<long long>();
  }
  CHECK(run0["env_steps"] == steps);
  CHECK(run0["updates"] == steps);  // one semi-gradient step per environment step
  // Evaluations after episodes 10 and 20, three episodes each, with an interval.
  REQUIRE(run0["evaluations"].size() == 2);
  CHECK(run0["evaluations"][1]["episode"] == 20);
  CHECK(run0["evaluations"][1]["episodes"] == 3);
  CHECK(run0["evaluations"][1]["ci95"].is_number());
  CHECK(j["final_greedy"]["runs"] == 3);
  // On mountain car a success is reaching the flag: the two rates are the same number.
  CHECK(j["termination"] == "goal");
  for (const auto& run : j["per_run"])
    for (const auto& e : run["evaluations"])
      CHECK(e["success_rate"].get<double>() == e["terminated_rate"].get<double>());
  CHECK(j["final_greedy"]["success_rate"]["mean"] == j["final_greedy"]["terminated_rate"]["mean"]);
  // The same document for two threads (bar the timings).
  auto strip = [](nlohmann::json d) {
    d.erase("seconds");
    d.erase("threads");
    for (auto& run : d["per_run"]) run.erase("seconds");
    return d;
  };
  const auto r2 = run_mdplab(with_threads("2"));
  REQUIRE(r2.exit_code == 0);
  CHECK(strip(nlohmann::json::parse(r2.out)) == strip(j));
}

TEST_CASE("mdplab learn refuses what an approximate learner does not read",
          "[cli][learn][vector]") {
  auto bad = run_mdplab({"learn", "--problem", "mountain-car", "--algo", "sarsa-linear", "--lambda",
                         "0.5", "--episodes", "1"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("sarsa-linear does not read --lambda") != std::string::npos);
  bad = run_mdplab({"learn", "--problem", "cliff-walk", "--algo", "sarsa-linear"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("not one (continuous tasks: cartpole") != std::string::npos);
  bad = run_mdplab({"learn", "--problem", "cliff-walk", "--algo", "sarsa", "--features", "onehot"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("sarsa does not read --features: it is read by gradient-mc") !=
        std::string::npos);
  bad = run_mdplab({"learn", "--problem", "cartpole:bins=3", "--algo", "q-learning-linear"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("bins") != std::string::npos);
  bad = run_mdplab({"learn", "--problem", "cartpole", "--algo", "sarsa-linear", "--features",
                    "tiles:width=2", "--episodes", "1"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("width") != std::string::npos);
  // A setting in the algorithm spec works like its flag.
  const auto ok =
      run_mdplab({"learn", "--problem", "cartpole", "--algo", "true-online-sarsa:lambda=0.8",
                  "--episodes", "3", "--runs", "1", "--eval-episodes", "1"});
  CHECK(ok.exit_code == 0);
  CHECK(ok.out.find("lambda=0.8") != std::string::npos);
}

TEST_CASE("mdplab learn on cart-pole counts an episode that lasted as the success",
          "[cli][learn][vector]") {
  const auto r =
      run_mdplab({"learn", "--problem", "cartpole", "--algo", "sarsa-linear", "--episodes", "20",
                  "--runs", "2", "--eval-every", "10", "--eval-episodes", "4", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  // Termination is the pole falling: success and termination are complementary.
  CHECK(j["termination"] == "failure");
  int evaluations = 0;
  for (const auto& run : j["per_run"])
    for (const auto& e : run["evaluations"]) {
      CHECK(e["success_rate"].get<double>() + e["terminated_rate"].get<double>() == 1.0);
      ++evaluations;
    }
  CHECK(evaluations == 4);
  const auto text = run_mdplab({"learn", "--problem", "cartpole", "--algo", "sarsa-linear",
                                "--episodes", "20", "--runs", "2"});
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("lasted to the step limit without failing") != std::string::npos);
}

TEST_CASE("Ctrl-C stops an approximate learner with a partial result and exit 130",
          "[cli][learn][vector]") {
  mdptest::RunOptions o;
  o.interrupt_after_ms = 700;
  const auto r = run_mdplab({"learn", "--problem", "cartpole", "--algo", "sarsa-linear",
                             "--episodes", "100000000", "--runs", "2", "--format", "json"},
                            o);
  CHECK(r.exit_code == 130);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["partial"] == true);
}

TEST_CASE("mdplab learn --algo gradient-mc --features on the 1000-state walk",
          "[cli][learn][linear-prediction]") {
  auto r = run_mdplab({"learn", "--problem", "random-walk:states=1000,jump=100", "--algo",
                       "semi-gradient-td-n", "--n", "4", "--alpha", "0.0002", "--features",
                       "tiles:tilings=5,tiles=5", "--episodes", "50", "--runs", "2", "--format",
                       "json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["parameters"]["features"] == "tiles:tilings=5,tiles=5");
  CHECK(j["parameters"]["n"] == 4);
  // A tabular learner does not read --features, and a linear one takes no count-based α.
  auto t = run_mdplab({"learn", "--problem", "random-walk:states=19", "--algo", "td0", "--features",
                       "onehot:bins=3"});
  CHECK(t.exit_code != 0);
  CHECK(t.err.find("--features") != std::string::npos);
  // … and the refusal names the tabular learners that do read it (the linear prediction ones).
  CHECK(t.err.find("td0 does not read --features: it is read by gradient-mc") != std::string::npos);
  auto a = run_mdplab(
      {"learn", "--problem", "random-walk:states=19", "--algo", "gradient-mc", "--alpha", "1/n"});
  CHECK(a.exit_code != 0);
  CHECK(a.err.find("'alpha' must be a constant") != std::string::npos);
}

TEST_CASE("a learner spec carries a feature spec with its own commas", "[cli][learn][vector]") {
  // features=tiles:tilings=4,tiles=4 keeps "tiles=4" (not a setting of sarsa-linear), and the
  // item after it that is a setting (alpha) is the learner's again.
  const auto r = run_mdplab({"learn", "--problem", "mountain-car", "--algo",
                             "sarsa-linear:features=tiles:tilings=4,tiles=4,alpha=0.2",
                             "--episodes", "1", "--runs", "1", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["settings"]["features"] == "tiles:tilings=4,tiles=4");
  CHECK(j["settings"]["alpha"] == "0.2");
  const auto bad = run_mdplab({"learn", "--problem", "mountain-car", "--algo",
                               "sarsa-linear:features=tiles:tilings=4,bogus=1", "--episodes", "1"});
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("features 'tiles' has no parameter 'bogus'") != std::string::npos);
}
