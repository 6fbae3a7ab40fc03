#pragma once
/// @file
/// The finite MDP in state–action row form (see docs/model.md).

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/model/types.hpp"

namespace mdp {

/// The raw arrays of a model, in state–action row form. `Mdp` validates them on construction;
/// `MdpBuilder` produces them from transitions given one at a time.
///
/// Row `k` is one state–action pair. The rows of state `s` are
/// `state_rows[s] .. state_rows[s+1]`; a state with no rows is terminal (its value is 0).
/// The transitions of row `k` are the nonzeros `row_nonzeros[k] .. row_nonzeros[k+1]` of the
/// CSR arrays `next_state`, `probability` and `reward` (the reward of that transition).
struct MdpData {
  std::vector<std::string> state_names;    ///< one name per state
  std::vector<std::string> action_names;   ///< the global list of action names
  std::vector<RowIndex> state_rows;        ///< size S+1, non-decreasing, from 0 to R
  std::vector<ActionIndex> row_action;     ///< size R: the action of each row
  std::vector<NonzeroIndex> row_nonzeros;  ///< size R+1, non-decreasing, from 0 to NNZ
  std::vector<StateIndex> next_state;      ///< size NNZ, strictly increasing within a row
  std::vector<double> probability;         ///< size NNZ, in (0, 1], each row sums to 1
  std::vector<double> reward;              ///< size NNZ: R(s, a, s')
  double discount = 1.0;                   ///< γ in (0, 1]
  Sense sense = Sense::reward;             ///< how values are reported
  std::vector<double> start;               ///< empty, or a distribution over states
  std::string name;                        ///< a short description of where the model came from
};

/// A validated finite Markov decision process.
///
/// Data is immutable after construction. Rewards are always stored in maximisation form: a
/// model whose file speaks of costs keeps `-cost` and `sense() == Sense::cost`, so solvers
/// maximise and reporters negate values back (see `to_user_value`).
class Mdp {
 public:
  /// Validates `data` and takes ownership. Tolerance `row_sum_tolerance` bounds
  /// |Σ_s' P(s'|s,a) − 1|. Throws `ModelError` naming the state and action of the first
  /// violation.
  explicit Mdp(MdpData data, double row_sum_tolerance = 1e-9);

  /// Number of states S.
  StateIndex num_states() const noexcept { return static_cast<StateIndex>(d_.state_names.size()); }
  /// Number of distinct action names.
  ActionIndex num_actions() const noexcept {
    return static_cast<ActionIndex>(d_.action_names.size());
  }
  /// Number of state–action rows R.
  RowIndex num_rows() const noexcept { return static_cast<RowIndex>(d_.row_action.size()); }
  /// Number of nonzero transitions.
  NonzeroIndex num_nonzeros() const noexcept {
    return static_cast<NonzeroIndex>(d_.next_state.size());
  }
  /// The discount factor γ ∈ (0, 1].
  double discount() const noexcept { return d_.discount; }
  /// Whether the user's numbers are rewards or costs.
  Sense sense() const noexcept { return d_.sense; }
  /// A short description of the model's origin (a file name, a problem name).
  const std::string& name() const noexcept { return d_.name; }

  /// First row of state `s`.
  RowIndex row_begin(StateIndex s) const noexcept { return d_.state_rows[s]; }
  /// One past the last row of state `s`.
  RowIndex row_end(StateIndex s) const noexcept { return d_.state_rows[s + 1]; }
  /// Number of actions available in state `s`.
  RowIndex num_actions_in(StateIndex s) const noexcept { return row_end(s) - row_begin(s); }
  /// True when state `s` has no actions (its value is 0 by definition).
  bool is_terminal(StateIndex s) const noexcept { return row_begin(s) == row_end(s); }
  /// Number of terminal states.
  StateIndex num_terminal_states() const noexcept;
  /// The state a row belongs to (binary search over the row offsets).
  StateIndex row_state(RowIndex k) const noexcept;
  /// The action (index into `action_names()`) of row `k`.
  ActionIndex row_action(RowIndex k) const noexcept { return d_.row_action[k]; }
  /// The row of action `a` in state `s`, if the state has it.
  std::optional<RowIndex> find_row(StateIndex s, ActionIndex a) const noexcept;

  /// First nonzero of row `k`.
  NonzeroIndex nz_begin(RowIndex k) const noexcept { return d_.row_nonzeros[k]; }
  /// One past the last nonzero of row `k`.
  NonzeroIndex nz_end(RowIndex k) const noexcept { return d_.row_nonzeros[k + 1]; }

  /// A when every state has exactly A ≥ 1 rows (no terminal state), else 0. Kernels use it to
  /// compute row offsets (s·A) rather than load them.
  RowIndex uniform_rows() const noexcept { return uniform_rows_; }
  /// n when every row has exactly n nonzeros (and there is at least one row), else 0.
  NonzeroIndex uniform_row_nonzeros() const noexcept { return uniform_row_nonzeros_; }

  /// Row offsets per state, size S+1.
  std::span<const RowIndex> state_rows() const noexcept { return d_.state_rows; }
  /// Nonzero offsets per row, size R+1.
  std::span<const NonzeroIndex> row_nonzeros() const noexcept { return d_.row_nonzeros; }
  /// Successor state of each nonzero.
  std::span<const StateIndex> next_states() const noexcept { return d_.next_state; }
  /// Probability of each nonzero.
  std::span<const double> probabilities() const noexcept { return d_.probability; }
  /// Reward R(s, a, s') of each nonzero (maximisation form).
  std::span<const double> rewards() const noexcept { return d_.reward; }
  /// Expected reward r(s, a) = Σ_s' P(s'|s,a) R(s,a,s') of each row (maximisation form).
  std::span<const double> expected_rewards() const noexcept { return expected_reward_; }
  /// The action index of each row.
  std::span<const ActionIndex> row_actions() const noexcept { return d_.row_action; }

  /// State names, one per state.
  const std::vector<std::string>& state_names() const noexcept { return d_.state_names; }
  /// Action names (the global list; a state may have only some of them).
  const std::vector<std::string>& action_names() const noexcept { return d_.action_names; }
  /// Name of state `s`.
  const std::string& state_name(StateIndex s) const noexcept { return d_.state_names[s]; }
  /// Name of action `a`.
  const std::string& action_name(ActionIndex a) const noexcept { return d_.action_names[a]; }
  /// Name of the action of row `k`.
  const std::string& row_action_name(RowIndex k) const noexcept {
    return d_.action_names[d_.row_action[k]];
  }
  /// The state called `name`, if any.
  std::optional<StateIndex> find_state(std::string_view name) const;
  /// The action called `name`, if any.
  std::optional<ActionIndex> find_action(std::string_view name) const;

  /// The start distribution (empty when the model has none).
  const std::vector<double>& start_distribution() const noexcept { return d_.start; }

  /// Converts a value in maximisation form to the user's terms (negated for a cost model).
  double to_user_value(double v) const noexcept { return d_.sense == Sense::cost ? -v : v; }

  /// The raw arrays (for writers and for building modified copies).
  const MdpData& data() const noexcept { return d_; }

 private:
  MdpData d_;
  std::vector<double> expected_reward_;
  RowIndex uniform_rows_ = 0;
  NonzeroIndex uniform_row_nonzeros_ = 0;
};

/// Text for diagnostics: `state 'name', action 'name'` of row `k`.
std::string describe_row(const Mdp& m, RowIndex k);

}  // namespace mdp
