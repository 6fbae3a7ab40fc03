// The walkthrough narrations through the lab API alone (no CLI): their numbers against hand
// computations, the registry, and the text/JSON renderings with a steps limit.

#include <catch2/catch.hpp>
#include <string>

#include "mdp/lab/walkthrough.hpp"
#include "mdp/lab/walkthrough_dp.hpp"
#include "mdp/lab/walkthrough_prediction.hpp"
#include "mdp/lab/walkthrough_registry.hpp"
#include "mdp/model/error.hpp"

using namespace mdp::lab;

TEST_CASE("value-iteration walkthrough: the first sweep from V = 0 is max_a r(s,a)",
          "[lab][walkthrough]") {
  // Recycling robot, S&B Example 3.3 defaults α 0.9, β 0.6, r_search 2, r_wait 1,
  // r_rescue −3. From V_0 = 0 the backup is the expected reward alone:
  //   high: search 0.9·2 + 0.1·2 = 2, wait 1                      → V_1(high) = 2
  //   low:  search 0.6·2 + 0.4·(−3) = 0, wait 1, recharge 0       → V_1(low)  = 1
  ValueIterationWalkthroughOptions o;  // no model: the recycling robot
  const Narration n = narrate_value_iteration(o);
  REQUIRE(n.sections.size() == 1);
  const auto& first = n.sections[0].steps.at(0).data;
  CHECK(first["sweep"] == 1);
  CHECK(first["after"]["high"].get<double>() == Approx(2.0));
  CHECK(first["after"]["low"].get<double>() == Approx(1.0));
  // Second sweep, high: search 2 + 0.9·(0.9·2 + 0.1·1) = 3.71 beats wait 1 + 0.9·2 = 2.8.
  const auto& second = n.sections[0].steps.at(1).data;
  CHECK(second["after"]["high"].get<double>() == Approx(2.0 + 0.9 * (0.9 * 2.0 + 0.1 * 1.0)));
  // The bounds bracket the value; the policy searches when high.
  for (const char* s : {"high", "low"})
    CHECK(n.result["lower"][s].get<double>() <= n.result["upper"][s].get<double>());
  CHECK(n.result["policy"]["high"] == "search");
  // The text shows the first sweep's backups, and a limit leaves the conclusion whole.
  const std::string all = narration_text(n, 0), one = narration_text(n, 1);
  CHECK(all.find("Sweep 1: from V_0(high) = 0, V_0(low) = 0") != std::string::npos);
  CHECK(one.find("Sweep 2:") == std::string::npos);
  CHECK(one.find("not shown (--steps 0 shows all)") != std::string::npos);
  CHECK(one.substr(one.find("Stopped after sweep")) == all.substr(all.find("Stopped after sweep")));
  const auto j = narration_json(n, 1);
  CHECK(j["sweeps"]["shown"] == 1);
  CHECK(j["sweeps"]["total"] == n.sections[0].steps.size());
}

TEST_CASE("td0 walkthrough: each update is V(S) + α·(R + γV(S') − V(S))", "[lab][walkthrough]") {
  // α = 0.5, γ = 1, from V = 0: A→A (+3), A→B (−2), B→terminal (+1).
  //   V(A) = 0 + 0.5·(3 + 0 − 0) = 1.5
  //   V(A) = 1.5 + 0.5·(−2 + V(B)=0 − 1.5) = −0.25
  //   V(B) = 0 + 0.5·(1 + 0 − 0) = 0.5
  Td0WalkthroughOptions o;
  o.transitions = {"A,+3,A", "A,-2,B", "B,+1,terminal"};
  o.alpha = 0.5;
  const Narration n = narrate_td0(o);
  const auto& u = n.sections.at(0).steps;
  REQUIRE(u.size() == 3);
  CHECK(u[0].data["new"].get<double>() == 0.5 * 3.0);
  CHECK(u[1].data["td_error"].get<double>() == -2.0 - 1.5);
  CHECK(u[1].data["new"].get<double>() == 1.5 + 0.5 * (-3.5));
  CHECK(u[2].data["new"].get<double>() == 0.5);
  CHECK(n.result["V"]["A"].get<double>() == -0.25);
  // γ = 0.5 halves the bootstrapped V(A) of the first transition's target.
  o.gamma = 0.5;
  o.transitions = {"A,+3,A", "A,+3,A"};
  const Narration g = narrate_td0(o);
  // V(A) = 1.5, then 1.5 + 0.5·(3 + 0.5·1.5 − 1.5) = 2.625.
  CHECK(g.sections[0].steps[1].data["new"].get<double>() == Approx(1.5 + 0.5 * (3.0 + 0.75 - 1.5)));
  o.alpha = 1.5;
  CHECK_THROWS_AS(narrate_td0(o), mdp::InvalidArgument);
}

TEST_CASE("monte-carlo walkthrough: first-visit and every-visit averages", "[lab][walkthrough]") {
  // One episode A,-2,B,+3,A,-2 with γ = 1: G_2 = −2 (A), G_1 = 1 (B), G_0 = −1 (A).
  // First-visit V(A) = −1; every-visit V(A) = (−1 + −2)/2 = −1.5; V(B) = 1.
  MonteCarloWalkthroughOptions o;
  o.episodes = {"A,-2,B,+3,A,-2"};
  const Narration n = narrate_monte_carlo(o);
  CHECK(n.result["first_visit"]["V"]["A"].get<double>() == -1.0);
  CHECK(n.result["every_visit"]["V"]["A"].get<double>() == -1.5);
  CHECK(n.result["first_visit"]["V"]["B"].get<double>() == 1.0);
}

TEST_CASE("the walkthrough registry lists every walkthrough with its options",
          "[lab][walkthrough]") {
  for (const char* name : {"value-iteration", "policy-iteration", "monte-carlo", "td0",
                           "sarsa-vs-q", "learned-model"}) {
    const WalkthroughInfo& w = find_walkthrough(name);
    CHECK(w.name == name);
    CHECK_FALSE(w.description.empty());
    const WalkthroughSetup s = w.setup();
    CHECK_FALSE(s.options.empty());
  }
  CHECK_THROWS_AS(find_walkthrough("nope"), mdp::InvalidArgument);
  // The td0 entry's options are bound to its struct: setting --alpha through them changes the
  // narration.
  WalkthroughSetup td = find_walkthrough("td0").setup();
  for (auto& o : td.options)
    if (o.names == "--alpha") *std::get<double*>(o.field) = 1.0;
  const Narration n = td.narrate();
  CHECK(n.sections[0].steps[0].data["new"].get<double>() == 3.0);  // 0 + 1·(3 + 0 − 0)
}
