#include "mdp/problems/windy_gridworld.hpp"

#include <algorithm>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/gridworld.hpp"

namespace mdp::problems {

Problem windy_gridworld(const WindyGridworldParams& p) {
  if (!(p.gamma > 0.0 && p.gamma <= 1.0))
    throw InvalidArgument("windy-gridworld: gamma must be in (0, 1], got " + to_text(p.gamma));
  constexpr int rows = 7, cols = 10;
  constexpr int start_r = 3, start_c = 0, goal_r = 3, goal_c = 7;

  std::vector<std::pair<std::string, std::pair<int, int>>> moves = grid_moves();
  if (p.king) {
    moves.push_back({"up-left", {-1, -1}});
    moves.push_back({"up-right", {-1, 1}});
    moves.push_back({"down-left", {1, -1}});
    moves.push_back({"down-right", {1, 1}});
  }
  if (p.stay) moves.push_back({"stay", {0, 0}});

  MdpBuilder b;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) b.add_state("r" + std::to_string(r) + "c" + std::to_string(c));
  auto state = [](int r, int c) { return static_cast<StateIndex>(r * cols + c); };
  std::vector<ActionIndex> action;
  for (const auto& m : moves) action.push_back(b.add_action(m.first));
  b.set_terminal(state(goal_r, goal_c));

  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (r == goal_r && c == goal_c) continue;
      const int w = kWindyWind[c];
      // The wind's shift and its probability: fixed, or w−1, w, w+1 with 1/3 each (Ex. 6.10).
      std::vector<std::pair<int, double>> winds;
      if (p.stochastic && w > 0)
        winds = {{w - 1, 1.0 / 3.0}, {w, 1.0 / 3.0}, {w + 1, 1.0 / 3.0}};
      else
        winds = {{w, 1.0}};
      for (std::size_t ai = 0; ai < moves.size(); ++ai)
        for (const auto& [shift, prob] : winds) {
          const int nr = std::clamp(r + moves[ai].second.first - shift, 0, rows - 1);
          const int nc = std::clamp(c + moves[ai].second.second, 0, cols - 1);
          b.add_transition(state(r, c), action[ai], state(nr, nc), prob, -1.0);
        }
    }
  b.set_discount(p.gamma);
  b.set_start_state(state(start_r, start_c));
  b.set_name(std::string("windy-gridworld") + (p.king ? " king" : "") + (p.stay ? " stay" : "") +
             (p.stochastic ? " stochastic" : ""));

  GridLayout layout;
  layout.rows = rows;
  layout.cols = cols;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      layout.cell_state.push_back(state(r, c));
      layout.cell_kind.push_back(r == start_r && c == start_c ? 'S'
                                 : r == goal_r && c == goal_c ? 'G'
                                                              : '.');
    }
  for (const auto& m : moves) layout.action_moves[m.first] = m.second;
  for (int w : kWindyWind)
    layout.column_labels.push_back(p.stochastic && w > 0 ? std::to_string(w) + "~"
                                                         : std::to_string(w));
  layout.column_caption = p.stochastic ? "wind (~: +-1 at random)" : "wind";
  return Problem{b.build(), std::move(layout)};
}

void register_windy_gridworld() {
  WindyGridworldParams d;
  register_problem(
      {"windy-gridworld",
       "Sutton & Barto Example 6.5: a gridworld with an upward crosswind (Exercises 6.9, 6.10 "
       "as options)",
       {{"king", "false", "add the four diagonal king's moves (Exercise 6.9)"},
        {"stay", "false", "add a ninth action that moves only with the wind (Exercise 6.9)"},
        {"stochastic", "false", "wind varies by -1/0/+1 with probability 1/3 (Exercise 6.10)"},
        {"gamma", to_text(d.gamma), "discount"}}},
      [](const Parameters& q) {
        WindyGridworldParams p;
        p.king = q.boolean("king");
        p.stay = q.boolean("stay");
        p.stochastic = q.boolean("stochastic");
        p.gamma = q.real("gamma");
        return windy_gridworld(p);
      });
}

}  // namespace mdp::problems
