#include "mdp/problems/gamblers.hpp"

#include <algorithm>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

namespace {
constexpr int kMaxGoal = 5000;  // about goal²/4 = 6 million state–action rows
}

Mdp gamblers(const GamblersParams& p) {
  if (p.goal < 2 || p.goal > kMaxGoal)
    throw InvalidArgument("gamblers: goal must be between 2 and " + std::to_string(kMaxGoal) +
                          ", got " + std::to_string(p.goal));
  if (!(p.p_heads >= 0.0 && p.p_heads <= 1.0))
    throw InvalidArgument("gamblers: p_heads must be a probability in [0, 1], got " +
                          to_text(p.p_heads));
  if (!(p.gamma > 0.0 && p.gamma <= 1.0))
    throw InvalidArgument("gamblers: gamma must be in (0, 1], got " + to_text(p.gamma));
  MdpBuilder b;
  for (int s = 0; s <= p.goal; ++s) b.add_state("capital" + std::to_string(s));
  for (int a = 1; a <= p.goal / 2; ++a) b.add_action("stake" + std::to_string(a));
  b.set_terminal(0);
  b.set_terminal(p.goal);
  for (int s = 1; s < p.goal; ++s)
    for (int a = 1; a <= std::min(s, p.goal - s); ++a) {
      const ActionIndex act = a - 1;
      b.add_transition(s, act, s + a, p.p_heads, s + a == p.goal ? 1.0 : 0.0);
      b.add_transition(s, act, s - a, 1.0 - p.p_heads, 0.0);
    }
  std::vector<double> start(static_cast<std::size_t>(p.goal) + 1, 1.0 / (p.goal - 1));
  start.front() = start.back() = 0.0;
  b.set_start(std::move(start));
  b.set_discount(p.gamma);
  b.set_name("gamblers");
  return b.build();
}

void register_gamblers() {
  GamblersParams d;
  register_problem({"gamblers",
                    "Sutton & Barto Example 4.3: the gambler's problem (stake on coin flips to "
                    "reach a goal)",
                    {{"goal", std::to_string(d.goal), "the capital that wins (>= 2)"},
                     {"p_heads", to_text(d.p_heads), "probability of heads"},
                     {"gamma", to_text(d.gamma), "discount"}}},
                   [](const Parameters& q) {
                     GamblersParams p;
                     const long long goal = q.integer("goal");
                     if (goal < 2 || goal > kMaxGoal)
                       throw InvalidArgument("gamblers: goal must be between 2 and " +
                                             std::to_string(kMaxGoal) + ", got " +
                                             std::to_string(goal));
                     p.goal = static_cast<int>(goal);
                     p.p_heads = q.real("p_heads");
                     p.gamma = q.real("gamma");
                     return Problem{gamblers(p), std::nullopt};
                   });
}

}  // namespace mdp::problems
