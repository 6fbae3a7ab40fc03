#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

using mdptest::run_mdplab;

TEST_CASE("mdplab solve --problem prints JSON with the documented fields", "[cli][solve]") {
  auto r = run_mdplab({"solve", "--problem", "recycling-robot", "--format", "json"});
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"states", "actions", "value", "policy", "method", "iterations", "seconds",
                          "discount", "sense", "error_bound"})
    CHECK(j.contains(key));
  CHECK(j["states"] == nlohmann::json({"high", "low"}));
  // The default --method auto: two states are small enough for policy iteration, and the
  // output says so.
  CHECK(j["method"] == "pi");
  CHECK(j["method_choice"]["requested"] == "auto");
  CHECK(j["method_choice"]["method"] == "pi");
  CHECK(j["method_choice"]["reason"].get<std::string>().find("2 states") != std::string::npos);
  CHECK(j["sense"] == "reward");
  CHECK(j["error_bound"].get<double>() <= 1e-6);
  // Default parameters: search in high, recharge in low; V(high) = 2 / (1 - 0.81 - 0.081).
  CHECK(j["policy"] == nlohmann::json({"search", "recharge"}));
  CHECK(j["value"][0].get<double>() == Approx(2.0 / 0.109).margin(1e-6));
  CHECK(j["value"][1].get<double>() == Approx(0.9 * 2.0 / 0.109).margin(1e-6));
}

TEST_CASE("mdplab solve without --method says which method auto picked and why", "[cli][solve]") {
  auto r = run_mdplab({"solve", "--problem", "random:states=20000,gamma=0.99"});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("auto    picked mpi: 20000 states, discount 0.99") != std::string::npos);
  CHECK(r.out.find("method  mpi:") != std::string::npos);
  auto small = run_mdplab({"solve", "--problem", "random:states=50,gamma=0.1"});
  REQUIRE(small.exit_code == 0);
  CHECK(small.out.find("auto    picked vi:") != std::string::npos);
  // The choice is part of the solution's account: after the model header, before the method.
  const auto header = small.out.find("model   "), picked = small.out.find("auto    picked"),
             method = small.out.find("method  vi:");
  CHECK(header < picked);
  CHECK(picked < method);
}

TEST_CASE("mdplab reports usage errors on one line with exit code 2", "[cli]") {
  auto r = run_mdplab({"solve", "--problem", "no-such-problem"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.rfind("mdplab: error: unknown problem 'no-such-problem'", 0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);

  auto u = run_mdplab({"solve", "--bogus-flag"});
  CHECK(u.exit_code == 2);
  CHECK(u.err.rfind("mdplab: error:", 0) == 0);

  auto k = run_mdplab({"solve", "--problem", "recycling-robot:alpha=2"});
  CHECK(k.exit_code == 2);
  CHECK(k.err.find("alpha must be in [0, 1]") != std::string::npos);

  auto p = run_mdplab({"solve", "--problem", "recycling-robot:alfa=0.5"});
  CHECK(p.exit_code == 2);
  CHECK(p.err.find("has no parameter 'alfa'") != std::string::npos);

  // Number and choice checks name the value and what it must be, not CLI11's internals (a
  // range up to 1.8e308 written out, an enum's map with its numbers).
  auto n = run_mdplab({"solve", "--problem", "recycling-robot", "--epsilon", "0"});
  CHECK(n.exit_code == 2);
  CHECK(n.err == "mdplab: error: --epsilon: must be positive, got 0 (see mdplab --help)\n");
  auto f = run_mdplab({"solve", "--problem", "recycling-robot", "--format", "xml"});
  CHECK(f.exit_code == 2);
  CHECK(f.err ==
        "mdplab: error: --format: must be one of text, json, got xml (see mdplab --help)\n");
  auto h = run_mdplab({"solve", "--help"});
  CHECK(h.out.find("--format {text,json}=text") != std::string::npos);
  CHECK(h.out.find("->") == std::string::npos);
}

TEST_CASE("every command has --help", "[cli]") {
  for (const char* cmd : {"solve", "problems"}) {
    auto r = run_mdplab({cmd, "--help"});
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("--format") != std::string::npos);
  }
  auto top = run_mdplab({"--help"});
  CHECK(top.exit_code == 0);
  CHECK(top.out.find("solve") != std::string::npos);
}

TEST_CASE("mdplab solve --method vi reports how its sweeps used the threads", "[cli][solve]") {
  // Above the parallel floor (2^17 rows + nonzeros: 20000 states x 4 actions x 8 successors is
  // 7.2e5) on two threads the choice is measured; each sweep is either serial or parallel, so
  // the two counts add up to the sweeps value iteration ran (one per iteration; any
  // policy-iteration steps that certify the result are counted apart).
  mdptest::RunOptions two;
  two.env = {"OMP_NUM_THREADS=2"};
  auto r = run_mdplab(
      {"solve", "--problem", "random:states=20000,seed=3", "--method", "vi", "--format", "json"},
      two);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.contains("sweep_threads"));
  const auto& t = j["sweep_threads"];
  CHECK(t["requested"] == "automatic");
  CHECK(t["threads"] == 2);
  CHECK(t["measured"] == true);
  CHECK(t["serial_sweeps"].get<std::int64_t>() + t["parallel_sweeps"].get<std::int64_t>() ==
        j["iterations"].get<std::int64_t>() - j["polish_steps"].get<std::int64_t>());
  CHECK(t["summary"].get<std::string>().find("measured") != std::string::npos);
  auto text =
      run_mdplab({"solve", "--problem", "random:states=20000,seed=3", "--method", "vi"}, two);
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("        sweeps: ") != std::string::npos);

  // A two-state model is below the floor: always serial, said in JSON and left out of the text.
  auto small =
      run_mdplab({"solve", "--problem", "recycling-robot", "--method", "vi", "--format", "json"});
  REQUIRE(small.exit_code == 0);
  const auto s = nlohmann::json::parse(small.out)["sweep_threads"];
  CHECK(s["measured"] == false);
  CHECK(s["parallel_sweeps"] == 0);
  auto small_text = run_mdplab({"solve", "--problem", "recycling-robot", "--method", "vi"});
  CHECK(small_text.out.find("sweeps: ") == std::string::npos);
}
