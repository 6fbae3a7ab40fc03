#include "mdp/problems/forest.hpp"

#include "mdp/model/error.hpp"

namespace mdp::problems {

Mdp forest(const ForestParams& p) {
  constexpr long long kMaxStates = 100'000'000;
  if (p.states < 2 || p.states > kMaxStates)
    throw InvalidArgument("forest: states must be between 2 and " + std::to_string(kMaxStates) +
                          " (pymdptoolbox requires S > 1), got " + std::to_string(p.states));
  if (!(p.r1 > 0.0)) throw InvalidArgument("forest: r1 must be positive, got " + to_text(p.r1));
  if (!(p.r2 > 0.0)) throw InvalidArgument("forest: r2 must be positive, got " + to_text(p.r2));
  if (!(p.p >= 0.0 && p.p <= 1.0))
    throw InvalidArgument("forest: p must be a probability in [0, 1], got " + to_text(p.p));
  if (!(p.gamma > 0.0 && p.gamma <= 1.0))
    throw InvalidArgument("forest: gamma must be in (0, 1], got " + to_text(p.gamma));

  const auto S = static_cast<StateIndex>(p.states);
  const StateIndex oldest = S - 1;
  MdpData d;
  d.action_names = {"wait", "cut"};
  d.state_names.reserve(static_cast<std::size_t>(S));
  for (StateIndex s = 0; s < S; ++s) d.state_names.push_back("age" + std::to_string(s));
  d.state_rows.reserve(static_cast<std::size_t>(S) + 1);
  d.row_action.reserve(2 * static_cast<std::size_t>(S));
  d.row_nonzeros.reserve(2 * static_cast<std::size_t>(S) + 1);
  d.next_state.reserve(3 * static_cast<std::size_t>(S));
  d.probability.reserve(3 * static_cast<std::size_t>(S));
  d.reward.reserve(3 * static_cast<std::size_t>(S));
  d.state_rows.push_back(0);
  d.row_nonzeros.push_back(0);
  auto add = [&](StateIndex next, double prob, double reward) {
    if (prob <= 0.0) return;  // the toolbox's zero entries are not transitions
    d.next_state.push_back(next);
    d.probability.push_back(prob);
    d.reward.push_back(reward);
  };
  auto end_row = [&](ActionIndex a) {
    d.row_action.push_back(a);
    d.row_nonzeros.push_back(static_cast<NonzeroIndex>(d.next_state.size()));
  };
  for (StateIndex s = 0; s < S; ++s) {
    // wait: P[0, s, 0] = p, P[0, s, min(s+1, S-1)] = 1 - p; R[s, 0] = r1 in the oldest class.
    const double r_wait = s == oldest ? p.r1 : 0.0;
    const StateIndex grown = s == oldest ? oldest : s + 1;
    add(0, p.p, r_wait);
    add(grown, 1.0 - p.p, r_wait);
    end_row(0);
    // cut: P[1, s, 0] = 1; R[s, 1] = 0 in class 0, r2 in the oldest, 1 elsewhere.
    add(0, 1.0, s == oldest ? p.r2 : s == 0 ? 0.0 : 1.0);
    end_row(1);
    d.state_rows.push_back(static_cast<RowIndex>(d.row_action.size()));
  }
  d.discount = p.gamma;
  d.start.assign(static_cast<std::size_t>(S), 0.0);
  d.start[0] = 1.0;
  d.name = "forest";
  return Mdp(std::move(d));
}

void register_forest() {
  ForestParams d;
  register_problem(
      {"forest",
       "forest management (pymdptoolbox's mdptoolbox.example.forest): wait or cut, with a "
       "yearly fire risk",
       {{"states", std::to_string(d.states), "number of age classes S (>= 2)"},
        {"r1", to_text(d.r1), "reward for waiting in the oldest class (> 0)"},
        {"r2", to_text(d.r2), "reward for cutting in the oldest class (> 0)"},
        {"p", to_text(d.p), "probability of a fire each year"},
        {"gamma", to_text(d.gamma), "discount"}}},
      [](const Parameters& q) {
        ForestParams p;
        p.states = q.integer("states");
        p.r1 = q.real("r1");
        p.r2 = q.real("r2");
        p.p = q.real("p");
        p.gamma = q.real("gamma");
        return Problem{forest(p), std::nullopt};
      });
}

}  // namespace mdp::problems
