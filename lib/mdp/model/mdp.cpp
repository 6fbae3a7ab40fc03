#include "mdp/model/mdp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string_view>
#include <utility>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw ModelError(what);
}

std::string fmt_double(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void check_unique(const std::vector<std::string>& names, const char* kind) {
  // Open addressing over indices: no allocation per name, which matters at 10^7 states
  // (a node-based std::unordered_set was a fifth of the time to build a large model).
  std::size_t capacity = 16;
  while (capacity < 2 * names.size()) capacity <<= 1;
  constexpr std::uint32_t kEmpty = 0xffffffffu;
  std::vector<std::uint32_t> table(capacity, kEmpty);
  const std::hash<std::string_view> hash;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n.empty()) fail(std::string("a ") + kind + " has an empty name");
    std::size_t slot = hash(n) & (capacity - 1);
    while (table[slot] != kEmpty) {
      if (names[table[slot]] == n) fail(std::string("two ") + kind + "s are named '" + n + "'");
      slot = (slot + 1) & (capacity - 1);
    }
    table[slot] = static_cast<std::uint32_t>(i);
  }
}

}  // namespace

std::string describe_row(const Mdp& m, RowIndex k) {
  return "state '" + m.state_name(m.row_state(k)) + "', action '" + m.row_action_name(k) + "'";
}

Mdp::Mdp(MdpData data, double row_sum_tolerance) : d_(std::move(data)) {
  const auto S = d_.state_names.size();
  if (S == 0) fail("the model has no states");
  if (S > static_cast<std::size_t>(std::numeric_limits<StateIndex>::max()))
    fail("too many states: " + std::to_string(S));
  if (!(d_.discount > 0.0 && d_.discount <= 1.0))
    fail("discount " + fmt_double(d_.discount) + " is outside (0, 1]");
  check_unique(d_.state_names, "state");
  check_unique(d_.action_names, "action");

  if (d_.state_rows.size() != S + 1 || d_.state_rows.front() != 0)
    fail("state row offsets must have S+1 entries starting at 0");
  const auto R = d_.row_action.size();
  if (d_.state_rows.back() != static_cast<RowIndex>(R))
    fail("state row offsets end at " + std::to_string(d_.state_rows.back()) + " but there are " +
         std::to_string(R) + " rows");
  if (d_.row_nonzeros.size() != R + 1 || d_.row_nonzeros.front() != 0)
    fail("row nonzero offsets must have R+1 entries starting at 0");
  const auto nnz = d_.next_state.size();
  if (d_.row_nonzeros.back() != static_cast<NonzeroIndex>(nnz) || d_.probability.size() != nnz ||
      d_.reward.size() != nnz)
    fail("the transition arrays have inconsistent sizes");

  // Both offset arrays are checked to be non-decreasing before any loop walks them: with the
  // ends matching the array sizes, that keeps every index in range (a decrease followed by a
  // rise, [0, 5, 2], would otherwise read past the row arrays).
  for (std::size_t s = 0; s < S; ++s)
    if (d_.state_rows[s + 1] < d_.state_rows[s])
      fail("state row offsets decrease at state '" + d_.state_names[s] + "'");
  for (std::size_t k = 0; k < R; ++k)
    if (d_.row_nonzeros[k + 1] < d_.row_nonzeros[k])
      fail("row nonzero offsets decrease at row " + std::to_string(k));

  const auto A = static_cast<ActionIndex>(d_.action_names.size());
  std::vector<RowIndex> last_row_of_action(d_.action_names.size(), -1);
  for (std::size_t s = 0; s < S; ++s) {
    const RowIndex b = d_.state_rows[s], e = d_.state_rows[s + 1];
    for (RowIndex k = b; k < e; ++k) {
      const ActionIndex a = d_.row_action[k];
      if (a < 0 || a >= A)
        fail("state '" + d_.state_names[s] + "': action index " + std::to_string(a) +
             " is out of range (there are " + std::to_string(A) + " actions)");
      if (last_row_of_action[a] >= b)
        fail("state '" + d_.state_names[s] + "' has action '" + d_.action_names[a] + "' twice");
      last_row_of_action[a] = k;
    }
  }

  expected_reward_.assign(R, 0.0);
  for (std::size_t s = 0; s < S; ++s) {
    for (RowIndex k = d_.state_rows[s]; k < d_.state_rows[s + 1]; ++k) {
      auto where = [&] {
        return "state '" + d_.state_names[s] + "', action '" + d_.action_names[d_.row_action[k]] +
               "'";
      };
      const NonzeroIndex b = d_.row_nonzeros[k], e = d_.row_nonzeros[k + 1];
      if (e < b) fail(where() + ": nonzero offsets decrease");
      double sum = 0.0, expected = 0.0;
      for (NonzeroIndex j = b; j < e; ++j) {
        const StateIndex t = d_.next_state[j];
        if (t < 0 || static_cast<std::size_t>(t) >= S)
          fail(where() + ": successor index " + std::to_string(t) + " is out of range (there are " +
               std::to_string(S) + " states)");
        if (j > b && t <= d_.next_state[j - 1])
          fail(where() + ": successor '" + d_.state_names[t] + "' is listed twice or out of order");
        const double p = d_.probability[j];
        if (std::isnan(p))
          fail(where() + ": the probability of '" + d_.state_names[t] + "' is NaN");
        if (p < 0.0)
          fail(where() + ": the probability of '" + d_.state_names[t] + "' is negative (" +
               fmt_double(p) + ")");
        const double r = d_.reward[j];
        if (!std::isfinite(r))
          fail(where() + ": the reward of the transition to '" + d_.state_names[t] + "' is " +
               fmt_double(r));
        sum += p;
        expected += p * r;
      }
      if (!(std::abs(sum - 1.0) <= row_sum_tolerance))
        fail(where() + ": probabilities sum to " + fmt_double(sum) + ", not 1 (tolerance " +
             fmt_double(row_sum_tolerance) + ")");
      if (!std::isfinite(expected))
        fail(where() + ": the expected reward overflows (" + fmt_double(expected) + ")");
      expected_reward_[k] = expected;
    }
  }

  // The uniform strides (uniform_rows, uniform_row_nonzeros).
  {
    const RowIndex a = d_.state_rows[1];
    bool uniform = a > 0;
    for (std::size_t s = 0; uniform && s <= S; ++s)
      uniform = d_.state_rows[s] == static_cast<RowIndex>(s) * a;
    if (uniform) uniform_rows_ = a;
    const NonzeroIndex n = R > 0 ? d_.row_nonzeros[1] : 0;
    uniform = n > 0;
    for (std::size_t k = 0; uniform && k <= R; ++k)
      uniform = d_.row_nonzeros[k] == static_cast<NonzeroIndex>(k) * n;
    if (uniform) uniform_row_nonzeros_ = n;
  }

  if (!d_.start.empty()) {
    if (d_.start.size() != S)
      fail("the start distribution has " + std::to_string(d_.start.size()) + " entries for " +
           std::to_string(S) + " states");
    double sum = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
      const double p = d_.start[s];
      if (!(p >= 0.0) || !std::isfinite(p))
        fail("start distribution: the probability of state '" + d_.state_names[s] + "' is " +
             fmt_double(p));
      sum += p;
    }
    if (!(std::abs(sum - 1.0) <= row_sum_tolerance))
      fail("the start distribution sums to " + fmt_double(sum) + ", not 1");
  }
}

StateIndex Mdp::num_terminal_states() const noexcept {
  StateIndex n = 0;
  for (StateIndex s = 0; s < num_states(); ++s) n += is_terminal(s) ? 1 : 0;
  return n;
}

StateIndex Mdp::row_state(RowIndex k) const noexcept {
  // The first state whose row range ends after k.
  auto it = std::upper_bound(d_.state_rows.begin() + 1, d_.state_rows.end(), k);
  return static_cast<StateIndex>(it - (d_.state_rows.begin() + 1));
}

std::optional<RowIndex> Mdp::find_row(StateIndex s, ActionIndex a) const noexcept {
  for (RowIndex k = row_begin(s); k < row_end(s); ++k)
    if (d_.row_action[k] == a) return k;
  return std::nullopt;
}

std::optional<StateIndex> Mdp::find_state(std::string_view name) const {
  for (std::size_t s = 0; s < d_.state_names.size(); ++s)
    if (d_.state_names[s] == name) return static_cast<StateIndex>(s);
  return std::nullopt;
}

std::optional<ActionIndex> Mdp::find_action(std::string_view name) const {
  for (std::size_t a = 0; a < d_.action_names.size(); ++a)
    if (d_.action_names[a] == name) return static_cast<ActionIndex>(a);
  return std::nullopt;
}

}  // namespace mdp
