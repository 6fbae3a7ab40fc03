#include "mdp/solve/epsilon_soft.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/model/error.hpp"

namespace mdp {

EpsilonSoftValues epsilon_soft_values(const Mdp& m, double epsilon, double tolerance,
                                      std::int64_t max_sweeps) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0))
    throw InvalidArgument("epsilon-soft values: ε must be in [0, 1], got " +
                          std::to_string(epsilon));
  EpsilonSoftValues r;
  const auto n = static_cast<std::size_t>(m.num_states());
  r.value.assign(n, 0.0);
  r.q.assign(static_cast<std::size_t>(m.num_rows()), 0.0);
  std::vector<double> next(n, 0.0);
  const auto nz = m.next_states();
  const auto p = m.probabilities();
  const auto rw = m.rewards();
  while (true) {
    if (r.sweeps >= max_sweeps)
      throw SolverError("epsilon-soft values: no convergence after " + std::to_string(max_sweeps) +
                        " sweeps (last change " + std::to_string(r.last_change) + ")");
    ++r.sweeps;
    double change = 0.0;
    for (StateIndex s = 0; s < m.num_states(); ++s) {
      if (m.is_terminal(s)) continue;
      double best = -INFINITY, sum = 0.0;
      for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
        double q = 0.0;
        for (NonzeroIndex z = m.nz_begin(k); z < m.nz_end(k); ++z) {
          const auto i = static_cast<std::size_t>(z);
          q += p[i] * (rw[i] + m.discount() * r.value[static_cast<std::size_t>(nz[i])]);
        }
        r.q[static_cast<std::size_t>(k)] = q;
        best = std::max(best, q);
        sum += q;
      }
      const double v =
          (1.0 - epsilon) * best + epsilon * sum / static_cast<double>(m.num_actions_in(s));
      change = std::max(change, std::abs(v - r.value[static_cast<std::size_t>(s)]));
      next[static_cast<std::size_t>(s)] = v;
    }
    r.value.swap(next);
    r.last_change = change;
    if (change <= tolerance) break;
  }
  return r;
}

}  // namespace mdp
