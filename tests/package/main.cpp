// A program built against the installed mdplab package (see CMakeLists.txt beside it): it
// builds a two-state model with MdpBuilder, solves it and checks V* against the closed form
// V = (I − γP)⁻¹ r, then uses one thing from each of mdplab::problems and mdplab::lab.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mdp/lab/format.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/solve/value_iteration.hpp"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// The value of a policy on a two-state chain, V = (I − γP)⁻¹ r, by Cramer's rule.
std::vector<double> chain_value(double gamma, double p00, double p01, double p10, double p11,
                                double r0, double r1) {
  const double a = 1 - gamma * p00, b = -gamma * p01;
  const double c = -gamma * p10, d = 1 - gamma * p11;
  const double det = a * d - b * c;
  return {(d * r0 - b * r1) / det, (a * r1 - c * r0) / det};
}

}  // namespace

int main() {
  // State 0 may stay (reward 1) or go (reward 0, reaches state 1 with probability 0.9);
  // state 1 earns 2 per step and falls back to state 0 with probability 0.3.
  const double gamma = 0.9;
  mdp::MdpBuilder b;
  const auto s0 = b.add_state("low");
  const auto s1 = b.add_state("high");
  const auto stay = b.add_action("stay");
  const auto go = b.add_action("go");
  b.add_transition(s0, stay, s0, 1.0, 1.0);
  b.add_transition(s0, go, s1, 0.9, 0.0);
  b.add_transition(s0, go, s0, 0.1, 0.0);
  b.add_transition(s1, stay, s1, 0.7, 2.0);
  b.add_transition(s1, stay, s0, 0.3, 2.0);
  b.set_discount(gamma);
  const mdp::Mdp m = b.build();

  // V* is the better of the two deterministic policies, each in closed form.
  const auto v_stay = chain_value(gamma, 1.0, 0.0, 0.3, 0.7, 1.0, 2.0);
  const auto v_go = chain_value(gamma, 0.1, 0.9, 0.3, 0.7, 0.0, 2.0);
  const std::vector<double> v_star = {std::max(v_stay[0], v_go[0]), std::max(v_stay[1], v_go[1])};

  mdp::SolveOptions options;
  options.epsilon = 1e-9;
  const mdp::Solution pi = mdp::policy_iteration(m, options);
  const mdp::Solution vi = mdp::value_iteration(m, options);
  for (const mdp::Solution* s : {&pi, &vi}) {
    const double err =
        std::max(std::abs(s->value[0] - v_star[0]), std::abs(s->value[1] - v_star[1]));
    check(err < 1e-8, mdp::to_string(s->method) + ": V* = (" + mdp::lab::num(s->value[0]) + ", " +
                          mdp::lab::num(s->value[1]) + ") against the closed form, error " +
                          mdp::lab::num(err, 2));
  }
  check(m.row_action(pi.policy[s0]) == go, "pi: the optimal action in 'low' is 'go'");

  // One problem from mdplab::problems, solved; one table from mdplab::lab.
  const auto robot = mdp::problems::make_problem("recycling-robot");
  const mdp::Solution rs = mdp::policy_iteration(robot.mdp, options);
  check(robot.mdp.num_states() == 2 && rs.value.size() == 2, "recycling-robot: two states solved");
  std::vector<std::vector<std::string>> rows = {{"state", "V*"}};
  for (mdp::StateIndex s = 0; s < robot.mdp.num_states(); ++s)
    rows.push_back({robot.mdp.state_names()[s], mdp::lab::num(rs.value[s])});
  const std::string text = mdp::lab::table(rows);
  std::printf("%s", text.c_str());
  check(text.find("state") != std::string::npos && text.find("high") != std::string::npos,
        "lab::table: the recycling robot's values as a table");

  return failures == 0 ? 0 : 1;
}
