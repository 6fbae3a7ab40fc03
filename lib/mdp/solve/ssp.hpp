#pragma once
/// @file
/// Discount 1: total-reward (stochastic shortest path) models, made safe for every solver.
///
/// With γ = 1 the total reward is finite only if the process stops. mdplab reduces any
/// discount-1 model to a proper stochastic shortest-path problem in the sense of Bertsekas &
/// Tsitsiklis (1991) — a proper policy exists and every improper policy has value −∞ from
/// some state — or refuses it with a message naming a state (docs/solvers.md):
///
/// 1. **Zero-reward end components are collapsed.** An end component (a set of states with
///    rows that never leave it and connect it) whose rows all have reward exactly 0 lets a
///    policy stay forever at value 0; it makes the Bellman fixed point non-unique and breaks
///    policy iteration. Each maximal one becomes a single state keeping the component's exit
///    rows plus a "stay" row (reward 0) to a fresh terminal state.
/// 2. **Positive cycles are refused.** In every maximal end component of the reduced model
///    whose internal rows include a positive reward, the best average reward g* of staying is
///    bracketed by relative value iteration with the aperiodicity transform and the bounds
///    min(T̃v − v) ≤ g̃* ≤ max(T̃v − v) (Puterman §8.5.4, §9.5): g* > 0 means the total reward
///    is unbounded; g* = 0 with non-zero rewards means it oscillates. Both are refused.
/// 3. **Termination must be reachable.** A backward search from the terminal states must
///    reach every state; it also yields a proper policy (in each state, a row that reaches a
///    state nearer to termination).
///
/// After this every end component has negative average reward, so value iteration converges,
/// and policy iteration started from a proper policy stays proper.

#include <optional>
#include <string_view>
#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/solve/end_components.hpp"
#include "mdp/solve/solution.hpp"

namespace mdp {

/// A discount-1 model prepared for the solvers (see the file comment), with the maps that
/// carry results back to the original model.
class TotalRewardModel {
 public:
  /// Analyses `m` (which must outlive this object). Throws `SolverError` for a model whose
  /// total reward is unbounded or undefined, naming the state and action at fault.
  explicit TotalRewardModel(const Mdp& m);

  /// The model to solve: the original, or the reduced one when components were collapsed.
  const Mdp& model() const noexcept { return reduced_ ? *reduced_ : *original_; }
  /// Whether zero-reward components were collapsed.
  bool reduced() const noexcept { return reduced_.has_value(); }
  /// The collapsed zero-reward end components (original state indices).
  const std::vector<EndComponent>& components() const noexcept { return components_; }
  /// A proper policy of `model()`.
  const Policy& proper() const noexcept { return proper_; }

  /// Values of `model()` mapped to the original states.
  std::vector<double> lift_values(const std::vector<double>& reduced_values) const;
  /// A policy of `model()` mapped to the original model. Inside a collapsed component whose
  /// choice is an exit row from state z, the other states walk to z along the component's
  /// zero-reward rows; when the choice is "stay", each state takes a zero-reward row of the
  /// component, so the process stays in it forever at reward 0.
  Policy lift_policy(const Policy& reduced_policy) const;
  /// The original row of a row of `model()`, or kNoRow for a "stay" row.
  RowIndex original_row(RowIndex reduced_row) const noexcept {
    return reduced_ ? row_origin_[reduced_row] : reduced_row;
  }

 private:
  void collapse();
  void check_cycles() const;

  const Mdp* original_;
  std::optional<Mdp> reduced_;
  std::vector<EndComponent> components_;
  std::vector<StateIndex> to_reduced_;  // original state -> reduced state
  std::vector<int> component_of_;       // original state -> component index or -1
  std::vector<RowIndex> row_origin_;    // reduced row -> original row, kNoRow for "stay"
  Policy proper_;
};

/// Solves a discount-1 model with `method` ("vi", "gs", "pi", "mpi", "lp"): the method runs on
/// the prepared model (for vi, gs and mpi until the largest change is below ε; lp as in the
/// discounted case), its greedy policy is made proper where it is not (states that would never
/// terminate take the proper policy's row), and policy iteration from there certifies the
/// result — it evaluates exactly, and stops when no action improves beyond rounding. The
/// certification's steps are counted in `iterations` and `polish_steps`. `error_bound` is the
/// evaluation's residual bound times the expected number of steps to termination, a bound on
/// |value − v_π| for the returned policy π.
Solution solve_total_reward(const Mdp& m, SolveMethod method, const SolveOptions& options);

}  // namespace mdp
