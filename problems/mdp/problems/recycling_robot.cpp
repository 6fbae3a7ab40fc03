#include "mdp/problems/recycling_robot.hpp"

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

Mdp recycling_robot(const RecyclingRobotParams& p) {
  for (auto [name, v] : {std::pair{"alpha", p.alpha}, std::pair{"beta", p.beta}})
    if (!(v >= 0.0 && v <= 1.0))
      throw InvalidArgument(std::string("recycling-robot: ") + name + " must be in [0, 1], got " +
                            std::to_string(v));
  MdpBuilder b;
  const StateIndex high = b.add_state("high");
  const StateIndex low = b.add_state("low");
  const ActionIndex search = b.add_action("search");
  const ActionIndex wait = b.add_action("wait");
  const ActionIndex recharge = b.add_action("recharge");
  b.add_transition(high, search, high, p.alpha, p.r_search);
  b.add_transition(high, search, low, 1.0 - p.alpha, p.r_search);
  b.add_transition(low, search, high, 1.0 - p.beta, p.r_rescue);
  b.add_transition(low, search, low, p.beta, p.r_search);
  b.add_transition(high, wait, high, 1.0, p.r_wait);
  b.add_transition(low, wait, low, 1.0, p.r_wait);
  b.add_transition(low, recharge, high, 1.0, 0.0);
  b.set_discount(p.gamma);
  b.set_start_state(high);
  b.set_name("recycling-robot");
  return b.build();
}

void register_recycling_robot() {
  RecyclingRobotParams d;
  register_problem(
      {"recycling-robot",
       "Sutton & Barto Example 3.3: a battery-powered robot searches, waits or recharges",
       {{"alpha", to_text(d.alpha), "P(battery stays high | high, search)"},
        {"beta", to_text(d.beta), "P(battery stays low | low, search)"},
        {"r_search", to_text(d.r_search), "reward for searching"},
        {"r_wait", to_text(d.r_wait), "reward for waiting"},
        {"r_rescue", to_text(d.r_rescue), "reward when the flat robot is rescued"},
        {"gamma", to_text(d.gamma), "discount"}}},
      [](const Parameters& q) {
        RecyclingRobotParams p;
        p.alpha = q.real("alpha");
        p.beta = q.real("beta");
        p.r_search = q.real("r_search");
        p.r_wait = q.real("r_wait");
        p.r_rescue = q.real("r_rescue");
        p.gamma = q.real("gamma");
        return Problem{recycling_robot(p), std::nullopt};
      });
}

}  // namespace mdp::problems
