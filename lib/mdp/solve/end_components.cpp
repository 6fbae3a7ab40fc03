#include "mdp/solve/end_components.hpp"

#include <algorithm>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

std::vector<StateIndex> row_states(const Mdp& m) {
  std::vector<StateIndex> rs(static_cast<std::size_t>(m.num_rows()));
  for (StateIndex s = 0; s < m.num_states(); ++s)
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) rs[k] = s;
  return rs;
}

// For each state t, the rows with a transition of positive probability into t (in row order).
struct Reverse {
  std::vector<std::size_t> start;
  std::vector<RowIndex> rows;
  std::pair<const RowIndex*, const RowIndex*> into(StateIndex t) const {
    return {rows.data() + start[t], rows.data() + start[t + 1]};
  }
};

Reverse reverse_rows(const Mdp& m) {
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  Reverse rev;
  rev.start.assign(static_cast<std::size_t>(m.num_states()) + 1, 0);
  for (NonzeroIndex j = 0; j < m.num_nonzeros(); ++j)
    if (prob[j] > 0.0) ++rev.start[next[j] + 1];
  for (StateIndex s = 0; s < m.num_states(); ++s) rev.start[s + 1] += rev.start[s];
  rev.rows.resize(rev.start.back());
  std::vector<std::size_t> fill(rev.start.begin(), rev.start.end() - 1);
  for (RowIndex k = 0; k < m.num_rows(); ++k)
    for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
      if (prob[j] > 0.0) rev.rows[fill[next[j]]++] = k;
  return rev;
}

}  // namespace

// Tarjan (1972) with an explicit stack of frames (state, row, nonzero) instead of recursion.
int strongly_connected_components(const Mdp& m, const std::vector<char>& state_active,
                                  const std::vector<char>& row_active, std::vector<int>& comp) {
  const StateIndex S = m.num_states();
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  comp.assign(static_cast<std::size_t>(S), -1);
  std::vector<int> index(static_cast<std::size_t>(S), -1), low(static_cast<std::size_t>(S), 0);
  std::vector<char> on_stack(static_cast<std::size_t>(S), 0);
  std::vector<StateIndex> stack;
  struct Frame {
    StateIndex s;
    RowIndex k;
    NonzeroIndex j;
  };
  std::vector<Frame> call;
  int counter = 0, ncomp = 0;
  auto open = [&](StateIndex s) {
    index[s] = low[s] = counter++;
    stack.push_back(s);
    on_stack[s] = 1;
    call.push_back({s, m.row_begin(s), -1});
  };
  for (StateIndex root = 0; root < S; ++root) {
    if (!state_active[root] || index[root] >= 0) continue;
    open(root);
    while (!call.empty()) {
      const std::size_t top = call.size() - 1;
      StateIndex child = -1;
      while (call[top].k < m.row_end(call[top].s)) {
        Frame& f = call[top];
        if (!row_active[f.k]) {
          ++f.k;
          f.j = -1;
          continue;
        }
        if (f.j < 0) f.j = m.nz_begin(f.k);
        while (f.j < m.nz_end(f.k)) {
          const StateIndex t = next[f.j];
          const bool edge = prob[f.j] > 0.0 && state_active[t];
          ++f.j;
          if (!edge) continue;
          if (index[t] < 0) {
            child = t;
            break;
          }
          if (on_stack[t]) low[f.s] = std::min(low[f.s], index[t]);
        }
        if (child >= 0) break;
        ++f.k;
        f.j = -1;
      }
      if (child >= 0) {
        open(child);  // invalidates references into `call`
        continue;
      }
      const StateIndex s = call[top].s;
      if (low[s] == index[s]) {
        StateIndex x;
        do {
          x = stack.back();
          stack.pop_back();
          on_stack[x] = 0;
          comp[x] = ncomp;
        } while (x != s);
        ++ncomp;
      }
      call.pop_back();
      if (!call.empty()) low[call.back().s] = std::min(low[call.back().s], low[s]);
    }
  }
  return ncomp;
}

std::vector<EndComponent> maximal_end_components(const Mdp& m, std::vector<char> allowed) {
  const StateIndex S = m.num_states();
  const RowIndex R = m.num_rows();
  if (allowed.size() != static_cast<std::size_t>(R))
    throw InvalidArgument("maximal_end_components: the row mask has the wrong size");
  const auto rs = row_states(m);
  const Reverse rev = reverse_rows(m);
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  std::vector<char>& row_active = allowed;
  std::vector<RowIndex> active_count(static_cast<std::size_t>(S), 0);
  for (RowIndex k = 0; k < R; ++k)
    if (row_active[k]) ++active_count[rs[k]];
  std::vector<char> state_active(static_cast<std::size_t>(S), 0);
  std::vector<StateIndex> queue;
  for (StateIndex s = 0; s < S; ++s) {
    state_active[s] = active_count[s] > 0;
    if (!state_active[s]) queue.push_back(s);
  }
  auto deactivate_row = [&](RowIndex k) {
    if (!row_active[k]) return;
    row_active[k] = 0;
    const StateIndex s = rs[k];
    if (--active_count[s] == 0 && state_active[s]) {
      state_active[s] = 0;
      queue.push_back(s);
    }
  };
  // A row that can reach an inactive state leaves every end component; removing it may leave
  // its own state without rows, and so on.
  auto drain = [&] {
    while (!queue.empty()) {
      const StateIndex t = queue.back();
      queue.pop_back();
      const auto [b, e] = rev.into(t);
      for (const RowIndex* k = b; k != e; ++k) deactivate_row(*k);
    }
  };
  drain();
  std::vector<int> comp;
  int ncomp = 0;
  for (;;) {
    ncomp = strongly_connected_components(m, state_active, row_active, comp);
    bool removed = false;
    for (RowIndex k = 0; k < R; ++k) {
      if (!row_active[k]) continue;
      const int own = comp[rs[k]];
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
        if (prob[j] > 0.0 && comp[next[j]] != own) {
          deactivate_row(k);
          removed = true;
          break;
        }
    }
    drain();
    if (!removed) break;
  }
  std::vector<EndComponent> out(static_cast<std::size_t>(ncomp));
  for (StateIndex s = 0; s < S; ++s)
    if (state_active[s]) out[comp[s]].states.push_back(s);
  for (RowIndex k = 0; k < R; ++k)
    if (row_active[k]) out[comp[rs[k]]].rows.push_back(k);
  out.erase(std::remove_if(out.begin(), out.end(),
                           [](const EndComponent& c) { return c.states.empty(); }),
            out.end());
  std::sort(out.begin(), out.end(), [](const EndComponent& a, const EndComponent& b) {
    return a.states.front() < b.states.front();
  });
  return out;
}

TerminationSearch search_termination(const Mdp& m) {
  const StateIndex S = m.num_states();
  const auto rs = row_states(m);
  const Reverse rev = reverse_rows(m);
  TerminationSearch out;
  out.policy.assign(static_cast<std::size_t>(S), kNoRow);
  std::vector<char> reached(static_cast<std::size_t>(S), 0);
  std::vector<StateIndex> queue;
  queue.reserve(static_cast<std::size_t>(S));
  for (StateIndex s = 0; s < S; ++s)
    if (m.is_terminal(s)) {
      reached[s] = 1;
      queue.push_back(s);
    }
  // Layer by layer: a state first reached through row k has, under k, positive probability of
  // moving to a state of a lower layer; so from every state the policy reaches a terminal state
  // with positive probability within S steps, hence with probability 1.
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const auto [b, e] = rev.into(queue[q]);
    for (const RowIndex* k = b; k != e; ++k) {
      const StateIndex s = rs[*k];
      if (reached[s]) continue;
      reached[s] = 1;
      out.policy[s] = *k;
      queue.push_back(s);
    }
  }
  for (StateIndex s = 0; s < S; ++s)
    if (!reached[s]) {
      out.stuck = s;
      break;
    }
  return out;
}

Policy proper_policy(const Mdp& m) {
  TerminationSearch t = search_termination(m);
  if (t.stuck >= 0) {
    std::string why = "state '" + m.state_name(t.stuck) +
                      "' can never reach a terminal state, whatever the actions";
    if (m.num_terminal_states() == 0) why += " (the model has no terminal state)";
    throw SolverError(why + ", so no policy is proper");
  }
  return std::move(t.policy);
}

std::vector<char> terminates_under(const Mdp& m, const Policy& policy) {
  validate_policy(m, policy);
  const StateIndex S = m.num_states();
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  std::vector<std::size_t> start(static_cast<std::size_t>(S) + 1, 0);
  for (StateIndex s = 0; s < S; ++s)
    if (policy[s] != kNoRow)
      for (NonzeroIndex j = m.nz_begin(policy[s]); j < m.nz_end(policy[s]); ++j)
        if (prob[j] > 0.0) ++start[next[j] + 1];
  for (StateIndex s = 0; s < S; ++s) start[s + 1] += start[s];
  std::vector<StateIndex> pred(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (StateIndex s = 0; s < S; ++s)
    if (policy[s] != kNoRow)
      for (NonzeroIndex j = m.nz_begin(policy[s]); j < m.nz_end(policy[s]); ++j)
        if (prob[j] > 0.0) pred[fill[next[j]]++] = s;
  std::vector<char> ok(static_cast<std::size_t>(S), 0);
  std::vector<StateIndex> queue;
  for (StateIndex s = 0; s < S; ++s)
    if (m.is_terminal(s)) {
      ok[s] = 1;
      queue.push_back(s);
    }
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (std::size_t e = start[queue[q]]; e < start[queue[q] + 1]; ++e)
      if (!ok[pred[e]]) {
        ok[pred[e]] = 1;
        queue.push_back(pred[e]);
      }
  return ok;
}

}  // namespace mdp
