#pragma once
/// @file
/// The model of one rank of the distributed backend in PETSc form, and the operations its
/// solvers (solver.cpp) make on it: Bellman backups, policy systems, certified residuals and
/// the MacQueen certificate, each the serial code's arithmetic on the rank's block. Internal to
/// the backend: not installed, included by its sources only.

#include <mpi.h>
#include <petscksp.h>

#include <cstdint>
#include <vector>

#include "mdp/distributed/block.hpp"
#include "mdp/distributed/petsc_check.hpp"
#include "mdp/solve/bounds.hpp"

namespace mdp::distributed::detail {

/// `x` as a PetscInt; throws `InvalidArgument` naming `what` when it does not fit this PETSc's
/// indices.
PetscInt petsc_int(std::int64_t x, const char* what);

/// The global extremes of one backup (min Δ, max Δ, max |Δ|, max |w|) and the observers' stop
/// flag (any rank's), in one `MPI_Allreduce`.
BackupExtremes global_extremes(const BackupExtremes& x, bool& stop);

/// The maximum of `x` over the ranks.
double global_max(double x);

/// The sum of `x` over the ranks.
std::int64_t global_sum(std::int64_t x);

/// Every rank's `x`, in rank order, on every rank.
template <class T>
std::vector<T> gather_one(T x, MPI_Datatype type) {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::vector<T> all(static_cast<std::size_t>(size));
  MPI_Allgather(&x, 1, type, all.data(), 1, type, PETSC_COMM_WORLD);
  return all;
}

/// The model of one rank in PETSc form, and the operations of the solvers on it. Every
/// operation is collective unless it only reads local data.
class Engine {
 public:
  /// Builds P (an MPIAIJ matrix: this rank's rows, its states as local columns), the
  /// expected rewards and the work vectors of `b`, which must outlive the engine. Collective.
  explicit Engine(const StateBlock& b);

  /// The discount γ.
  double gamma() const { return b_.discount; }
  /// A value vector (one entry per owned state).
  Vec v() const { return v_; }
  /// A second value vector.
  Vec w() const { return w_; }
  /// A third value vector.
  Vec u() const { return u_; }
  /// The successor values this rank receives per backup (the columns of P's off-rank part).
  std::int64_t halo() const { return halo_; }
  /// The greedy row (global index) of each owned state, from the last `bellman`.
  const std::vector<RowIndex>& greedy() const { return greedy_; }
  /// Wall time spent in `bellman`.
  double seconds_in_bellman = 0.0;

  /// w = T v, greedy = the first maximising row (global index) of each state. Returns the
  /// number of states (on this rank) whose greedy row changed.
  std::int64_t bellman(Vec v, Vec w);

  /// Q per local row from v: r + γ P v.
  std::vector<double> q_values(Vec v);

  /// The extremes of w − v over this rank's states.
  BackupExtremes local_extremes(Vec v, Vec w);

  /// The serial backup_rounding for the backup of a vector whose largest entry is vmax.
  double rounding(Vec x);

  /// Builds P_π (and, when `with_identity`, A = I − γP_π) for the policy `rows` (global row per
  /// owned state, kNoRow for terminal states), and r_π.
  void build_policy(const std::vector<RowIndex>& rows, bool with_identity);

  /// The stochastic policy that takes local row k with probability `weights[k]`: A = I − γP_π
  /// assembled for the Krylov solver (row s of P_π is Σ_a π(a|s) P(·|s,a), duplicate successors
  /// merged), r_π = Σ_a π(a|s) r(s,a), and what the rounding allowance of the certified
  /// residual needs, exactly as PolicySystem keeps it: Σ_a π(a|s)|r(s,a)| and the number of
  /// floating-point terms of each state's residual.
  void build_mixture(const std::vector<double>& weights);

  /// The serial PolicySystem::residual_bound of x for the mixture of `build_mixture`, through
  /// one global maximum: per state the computed residual r_π − x + γ Σ_a π(a|s) (P x)(s,a),
  /// summed in that mixed form (each row's P x first, then the weighted sum, as the serial
  /// code does), plus the worst-case rounding of computing it, 1.01·terms·u·(Σ π|r| + |x| +
  /// γ Σ π (P|x|)) (Higham §3.1: a sum of n products carries at most γ_n relative error, in any
  /// order of summation — PETSc's MatMult adds the off-rank part last, which the bound
  /// covers). Returns the bound and, in `computed`, the computed max |residual| alone.
  double residual_bound_mixed(Vec x, const std::vector<double>& weights, double& computed);

  /// Q per local row from the owned values `value` (the halo exchange inside q_values).
  std::vector<double> q_of(const std::vector<double>& value);

  /// The owned entries of x.
  std::vector<double> local_values(Vec x);

  /// A new vector `x` (of this engine's layout) holding the owned entries `value`: the inverse
  /// of `local_values`.
  void make_vec(const std::vector<double>& value, OwnedVec& x);

  /// out = r_π + γ P_π in.
  void policy_backup(Vec in, Vec out);

  /// A = I − γP_π (after `build_policy` with the identity, or `build_mixture`).
  Mat system() const { return a_; }
  /// r_π (after `build_policy` or `build_mixture`).
  Vec rpi() const { return rpi_; }

  /// The certified solution of (v, w = T v), as macqueen_certificate fills it.
  void certify(Vec v, Vec w, double rho, const BackupExtremes& x, std::vector<double>& value,
               std::vector<double>& lower, std::vector<double>& upper, double& bound);

  /// v = c·1 with T v ≥ v (the serial mpi_initial_values), terminal states 0.
  void initial_values(Vec v);

  /// The tie tolerance of optimal_action_tolerance with the global max |v|, and the optimal
  /// rows of each owned state (as optimal_actions selects them), flattened with offsets.
  double optimal_rows(Vec v, double bound, std::vector<std::int64_t>& counts,
                      std::vector<RowIndex>& rows, std::vector<double>* q_out);

 private:
  const StateBlock& b_;
  int rank_ = 0, size_ = 1;
  StateIndex n_ = 0;
  RowIndex rows_ = 0;
  std::vector<double> r_;
  NonzeroIndex longest_ = 0;
  double rmax_ = 0.0;
  std::int64_t halo_ = 0;
  OwnedMat p_, ppi_, a_;
  OwnedVec v_, pv_, pabs_, w_, u_, rpi_;
  std::vector<double> abs_rpi_;  // Σ_a π(a|s)|r(s,a)| (build_mixture)
  std::vector<int> terms_;       // floating-point terms of each state's residual
  std::vector<char> mixed_;      // the state takes some row (not terminal)
  std::vector<RowIndex> greedy_;
};

}  // namespace mdp::distributed::detail
