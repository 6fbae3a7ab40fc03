#pragma once
/// @file
/// The linear system (I − γP_π) v = r_π of a stationary policy, kept matrix-free.
///
/// This is the building block of exact policy evaluation (policy_evaluation.hpp): the direct
/// method turns it into a sparse matrix for UMFPACK, the iterative method multiplies by it
/// without ever storing P_π, and both certify their answer through `residual_bound`.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "mdp/model/policy.hpp"

namespace mdp {

class PolicySystem;

/// The transition rows a `PolicySystem` takes, copied out of the model: entry i of
/// `PolicySystem::rows()` keeps its successors and probabilities, contiguous and in order.
///
/// With several actions per state a policy's rows are a fraction of the model's (every A-th
/// row of it, scattered), and iterative evaluation reads them twice per BiCGSTAB iteration and
/// once per certified residual. Copied, they stream contiguously and, up to about 10⁵–10⁶
/// states, stay in the cache between products (docs/performance.md: `mdplab learn` on random
/// 10⁵, whose metrics evaluate each run's greedy policy). `PolicySystem::multiply` and
/// `residual_bound` given the copy add the same terms in the same order as without it, so the
/// results are the same bits.
class CompactRows {
 public:
  /// Copies the rows of `sys` (12 bytes per nonzero of P_π, one pass over them).
  explicit CompactRows(const PolicySystem& sys);
  /// Whether a copy pays: the policy's rows hold at most half of the model's nonzeros.
  static bool worthwhile(const PolicySystem& sys) noexcept;

 private:
  friend class PolicySystem;
  std::vector<std::size_t> row_nz_;  // per entry i of rows(): its first nonzero here
  std::vector<StateIndex> next_;
  std::vector<double> prob_;
};

/// (I − γP_π) v = r_π for a deterministic or stochastic policy π of an `Mdp`.
///
/// Row s of P_π is Σ_a π(a|s) P(·|s,a); entry s of r_π is Σ_a π(a|s) r(s,a). A terminal state
/// keeps the identity row with right-hand side 0, so its value is exactly 0. The policy is
/// stored as weighted rows (one row of weight 1 per state for a deterministic policy); the
/// transitions are read from the model, or from a `CompactRows` copy of the policy's rows
/// (iterative evaluation makes one when it pays: see `EvaluationMethod::iterative`).
class PolicySystem {
 public:
  /// The system of a deterministic policy (validated; throws `InvalidArgument`).
  PolicySystem(const Mdp& m, const Policy& policy);
  /// The system of a stochastic policy (validated; rows of probability 0 are skipped).
  PolicySystem(const Mdp& m, const StochasticPolicy& policy);

  /// The model.
  const Mdp& mdp() const noexcept { return *m_; }
  /// Number of unknowns (the number of states).
  StateIndex size() const noexcept { return m_->num_states(); }
  /// The discount γ.
  double discount() const noexcept { return gamma_; }

  /// y = (I − γP_π) x. Parallel over states; the result does not depend on the thread count.
  /// With `rows` (a copy of this system's rows) P_π is read from the copy: the same bits.
  void multiply(const double* x, double* y, const CompactRows* rows = nullptr) const;

  /// The right-hand side r_π (0 for terminal states).
  const std::vector<double>& rhs() const noexcept { return b_; }
  /// The diagonal of I − γP_π (the Jacobi preconditioner).
  const std::vector<double>& diagonal() const noexcept { return diag_; }

  /// Computes `r = rhs − (I − γP_π) x` into `r` (may be null) and returns a rigorous upper bound
  /// on max_s |b_s − ((I − γP_π) x)_s| in exact arithmetic: the computed residual plus, per
  /// state, the worst-case rounding error of computing it (Higham, *Accuracy and Stability of
  /// Numerical Algorithms*, §3.1: a sum of n products carries at most γ_n = nu/(1−nu) relative
  /// error). With `rhs_ones` the right-hand side is 1 on non-terminal states (the
  /// expected-steps system) instead of r_π. With `rows` P_π is read from that copy of this
  /// system's rows: the same bits.
  double residual_bound(const std::vector<double>& x, std::vector<double>* r, bool rhs_ones = false,
                        const CompactRows* rows = nullptr) const;

  /// With γ = 1: the first state from which the policy never reaches a terminal state (a
  /// backward search from the terminal states over transitions of positive probability), or
  /// nothing when the policy is proper. Always nothing when γ < 1.
  std::optional<StateIndex> first_nonterminating_state() const;

  /// The rows taken in state `s` (a half-open range into `rows()` and `weights()`).
  std::pair<std::size_t, std::size_t> state_range(StateIndex s) const noexcept {
    return {offsets_[s], offsets_[s + 1]};
  }
  /// The model rows of the policy, state by state.
  const std::vector<RowIndex>& rows() const noexcept { return rows_; }
  /// π(a|s) of each entry of `rows()`.
  const std::vector<double>& weights() const noexcept { return weights_; }
  /// Number of nonzeros of I − γP_π before merging duplicate successors (an upper bound).
  std::size_t nonzeros() const noexcept { return nonzeros_; }

 private:
  void finish();
  template <class Rows>
  void multiply_rows(const Rows& rows, const double* x, double* y) const;
  template <class Rows>
  double residual_bound_rows(const Rows& rows, const std::vector<double>& x, double* out,
                             bool rhs_ones) const;

  const Mdp* m_;
  double gamma_;
  std::vector<std::size_t> offsets_;  // per state into rows_/weights_
  std::vector<RowIndex> rows_;
  std::vector<double> weights_;
  std::vector<double> b_;      // r_π
  std::vector<double> abs_r_;  // Σ_a π(a|s) |r(s,a)|, for the rounding allowance
  std::vector<double> diag_;   // 1 − γ P_π(s|s)
  std::vector<int> terms_;     // the number of floating-point terms in row s of the residual
  std::size_t nonzeros_ = 0;
};

}  // namespace mdp
