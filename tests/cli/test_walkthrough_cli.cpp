// mdplab walkthrough: the numbers of each narration, read from its JSON and compared with
// hand computations (worked examples done on paper).

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace {

nlohmann::json run_json(std::vector<std::string> args) {
  args.insert(args.begin(), "walkthrough");
  args.push_back("--format");
  args.push_back("json");
  const auto r = mdptest::run_mdplab(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(r.out);
}

const nlohmann::json& action(const nlohmann::json& backup, const std::string& name) {
  for (const auto& a : backup["actions"])
    if (a["action"] == name) return a;
  FAIL("no action " << name);
  return backup;
}

}  // namespace

TEST_CASE("walkthrough value-iteration writes out the recycling robot's first sweeps",
          "[cli][walkthrough]") {
  const auto j = run_json({"value-iteration"});
  CHECK(j["walkthrough"] == "value-iteration");
  CHECK(j["setup"]["model"] == "recycling-robot");
  const auto& sweeps = j["sweeps"]["steps"];
  REQUIRE(sweeps.size() >= 3);
  // Defaults α 0.9, β 0.6, r_search 2, r_wait 1, r_rescue −3, γ 0.9, from V = 0.
  // Sweep 1: V(high) = max(0.9·(2 + 0) + 0.1·(2 + 0), 1·(1 + 0)) = 2;
  //          V(low)  = max(0.4·(−3 + 0) + 0.6·(2 + 0), 1·(1 + 0), 1·(0 + 0)) = max(0, 1, 0) = 1.
  const auto& s1 = sweeps[0];
  CHECK(s1["sweep"] == 1);
  CHECK(s1["after"]["high"].get<double>() == Approx(2.0));
  CHECK(s1["after"]["low"].get<double>() == Approx(1.0));
  const auto& high = s1["backups"][0];
  const auto& low = s1["backups"][1];
  CHECK(high["state"] == "high");
  CHECK(action(high, "search")["q"].get<double>() == Approx(2.0));
  CHECK(action(high, "wait")["q"].get<double>() == Approx(1.0));
  CHECK(high["best"] == "search");
  CHECK(action(low, "search")["q"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(action(low, "wait")["q"].get<double>() == Approx(1.0));
  CHECK(action(low, "recharge")["q"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(low["best"] == "wait");
  // Every term of a backup is written out: low, search = 0.4·(−3 + 0.9·0) + 0.6·(2 + 0.9·0).
  const auto& terms = action(low, "search")["terms"];
  REQUIRE(terms.size() == 2);
  CHECK(terms[0]["next"] == "high");
  CHECK(terms[0]["p"].get<double>() == Approx(0.4));
  CHECK(terms[0]["r"].get<double>() == -3.0);
  CHECK(terms[1]["next"] == "low");
  CHECK(terms[1]["r"].get<double>() == 2.0);
  CHECK(s1["span"].get<double>() == Approx(1.0));
  CHECK(s1["stops"] == false);
  // Sweep 2 from (2, 1): high = max(2 + 0.9·(0.9·2 + 0.1·1), 1 + 0.9·2) = max(3.71, 2.8);
  // low = max(0.9·(0.4·2 + 0.6·1), 1 + 0.9·1, 0.9·2) = max(1.26, 1.9, 1.8).
  const auto& s2 = sweeps[1];
  CHECK(s2["before"]["high"].get<double>() == Approx(2.0));
  CHECK(action(s2["backups"][0], "search")["q"].get<double>() == Approx(3.71));
  CHECK(action(s2["backups"][0], "wait")["q"].get<double>() == Approx(2.8));
  CHECK(action(s2["backups"][1], "search")["q"].get<double>() == Approx(1.26));
  CHECK(action(s2["backups"][1], "recharge")["q"].get<double>() == Approx(1.8));
  CHECK(s2["after"]["low"].get<double>() == Approx(1.9));
  // Sweep 3: recharging wins in low, 0.9·3.71 = 3.339.
  CHECK(sweeps[2]["backups"][1]["best"] == "recharge");
  CHECK(sweeps[2]["after"]["low"].get<double>() == Approx(3.339));
  // The certified end: V* = (2/0.109, 1.8/0.109) (search in high, recharge in low).
  const auto& r = j["result"];
  CHECK(sweeps.back()["stops"] == true);
  CHECK(r["sweeps"] == sweeps.size());
  const double bound = r["error_bound"].get<double>();
  CHECK(bound <= 1e-6);
  CHECK(std::abs(r["value"]["high"].get<double>() - 2.0 / 0.109) <= bound);
  CHECK(std::abs(r["value"]["low"].get<double>() - 1.8 / 0.109) <= bound);
  CHECK(r["lower"]["high"].get<double>() <= 2.0 / 0.109);
  CHECK(r["upper"]["high"].get<double>() >= 2.0 / 0.109);
  CHECK(r["policy"]["high"] == "search");
  CHECK(r["policy"]["low"] == "recharge");
  CHECK(r["factor"].get<double>() == Approx(9.0));
}

TEST_CASE("walkthrough value-iteration follows the problem parameters", "[cli][walkthrough]") {
  // r_wait = 3 makes waiting best everywhere from the start: sweep 1 gives V(high) = 3
  // (search 2 < wait 3) and V(low) = 3, so Δ = (3, 3) has span 0 and value iteration stops at
  // once: the MacQueen bounds 3 + 0.9/0.1·3 = 30 are V* = 3/(1 − 0.9) exactly.
  const auto j =
      run_json({"value-iteration", "--problem", "recycling-robot:r_wait=3", "--epsilon", "1e-3"});
  CHECK(j["sweeps"]["total"] == 1);
  CHECK(j["sweeps"]["steps"][0]["after"]["high"].get<double>() == Approx(3.0));
  CHECK(j["sweeps"]["steps"][0]["span"].get<double>() == 0.0);
  CHECK(j["setup"]["epsilon"].get<double>() == 1e-3);
  CHECK(j["result"]["value"]["high"].get<double>() == Approx(30.0));
  CHECK(j["result"]["lower"]["low"].get<double>() == Approx(30.0));
  CHECK(j["result"]["error_bound"].get<double>() < 1e-12);
  CHECK(j["result"]["policy"]["low"] == "wait");
  // --steps limits the JSON as the text: 1 of the 9 sweeps of the defaults.
  const auto k = run_json({"value-iteration", "--steps", "1"});
  CHECK(k["sweeps"]["shown"] == 1);
  CHECK(k["sweeps"]["steps"].size() == 1);
  CHECK(k["sweeps"]["total"].get<int>() > 1);
}

TEST_CASE("walkthrough policy-iteration solves the first 2x2 system as by hand",
          "[cli][walkthrough]") {
  const auto j = run_json({"policy-iteration"});
  const auto& it = j["iterations"]["steps"];
  REQUIRE(it.size() == 2);
  // π_0 greedy for V = 0: search in high, wait in low. Its system (I − γP_π)v = r_π:
  //   (1 − 0.81)·v(high) − 0.09·v(low) = 2,   (1 − 0.9)·v(low) = 1
  // by hand: v(low) = 10, v(high) = (2 + 0.09·10)/0.19 = 2.9/0.19 = 15.263...
  const auto& e1 = it[0];
  CHECK(e1["policy"]["high"] == "search");
  CHECK(e1["policy"]["low"] == "wait");
  const auto& sys = e1["system"];
  CHECK(sys[0]["coefficients"]["high"].get<double>() == Approx(0.19));
  CHECK(sys[0]["coefficients"]["low"].get<double>() == Approx(-0.09));
  CHECK(sys[0]["rhs"].get<double>() == 2.0);
  CHECK(sys[1]["coefficients"].size() == 1);
  CHECK(sys[1]["coefficients"]["low"].get<double>() == Approx(0.1));
  CHECK(sys[1]["rhs"].get<double>() == 1.0);
  CHECK(e1["value"]["high"].get<double>() == Approx(2.9 / 0.19).epsilon(1e-13));
  CHECK(e1["value"]["low"].get<double>() == Approx(10.0).epsilon(1e-13));
  CHECK(e1["evaluation"]["method"] == "direct");
  // Improvement from v_π: recharge 0.9·15.263 = 13.737 beats wait 10 in low.
  CHECK(action(e1["improvement"][1], "recharge")["q"].get<double>() == Approx(0.9 * 2.9 / 0.19));
  CHECK(e1["changed"] == nlohmann::json::array({"low"}));
  CHECK(e1["improved"]["low"] == "recharge");
  // Then v = (2/0.109, 1.8/0.109), stable.
  CHECK(it[1]["value"]["high"].get<double>() == Approx(2.0 / 0.109).epsilon(1e-13));
  CHECK(it[1]["changed"].empty());
  CHECK(j["result"]["iterations"] == 2);
  CHECK(j["result"]["error_bound"].get<double>() < 1e-10);
  CHECK(j["result"]["policy"]["low"] == "recharge");
}

TEST_CASE("walkthrough monte-carlo gives the hand-computed first-visit and every-visit numbers",
          "[cli][walkthrough]") {
  const auto j = run_json({"monte-carlo", "A,-2,B,+3,A,-2,B,+3,A,-2"});
  // γ = 1: G_0..G_4 = 0, 2, −1, 1, −2 (A B A B A).
  const auto& ret = j["episodes"]["steps"][0]["returns"];
  REQUIRE(ret.size() == 5);
  const double G[] = {0, 2, -1, 1, -2};
  for (std::size_t t = 0; t < 5; ++t) CHECK(ret[t]["G"].get<double>() == G[t]);
  CHECK(ret[0]["first_visit"] == true);
  CHECK(ret[2]["first_visit"] == false);
  const auto& r = j["result"];
  // First visit: G(A) = 0, G(B) = 2.
  CHECK(r["first_visit"]["returns"]["A"] == nlohmann::json::array({0.0}));
  CHECK(r["first_visit"]["returns"]["B"] == nlohmann::json::array({2.0}));
  CHECK(r["first_visit"]["V"]["A"].get<double>() == 0.0);
  CHECK(r["first_visit"]["V"]["B"].get<double>() == 2.0);
  // Every visit: A averages 0, −1, −2 to −1; B averages 2, 1 to 1.5.
  CHECK(r["every_visit"]["returns"]["A"] == nlohmann::json::array({0.0, -1.0, -2.0}));
  CHECK(r["every_visit"]["returns"]["B"] == nlohmann::json::array({2.0, 1.0}));
  CHECK(r["every_visit"]["V"]["A"].get<double>() == -1.0);
  CHECK(r["every_visit"]["V"]["B"].get<double>() == 1.5);
  // The online form: every-visit's last update of A is V = −1.5 + (0 − (−1.5))/3 = −1.
  const auto& ev = j["episodes"]["steps"][0]["updates"]["every_visit"];
  REQUIRE(ev.size() == 5);
  CHECK(ev[4]["state"] == "A");
  CHECK(ev[4]["N"] == 3);
  CHECK(ev[4]["old"].get<double>() == -1.5);
  CHECK(ev[4]["new"].get<double>() == -1.0);
  // Constant-α MC, α = 0.5 (default), backwards: A −1, −1, −0.5; B 0.5, 1.25.
  CHECK(r["constant_alpha"]["V"]["A"].get<double>() == -0.5);
  CHECK(r["constant_alpha"]["V"]["B"].get<double>() == 1.25);
  // --alpha 1 makes constant-α MC keep the last (earliest-in-time) return: A 0, B 2.
  const auto k = run_json({"monte-carlo", "A,-2,B,+3,A,-2,B,+3,A,-2", "--alpha", "1"});
  CHECK(k["result"]["constant_alpha"]["V"]["A"].get<double>() == 0.0);
  CHECK(k["result"]["constant_alpha"]["V"]["B"].get<double>() == 2.0);
}

TEST_CASE("walkthrough monte-carlo leaves a state out of an episode that never visits it",
          "[cli][walkthrough]") {
  // γ = 0.5: episode 2 (B,+1,C,+2) gives G(B) = 1 + 0.5·2 = 2 and never visits A.
  const auto j =
      run_json({"monte-carlo", "A,-2,B,+3,A,-2,B,+3,A,-2", "B,+1,C,+2", "--gamma", "0.5"});
  const auto& eps = j["episodes"]["steps"];
  REQUIRE(eps.size() == 2);
  CHECK(eps[0]["unvisited"] == nlohmann::json::array({"C"}));
  CHECK(eps[1]["unvisited"] == nlohmann::json::array({"A"}));
  for (const auto& u : eps[1]["updates"]["first_visit"]) CHECK(u["state"] != "A");
  // Episode 1 with γ = 0.5, backwards: G_4 = −2, G_3 = 3 − 1 = 2, G_2 = −2 + 1 = −1,
  // G_1 = 3 − 0.5 = 2.5, G_0 = −2 + 1.25 = −0.75.
  const auto& r = j["result"];
  CHECK(r["first_visit"]["returns"]["A"] == nlohmann::json::array({-0.75}));
  CHECK(r["first_visit"]["returns"]["B"] == nlohmann::json::array({2.5, 2.0}));
  CHECK(r["first_visit"]["V"]["B"].get<double>() == 2.25);
  CHECK(r["first_visit"]["returns"]["C"] == nlohmann::json::array({2.0}));
  CHECK(r["every_visit"]["V"]["A"].get<double>() == Approx((-0.75 - 1.0 - 2.0) / 3.0));
}

TEST_CASE("walkthrough td0 prints the three hand-computed updates", "[cli][walkthrough]") {
  // A→A (+3), A→B (−2), B→terminal (+1), α = 0.5, γ = 1, from zero:
  // V(A) = 0 + 0.5·(3 + 0 − 0) = 1.5; V(A) = 1.5 + 0.5·(−2 + 0 − 1.5) = −0.25;
  // V(B) = 0 + 0.5·(1 + 0 − 0) = 0.5.
  for (const auto& input : std::vector<std::vector<std::string>>{
           {"A,+3,A", "A,-2,B", "B,+1,terminal"}, {"A,+3,A,-2,B,+1"}, {}}) {
    std::vector<std::string> args{"td0", "--alpha", "0.5", "--gamma", "1"};
    args.insert(args.end(), input.begin(), input.end());
    const auto j = run_json(args);
    const auto& u = j["updates"]["steps"];
    REQUIRE(u.size() == 3);
    CHECK(u[0]["state"] == "A");
    CHECK(u[0]["next"] == "A");
    CHECK(u[0]["td_error"].get<double>() == 3.0);
    CHECK(u[0]["new"].get<double>() == 1.5);
    CHECK(u[1]["next"] == "B");
    CHECK(u[1]["target"].get<double>() == -2.0);
    CHECK(u[1]["td_error"].get<double>() == -3.5);
    CHECK(u[1]["new"].get<double>() == -0.25);
    CHECK(u[2]["state"] == "B");
    CHECK(u[2]["next"] == "terminal");
    CHECK(u[2]["td_error"].get<double>() == 1.0);
    CHECK(u[2]["new"].get<double>() == 0.5);
    CHECK(j["result"]["V"]["A"].get<double>() == -0.25);
    CHECK(j["result"]["V"]["B"].get<double>() == 0.5);
  }
  // From a file, with comments and blank lines; γ = 0.5 bootstraps half of V(A) = 1.5.
  const std::string path = "/tmp/mdplab-td0-" + std::to_string(getpid()) + ".txt";
  {
    std::ofstream f(path);
    f << "# the book-style transitions\nA, +3, A\n\nA,-2,B   # then B\nB,+1,terminal\n";
  }
  const auto j = run_json({"td0", "--file", path, "--gamma", "0.5"});
  std::remove(path.c_str());
  const auto& u = j["updates"]["steps"];
  REQUIRE(u.size() == 3);
  CHECK(j["setup"]["transitions"][1]["from"] == path + ":4");
  CHECK(u[0]["new"].get<double>() == 1.5);
  // −2 + 0.5·V(B)=0 − 1.5 = −3.5 again; then B: 1.
  CHECK(u[1]["new"].get<double>() == -0.25);
}

TEST_CASE("walkthrough sarsa-vs-q narrates the real learners and finds the book's paths",
          "[cli][walkthrough][cliff]") {
  const auto j = run_json({"sarsa-vs-q"});
  const auto& r = j["result"];
  CHECK(r["optimal_value_from_start"].get<double>() == -13.0);
  // Q-learning learns the optimal path along the edge (13 moves, −13).
  CHECK(r["q_learning"]["majority_greedy_path"]["return"].get<double>() == -13.0);
  CHECK(r["q_learning"]["majority_greedy_path"]["steps"] == 13);
  // Sarsa a longer, safer one that still reaches the goal.
  CHECK(r["sarsa"]["majority_greedy_path"]["reaches_terminal"] == true);
  CHECK(r["sarsa"]["majority_greedy_path"]["return"].get<double>() < -13.0);
  // Online, Sarsa earns more (S&B Figure 6.4: about −25 against −50).
  CHECK(r["sarsa"]["mean_return_last_episodes"].get<double>() >
        r["q_learning"]["mean_return_last_episodes"].get<double>() + 10.0);
  // Each step uses its own target; the narrated episode was chosen so Q-learning falls.
  bool fell = false;
  for (const auto& s : j["q_learning"]["steps"]) {
    CHECK(s["target"] == s["q_learning_target"]);
    fell |= s["reward"].get<double>() == -100.0;
  }
  CHECK(fell);
  for (const auto& s : j["sarsa"]["steps"]) CHECK(s["target"] == s["sarsa_target"]);
  CHECK(j["setup"]["narrated_episode"].get<int>() >= 100);

  // The first episode, from zero values: the first update is Q(r3c0, A) ← 0 + 0.5·(−1 − 0).
  const auto one =
      run_json({"sarsa-vs-q", "--narrate", "1", "--episodes", "10", "--runs", "2", "--steps", "3"});
  const auto& s0 = one["sarsa"]["steps"][0];
  CHECK(s0["state"] == "r3c0");
  CHECK(s0["old"].get<double>() == 0.0);
  CHECK(s0["new"].get<double>() == 0.5 * s0["target"].get<double>());
  CHECK(one["sarsa"]["shown"] == 3);
  CHECK(one["sarsa"]["total"] == one["sarsa"]["summary"]["length"]);
}

TEST_CASE("walkthrough learned-model turns samples into counts and P-hat and flies the policy",
          "[cli][walkthrough][pendulum]") {
  const auto j = run_json({"learned-model"});
  CHECK(j["setup"]["states"] == 56);  // 11 × 5 cells + FAIL
  const auto& pairs = j["pairs"]["steps"];
  REQUIRE(pairs.size() == 165);  // 55 cells × 3 forces
  for (const auto& p : pairs) {
    // P̂ = n/N and R̂ = the mean reward of the samples that went there, recomputed here from
    // the samples themselves.
    std::map<std::string, int> n;
    std::map<std::string, double> sum;
    for (const auto& s : p["samples"]) {
      ++n[s["next"].get<std::string>()];
      sum[s["next"].get<std::string>()] += s["reward"].get<double>();
    }
    REQUIRE(p["samples"].size() == 20);
    CHECK(p["counts"].size() == n.size());
    double expected = 0.0;
    for (const auto& [next, count] : n) {
      CHECK(p["counts"][next] == count);
      CHECK(p["p_hat"][next].get<double>() == Approx(count / 20.0));
      CHECK(p["r_hat"][next].get<double>() == Approx(sum[next] / count));
      expected += sum[next] / 20.0;
    }
    CHECK(p["expected_reward"].get<double>() == Approx(expected));
  }
  const auto& r = j["result"];
  CHECK(r["transitions"] == 165 * 20);
  CHECK(r["unvisited_rows"] == 0);
  CHECK(r["solution"]["error_bound"].get<double>() < 1e-9);
  // Tilted right (θ > 0) and falling further right, the policy pushes with +50 N, which
  // drives θ back (a positive force turns the pole anticlockwise); and the mirror image.
  CHECK(r["solution"]["policy"]["th1_w1"] == "F50");
  CHECK(r["solution"]["policy"]["th-1_w-1"] == "F-50");
  // On the true noisy plant: 20 flights of 300 s. Measured with 50 flights at seeds 1–7, the
  // 11 × 5 model's policy stayed up in 347 of 350 (the worst seed 47/50), so 18 of 20 leaves
  // room for a changed random stream. With no force the pole falls within about a second.
  CHECK(r["flights"]["policy"]["successes"].get<int>() >= 18);
  CHECK(r["flights"]["no_force"]["successes"] == 0);
  CHECK(r["flights"]["no_force"]["mean_seconds_up"].get<double>() < 5.0);
  // --cell narrates only the pairs of one cell.
  const auto c = run_json({"learned-model", "--cell", "th0_w0", "--samples", "5"});
  REQUIRE(c["pairs"]["steps"].size() == 3);
  CHECK(c["pairs"]["steps"][0]["cell"] == "th0_w0");
  CHECK(c["pairs"]["steps"][0]["samples"].size() == 5);
}
