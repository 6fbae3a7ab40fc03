// The Cassandra writer: one `T: a : s : s' p` line per transition and one `R: a : s : s' v`
// line per nonzero reward, every number in the shortest form that reads back exactly, so that
// read -> write -> read gives the same model bit for bit.
//
// What the format cannot say is written so that other readers get the same optimal values,
// and marked with `#! mdplab` comments (comments to every other reader) so that mdplab reads
// the exact model back:
// - a terminal state: every action is a self-loop with reward 0, and `#! mdplab terminal s`;
// - an action a state does not have: a copy of the state's first action, and
//   `#! mdplab unavailable s a` (a copy cannot change V*, only add ties).

#include <algorithm>
#include <charconv>
#include <ostream>

#include "mdp/io/cassandra.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

namespace {

bool valid_name(const std::string& n) {
  static constexpr const char* reserved[] = {
      "discount", "values",   "states", "actions", "observations", "T",       "O",       "R",
      "uniform",  "identity", "reward", "cost",    "start",        "include", "exclude", "reset"};
  if (n.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!alpha(n[0])) return false;
  for (char c : n)
    if (!(alpha(c) || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return std::find(std::begin(reserved), std::end(reserved), n) == std::end(reserved);
}

/// True when the names are "0", "1", ... in order: the file then declares a count.
bool numbered(const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] != std::to_string(i)) return false;
  return true;
}

void check_names(const std::vector<std::string>& names, const char* what) {
  if (numbered(names)) return;
  for (const auto& n : names)
    if (!valid_name(n))
      throw InvalidArgument(std::string(what) + " name '" + n +
                            "' cannot be written in the Cassandra format (names must match "
                            "[A-Za-z][A-Za-z0-9_-]* and not be a reserved word)");
}

/// The shortest decimal form that reads back to exactly `x`.
std::string exact(double x) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
  (void)ec;
  return std::string(buf, ptr);
}

void write_dimension(std::ostream& out, const char* keyword,
                     const std::vector<std::string>& names) {
  out << keyword << ':';
  if (numbered(names)) {
    out << ' ' << names.size() << '\n';
    return;
  }
  std::size_t col = std::string(keyword).size() + 1;
  for (const auto& n : names) {
    if (col + n.size() + 1 > 100) {
      out << '\n';
      col = 0;
    }
    out << ' ' << n;
    col += n.size() + 1;
  }
  out << '\n';
}

}  // namespace

void write_cassandra(std::ostream& out, const Mdp& m) {
  check_names(m.state_names(), "state");
  check_names(m.action_names(), "action");
  const StateIndex S = m.num_states();
  const ActionIndex A = m.num_actions();
  const bool cost = m.sense() == Sense::cost;
  const auto& sn = m.state_names();
  const auto& an = m.action_names();

  out << "# Written by mdplab";
  if (!m.name().empty()) out << " from " << m.name();
  out << "\n# " << S << " states, " << A << " actions, " << m.num_rows() << " state-action rows, "
      << m.num_nonzeros() << " transitions\n";
  out << "discount: " << exact(m.discount()) << '\n';
  out << "values: " << (cost ? "cost" : "reward") << '\n';
  write_dimension(out, "states", sn);
  write_dimension(out, "actions", an);

  const auto& start = m.start_distribution();
  if (!start.empty()) {
    const auto nz = std::count_if(start.begin(), start.end(), [](double p) { return p != 0.0; });
    const auto it = std::find(start.begin(), start.end(), 1.0);
    // One state by name, except in a numbered one-state model: there `start: 0` would read
    // back as the probability vector (0), so the vector form `start: 1` is written instead.
    const bool ambiguous = S == 1 && numbered(sn);
    if (nz == 1 && it != start.end() && !ambiguous) {
      out << "start: " << sn[static_cast<std::size_t>(it - start.begin())] << '\n';
    } else {
      out << "start:";
      for (double p : start) out << ' ' << exact(p);
      out << '\n';
    }
  }

  for (StateIndex s = 0; s < S; ++s) {
    if (m.is_terminal(s)) {
      out << "#! mdplab terminal " << sn[s] << '\n';
      continue;
    }
    for (ActionIndex a = 0; a < A; ++a)
      if (!m.find_row(s, a)) out << "#! mdplab unavailable " << sn[s] << ' ' << an[a] << '\n';
  }

  const auto next = m.next_states();
  const auto prob = m.probabilities();
  const auto rew = m.rewards();
  std::string line;
  for (StateIndex s = 0; s < S; ++s) {
    for (ActionIndex a = 0; a < A; ++a) {
      if (m.is_terminal(s)) {
        out << "T: " << an[a] << " : " << sn[s] << " : " << sn[s] << " 1\n";
        continue;
      }
      const RowIndex k = m.find_row(s, a).value_or(m.row_begin(s));
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j) {
        line.clear();
        line += "T: " + an[a] + " : " + sn[s] + " : " + sn[next[j]] + ' ' + exact(prob[j]) + '\n';
        out << line;
      }
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j) {
        if (rew[j] == 0.0) continue;
        const double v = cost ? -rew[j] : rew[j];
        out << "R: " << an[a] << " : " << sn[s] << " : " << sn[next[j]] << ' ' << exact(v) << '\n';
      }
    }
  }
}

}  // namespace mdp
