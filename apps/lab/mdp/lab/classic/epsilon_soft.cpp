#include "mdp/lab/classic/epsilon_soft.hpp"

#include "mdp/lab/classic/report.hpp"
#include "mdp/model/builder.hpp"

namespace mdp::classic {

StochasticPolicy epsilon_greedy_policy(const Mdp& m,
                                       const std::vector<std::vector<RowIndex>>& greedy_rows,
                                       double epsilon) {
  StochasticPolicy pi(static_cast<std::size_t>(m.num_rows()), 0.0);
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    const auto n = static_cast<double>(m.num_actions_in(s));
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) pi[k] = epsilon / n;
    const auto& g = greedy_rows[s];
    for (RowIndex k : g) pi[k] += (1.0 - epsilon) / static_cast<double>(g.size());
  }
  return pi;
}

Mdp epsilon_soft_mdp(const Mdp& m, double epsilon) {
  MdpBuilder b;
  for (StateIndex s = 0; s < m.num_states(); ++s) b.add_state(m.state_name(s));
  for (const auto& a : m.action_names()) b.add_action(a);
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) {
      b.set_terminal(s);
      continue;
    }
    const auto n = static_cast<double>(m.num_actions_in(s));
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
      for (RowIndex j = m.row_begin(s); j < m.row_end(s); ++j) {
        const double w = epsilon / n + (j == k ? 1.0 - epsilon : 0.0);
        if (w == 0.0) continue;
        // Duplicate (s, a, s') entries merge with the probability-weighted mean reward, which
        // keeps every expected reward — all that values depend on.
        for (NonzeroIndex z = m.nz_begin(j); z < m.nz_end(j); ++z)
          b.add_transition(s, m.row_action(k), m.next_states()[z], w * m.probabilities()[z],
                           m.rewards()[z]);
      }
  }
  b.set_discount(m.discount());
  b.set_start(m.start_distribution());
  b.set_name(m.name() + " (ε-soft, ε = " + format_number(epsilon) + ")");
  return b.build();
}

Mdp step_count_mdp(const Mdp& m) {
  MdpData d = m.data();
  for (double& r : d.reward) r = -1.0;
  d.discount = 1.0;
  d.name = m.name() + " (steps)";
  return Mdp(std::move(d));
}

}  // namespace mdp::classic
