#include "mdp/lab/game_render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "mdp/solve/q_values.hpp"

namespace mdp::lab {

namespace {

std::string board_centre(const std::string& s, std::size_t width) {
  if (s.size() >= width) return s;
  const std::size_t left = (width - s.size()) / 2;
  return std::string(left, ' ') + s + std::string(width - s.size() - left, ' ');
}

}  // namespace

std::string render_board(const problems::TicTacToeBoard& b,
                         const std::array<std::string, 9>& free_text) {
  std::string out;
  for (int r = 0; r < 3; ++r) {
    if (r > 0) out += "-------+-------+-------\n";
    for (int c = 0; c < 3; ++c) {
      const auto i = static_cast<std::size_t>(r * 3 + c);
      const std::string cell = b[i] == 'x' ? "X" : b[i] == 'o' ? "O" : free_text[i];
      out += board_centre(cell, 7);
      if (c < 2) out += '|';
    }
    out += '\n';
  }
  return out;
}

std::string render_board_numbered(const problems::TicTacToeBoard& b) {
  std::array<std::string, 9> numbers;
  for (int i = 0; i < 9; ++i) numbers[static_cast<std::size_t>(i)] = fmt::format("({})", i + 1);
  return render_board(b, numbers);
}

bool is_tic_tac_toe(const Mdp& m) {
  return m.name().rfind("tic-tac-toe", 0) == 0;
}

std::string render_tic_tac_toe_values(const Mdp& m, const std::vector<double>& value,
                                      const std::vector<std::vector<RowIndex>>& optimal,
                                      int max_boards) {
  const std::vector<double> q = q_values(m, value);
  // Reach probabilities under the first optimal move, breadth first (the game is acyclic and
  // every move adds a mark, so a layer is a number of marks).
  std::map<StateIndex, double> layer;
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (m.start_distribution()[static_cast<std::size_t>(s)] > 0.0 && !m.is_terminal(s))
      layer[s] += m.start_distribution()[static_cast<std::size_t>(s)];
  std::string out = "Optimal play (each free cell: the value of moving there; * an optimal move)\n";
  int drawn = 0;
  while (!layer.empty() && drawn < max_boards) {
    std::vector<std::pair<StateIndex, double>> order(layer.begin(), layer.end());
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.second > y.second; });
    std::map<StateIndex, double> next;
    for (const auto& [s, p] : order) {
      if (drawn < max_boards) {
        const auto board = problems::tic_tac_toe_state_board(m, s);
        if (!board) continue;
        std::array<std::string, 9> text;
        for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
          const std::string& a = m.row_action_name(k);  // "c1" .. "c9"
          const auto cell = static_cast<std::size_t>(a[1] - '1');
          const bool best = std::find(optimal[static_cast<std::size_t>(s)].begin(),
                                      optimal[static_cast<std::size_t>(s)].end(),
                                      k) != optimal[static_cast<std::size_t>(s)].end();
          text[cell] = fmt::format("{:.3f}{}", q[static_cast<std::size_t>(k)], best ? "*" : " ");
        }
        out += fmt::format("\n{}  V = {:.4f}, reached with probability {:.4f}\n", m.state_name(s),
                           value[static_cast<std::size_t>(s)], p);
        out += render_board(*board, text);
        ++drawn;
      }
      if (optimal[static_cast<std::size_t>(s)].empty()) continue;
      const RowIndex k = optimal[static_cast<std::size_t>(s)].front();
      for (NonzeroIndex z = m.nz_begin(k); z < m.nz_end(k); ++z) {
        const StateIndex n = m.next_states()[static_cast<std::size_t>(z)];
        if (!m.is_terminal(n)) next[n] += p * m.probabilities()[static_cast<std::size_t>(z)];
      }
    }
    layer = std::move(next);
  }
  return out;
}

}  // namespace mdp::lab
