#include "mdp/problems/cliff_walk.hpp"

#include "mdp/model/error.hpp"
#include "mdp/problems/gridworld.hpp"

namespace mdp::problems {

Problem cliff_walk(const CliffWalkParams& p) {
  if (!(p.gamma > 0.0 && p.gamma <= 1.0))
    throw InvalidArgument("cliff-walk: gamma must be in (0, 1], got " + to_text(p.gamma));
  GridMap g = parse_grid_map(R"(; Sutton & Barto (2nd ed.) Example 6.6: cliff walking.
step = -1
goal = -1
............
............
............
SCCCCCCCCCCG
)",
                             "cliff-walk");
  g.gamma = p.gamma;
  g.cliff = p.cliff;
  g.name = "cliff-walk";
  return gridworld(g);
}

void register_cliff_walk() {
  CliffWalkParams d;
  register_problem({"cliff-walk",
                    "Sutton & Barto Example 6.6: walk along a cliff (-1 a step, -100 and back to "
                    "the start for falling off)",
                    {{"gamma", to_text(d.gamma), "discount"},
                     {"cliff", to_text(d.cliff), "reward for stepping into the cliff"}}},
                   [](const Parameters& q) {
                     CliffWalkParams p;
                     p.gamma = q.real("gamma");
                     p.cliff = q.real("cliff");
                     return cliff_walk(p);
                   });
}

}  // namespace mdp::problems
