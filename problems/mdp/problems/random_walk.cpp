#include "mdp/problems/random_walk.hpp"

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

Problem random_walk(const RandomWalkParams& p) {
  if (p.states < 1 || p.states > 1'000'000)
    throw InvalidArgument("random-walk: states must be between 1 and 1000000, got " +
                          std::to_string(p.states));
  if (!(p.gamma > 0.0 && p.gamma <= 1.0))
    throw InvalidArgument("random-walk: gamma must be in (0, 1], got " + to_text(p.gamma));
  const int n = p.states;
  MdpBuilder b;
  const StateIndex left = b.add_state("left");
  for (int i = 0; i < n; ++i)
    b.add_state(n == 5 ? std::string(1, static_cast<char>('A' + i)) : "s" + std::to_string(i + 1));
  const StateIndex right = b.add_state("right");
  b.set_terminal(left);
  b.set_terminal(right);
  const ActionIndex walk = b.add_action("walk");
  for (StateIndex s = 1; s <= n; ++s) {
    b.add_transition(s, walk, s - 1, 0.5, s - 1 == left ? p.left_reward : 0.0);
    b.add_transition(s, walk, s + 1, 0.5, s + 1 == right ? p.right_reward : 0.0);
  }
  b.set_discount(p.gamma);
  b.set_start_state(static_cast<StateIndex>(1 + (n - 1) / 2));
  b.set_name("random-walk " + std::to_string(n));

  GridLayout layout;
  layout.rows = 1;
  layout.cols = n + 2;
  for (StateIndex s = 0; s < n + 2; ++s) {
    layout.cell_state.push_back(s);
    layout.cell_kind.push_back(s == left || s == right ? 'T' : s == 1 + (n - 1) / 2 ? 'S' : '.');
  }
  return Problem{b.build(), std::move(layout)};
}

void register_random_walk() {
  register_problem(
      {"random-walk",
       "Sutton & Barto Examples 6.2 and 7.1: a symmetric random walk between two terminal ends "
       "(one action: a Markov reward process)",
       {{"states", "5", "number of non-terminal states (5: Example 6.2, 19: Example 7.1)"},
        {"left_reward", "auto", "reward on the left end (auto: 0 for 5 states, -1 otherwise)"},
        {"right_reward", "1", "reward on the right end"},
        {"gamma", "1", "discount"}}},
      [](const Parameters& q) {
        RandomWalkParams p;
        const long long n = q.integer("states");
        if (n < 1 || n > 1'000'000)
          throw InvalidArgument("random-walk: states must be between 1 and 1000000, got " +
                                std::to_string(n));
        p.states = static_cast<int>(n);
        if (q.given("left_reward") && q.text("left_reward") != "auto")
          p.left_reward = q.real("left_reward");
        else
          p.left_reward = p.states == 5 ? 0.0 : -1.0;
        p.right_reward = q.real("right_reward");
        p.gamma = q.real("gamma");
        return random_walk(p);
      });
}

}  // namespace mdp::problems
