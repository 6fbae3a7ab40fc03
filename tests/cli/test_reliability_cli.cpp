// Interrupts and determinism: Ctrl-C stops a long run promptly with the best result so
// far marked partial and exit code 130; the same command and seed give the same JSON whatever
// the number of threads, and across repeated runs.

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

using mdptest::run_mdplab;
using mdptest::RunOptions;

namespace {

/// Removes the fields that report wall time or the thread count, which are the only
/// fields allowed to differ between runs (`sweep_threads` says how value iteration's sweeps
/// were scheduled on the team: serial or parallel, chosen from their timings).
void strip_timing(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k.find("seconds") != std::string::npos || k == "threads" || k == "elapsed" ||
          k == "sweep_threads") {
        it = j.erase(it);
      } else {
        strip_timing(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) strip_timing(e);
  }
}

/// `out` parsed, without those fields (stripped in place: the learn outputs are megabytes, and
/// the sanitized harness builds at -O0).
nlohmann::json without_timing(const std::string& out) {
  nlohmann::json j = nlohmann::json::parse(out);
  strip_timing(j);
  return j;
}

}  // namespace

TEST_CASE("Ctrl-C during a long solve prints the partial result and exits 130",
          "[cli][interrupt]") {
  RunOptions o;
  o.interrupt_after_ms = 800;
  const auto start = std::chrono::steady_clock::now();
  // Discount 0.99999 at epsilon 1e-9 needs far more sweeps than the test waits for.
  auto r = run_mdplab({"solve", "--problem", "random:states=50000,gamma=0.99999", "--epsilon",
                       "1e-9", "--format", "json"},
                      o);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(r.exit_code == 130);
  REQUIRE_FALSE(r.out.empty());
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["partial"] == true);
  CHECK(j["value"].size() == 50000);
  CHECK(j["error_bound"].get<double>() > 0.0);  // the bound reached so far, honestly reported
  CHECK(waited < 30.0);                         // promptly, not at the end of the run
}

TEST_CASE("Ctrl-C during learn prints the partial result and exits 130", "[cli][interrupt]") {
  RunOptions o;
  // Long enough for both runs to finish episodes in the sanitizer build on a loaded machine
  // (at 800 ms its runs had sometimes not yet ended a common episode); the run is 10^8
  // episodes, so it is still interrupted.
  o.interrupt_after_ms = 2500;
  auto r = run_mdplab({"learn", "--problem", "cliff-walk", "--algo", "q-learning", "--episodes",
                       "100000000", "--runs", "2", "--format", "json"},
                      o);
  CHECK(r.exit_code == 130);
  REQUIRE_FALSE(r.out.empty());
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["partial"] == true);
  CHECK(j["episode_return_mean"].size() > 0);
}

TEST_CASE("the same seed gives the same JSON on one and two threads and when repeated",
          "[cli][determinism]") {
  const std::vector<std::string> learn = {"learn",  "--problem", "gridworld:map=sb-4.1",
                                          "--algo", "sarsa",     "--episodes",
                                          "200",    "--runs",    "6",
                                          "--seed", "17",        "--format",
                                          "json"};
  auto with_threads = [&](std::vector<std::string> args, const char* t) {
    args.push_back("--threads");
    args.push_back(t);
    return args;
  };
  const auto one = run_mdplab(with_threads(learn, "1"));
  const auto two = run_mdplab(with_threads(learn, "2"));
  const auto again = run_mdplab(with_threads(learn, "2"));
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  CHECK(without_timing(one.out) == without_timing(two.out));
  CHECK(without_timing(two.out) == without_timing(again.out));

  // A prediction learner too: on two threads its exact reference (the policy's value) is
  // solved beside the runs, on one before them; the output must not show which.
  std::vector<std::string> predict = learn;
  predict[4] = "td0";
  const auto p1 = run_mdplab(with_threads(predict, "1"));
  const auto p2 = run_mdplab(with_threads(predict, "2"));
  REQUIRE(p1.exit_code == 0);
  REQUIRE(p2.exit_code == 0);
  CHECK(without_timing(p1.out) == without_timing(p2.out));

  // The solvers parallelise over states with OpenMP: the thread count must not show either.
  // (Large enough for the parallel loops to engage; the LP is left out: Clp is slow on random
  // graphs of this size.)
  for (const char* method : {"vi", "gs", "pi", "mpi"}) {
    INFO(method);
    const std::vector<std::string> solve = {
        "solve", "--problem", "random:states=20000,seed=3", "--method", method, "--format", "json"};
    RunOptions t1, t2;
    t1.env = {"OMP_NUM_THREADS=1"};
    t2.env = {"OMP_NUM_THREADS=2"};
    const auto s1 = run_mdplab(solve, t1);
    const auto s2 = run_mdplab(solve, t2);
    REQUIRE(s1.exit_code == 0);
    CHECK(without_timing(s1.out) == without_timing(s2.out));
  }
}
