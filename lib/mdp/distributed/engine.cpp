#include "mdp/distributed/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mdp/model/error.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::distributed::detail {

PetscInt petsc_int(std::int64_t x, const char* what) {
  if (x > static_cast<std::int64_t>(std::numeric_limits<PetscInt>::max()))
    throw InvalidArgument(
        std::string("this PETSc uses 32-bit indices and the model has too many ") + what + " (" +
        std::to_string(x) + ") on one rank or in all");
  return static_cast<PetscInt>(x);
}

// Global reductions of the extremes of one backup: min Δ, max Δ, max |Δ|, max |w| and the
// observer's stop flag in one MPI_Allreduce (min as the max of the negation).
BackupExtremes global_extremes(const BackupExtremes& x, bool& stop) {
  double buf[5] = {-x.lo, x.hi, x.max_abs_delta, x.max_abs_w, stop ? 1.0 : 0.0};
  MPI_Allreduce(MPI_IN_PLACE, buf, 5, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  stop = buf[4] > 0.0;
  return {-buf[0], buf[1], buf[2], buf[3]};
}

double global_max(double x) {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return x;
}

std::int64_t global_sum(std::int64_t x) {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_INT64_T, MPI_SUM, PETSC_COMM_WORLD);
  return x;
}

Engine::Engine(const StateBlock& b) : b_(b) {
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank_);
  MPI_Comm_size(PETSC_COMM_WORLD, &size_);
  n_ = b.num_local_states();
  rows_ = b.num_local_rows();
  // Expected rewards r(s,a) = Σ P R, summed in row order as Mdp does.
  r_.resize(static_cast<std::size_t>(rows_));
  NonzeroIndex longest = 0;
  double rmax = 0.0;
  for (RowIndex k = 0; k < rows_; ++k) {
    double acc = 0.0;
    for (NonzeroIndex j = b.row_nonzeros[k]; j < b.row_nonzeros[k + 1]; ++j)
      acc += b.probability[j] * b.reward[j];
    r_[k] = acc;
    rmax = std::max(rmax, std::abs(acc));
    longest = std::max(longest, b.row_nonzeros[k + 1] - b.row_nonzeros[k]);
  }
  longest_ = static_cast<NonzeroIndex>(global_max(static_cast<double>(longest)));
  rmax_ = global_max(rmax);
  // P as MPIAIJ: local rows = the block's rows, local columns = the block's states.
  std::vector<PetscInt> ia(static_cast<std::size_t>(rows_) + 1), ja(b.next_state.size());
  for (std::size_t k = 0; k < ia.size(); ++k) ia[k] = petsc_int(b.row_nonzeros[k], "nonzeros");
  for (std::size_t j = 0; j < ja.size(); ++j) ja[j] = b.next_state[j];
  MDP_PETSC(MatCreateMPIAIJWithArrays(PETSC_COMM_WORLD, petsc_int(rows_, "rows"), n_,
                                      petsc_int(b.global_rows, "rows"), b.global_states, ia.data(),
                                      ja.data(), b.probability.data(), p_.out()));
  MDP_PETSC(MatCreateVecs(p_, v_.out(), pv_.out()));
  MDP_PETSC(VecDuplicate(pv_, pabs_.out()));
  MDP_PETSC(VecDuplicate(v_, w_.out()));
  MDP_PETSC(VecDuplicate(v_, u_.out()));
  MDP_PETSC(VecDuplicate(v_, rpi_.out()));
  // The successor values this rank receives per backup: the columns of P's off-diagonal part.
  Mat diag = nullptr, off = nullptr;
  const PetscInt* colmap = nullptr;
  PetscInt orows = 0, ocols = 0;
  if (size_ > 1) {
    MDP_PETSC(MatMPIAIJGetSeqAIJ(p_, &diag, &off, &colmap));
    MDP_PETSC(MatGetSize(off, &orows, &ocols));
  }
  halo_ = ocols;
  greedy_.assign(static_cast<std::size_t>(n_), kNoRow);
}

std::int64_t Engine::bellman(Vec v, Vec w) {
  Stopwatch clock;
  MDP_PETSC(MatMult(p_, v, pv_));
  const PetscScalar* pv = nullptr;
  PetscScalar* out = nullptr;
  MDP_PETSC(VecGetArrayRead(pv_, &pv));
  MDP_PETSC(VecGetArray(w, &out));
  const double g = gamma();
  std::int64_t changes = 0;
  for (StateIndex i = 0; i < n_; ++i) {
    const RowIndex lo = b_.state_rows[i], hi = b_.state_rows[i + 1];
    if (lo == hi) {
      out[i] = 0.0;
      continue;
    }
    double best = -std::numeric_limits<double>::infinity();
    RowIndex best_row = lo;
    for (RowIndex k = lo; k < hi; ++k) {
      const double q = r_[k] + g * pv[k];
      if (q > best) {
        best = q;
        best_row = k;
      }
    }
    out[i] = best;
    const RowIndex global = b_.first_row + best_row;
    if (greedy_[i] != global) {
      greedy_[i] = global;
      ++changes;
    }
  }
  MDP_PETSC(VecRestoreArray(w, &out));
  MDP_PETSC(VecRestoreArrayRead(pv_, &pv));
  seconds_in_bellman += clock.seconds();
  return changes;
}

std::vector<double> Engine::q_values(Vec v) {
  MDP_PETSC(MatMult(p_, v, pv_));
  const PetscScalar* pv = nullptr;
  MDP_PETSC(VecGetArrayRead(pv_, &pv));
  std::vector<double> q(static_cast<std::size_t>(rows_));
  for (RowIndex k = 0; k < rows_; ++k) q[k] = r_[k] + gamma() * pv[k];
  MDP_PETSC(VecRestoreArrayRead(pv_, &pv));
  return q;
}

BackupExtremes Engine::local_extremes(Vec v, Vec w) {
  const PetscScalar *a = nullptr, *c = nullptr;
  MDP_PETSC(VecGetArrayRead(v, &a));
  MDP_PETSC(VecGetArrayRead(w, &c));
  const BackupExtremes x = backup_extremes(a, c, static_cast<std::size_t>(n_));
  MDP_PETSC(VecRestoreArrayRead(w, &c));
  MDP_PETSC(VecRestoreArrayRead(v, &a));
  return x;
}

double Engine::rounding(Vec x) {
  PetscReal vmax = 0.0;
  MDP_PETSC(VecNorm(x, NORM_INFINITY, &vmax));
  return backup_rounding_bound(longest_, rmax_, gamma(), vmax);
}

void Engine::build_policy(const std::vector<RowIndex>& rows, bool with_identity) {
  std::vector<PetscInt> ia(static_cast<std::size_t>(n_) + 1, 0), ja, ai(ia.size(), 0), aj;
  std::vector<PetscScalar> pa, aa;
  PetscScalar* rpi = nullptr;
  MDP_PETSC(VecGetArray(rpi_, &rpi));
  const double g = gamma();
  for (StateIndex i = 0; i < n_; ++i) {
    const StateIndex s = b_.first_state + i;
    const RowIndex k = rows[static_cast<std::size_t>(i)];
    bool diagonal_done = !with_identity;
    if (k == kNoRow) {
      rpi[i] = 0.0;
    } else {
      const RowIndex local = k - b_.first_row;
      rpi[i] = r_[local];
      for (NonzeroIndex j = b_.row_nonzeros[local]; j < b_.row_nonzeros[local + 1]; ++j) {
        const StateIndex t = b_.next_state[j];
        ja.push_back(t);
        pa.push_back(b_.probability[j]);
        if (!with_identity) continue;
        if (!diagonal_done && t > s) {
          aj.push_back(s);
          aa.push_back(1.0);
          diagonal_done = true;
        }
        aj.push_back(t);
        aa.push_back(t == s ? 1.0 - g * b_.probability[j] : -g * b_.probability[j]);
        if (t == s) diagonal_done = true;
      }
    }
    if (!diagonal_done) {
      aj.push_back(s);
      aa.push_back(1.0);
    }
    ia[i + 1] = static_cast<PetscInt>(ja.size());
    ai[i + 1] = static_cast<PetscInt>(aj.size());
  }
  MDP_PETSC(VecRestoreArray(rpi_, &rpi));
  MDP_PETSC(MatCreateMPIAIJWithArrays(PETSC_COMM_WORLD, n_, n_, b_.global_states, b_.global_states,
                                      ia.data(), ja.data(), pa.data(), ppi_.out()));
  if (with_identity)
    MDP_PETSC(MatCreateMPIAIJWithArrays(PETSC_COMM_WORLD, n_, n_, b_.global_states,
                                        b_.global_states, ai.data(), aj.data(), aa.data(),
                                        a_.out()));
}

void Engine::build_mixture(const std::vector<double>& weights) {
  std::vector<PetscInt> ai(static_cast<std::size_t>(n_) + 1, 0), aj;
  std::vector<PetscScalar> aa;
  std::vector<std::pair<StateIndex, double>> entries;
  PetscScalar* rpi = nullptr;
  MDP_PETSC(VecGetArray(rpi_, &rpi));
  abs_rpi_.assign(static_cast<std::size_t>(n_), 0.0);
  terms_.assign(static_cast<std::size_t>(n_), 1);
  mixed_.assign(static_cast<std::size_t>(n_), 0);
  const double g = gamma();
  for (StateIndex i = 0; i < n_; ++i) {
    const StateIndex s = b_.first_state + i;
    double r = 0.0, ar = 0.0;
    int terms = 0;
    entries.clear();
    for (RowIndex k = b_.state_rows[i]; k < b_.state_rows[i + 1]; ++k) {
      const double w = weights[static_cast<std::size_t>(k)];
      if (!(w > 0.0)) continue;  // rows of probability 0 are skipped, as PolicySystem does
      r += w * r_[k];
      ar += w * std::abs(r_[k]);
      for (NonzeroIndex j = b_.row_nonzeros[k]; j < b_.row_nonzeros[k + 1]; ++j)
        entries.emplace_back(b_.next_state[j], w * b_.probability[j]);
      terms += static_cast<int>(b_.row_nonzeros[k + 1] - b_.row_nonzeros[k]) + 2;
      mixed_[i] = 1;
    }
    rpi[i] = r;
    abs_rpi_[i] = ar;
    terms_[i] = terms + 4;
    entries.emplace_back(s, 0.0);  // the identity's diagonal, always present
    std::sort(entries.begin(), entries.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t e = 0; e < entries.size();) {
      const StateIndex t = entries[e].first;
      double p = 0.0;
      for (; e < entries.size() && entries[e].first == t; ++e) p += entries[e].second;
      aj.push_back(t);
      aa.push_back((t == s ? 1.0 : 0.0) - g * p);
    }
    ai[i + 1] = static_cast<PetscInt>(aj.size());
  }
  MDP_PETSC(VecRestoreArray(rpi_, &rpi));
  MDP_PETSC(MatCreateMPIAIJWithArrays(PETSC_COMM_WORLD, n_, n_, b_.global_states, b_.global_states,
                                      ai.data(), aj.data(), aa.data(), a_.out()));
}

double Engine::residual_bound_mixed(Vec x, const std::vector<double>& weights, double& computed) {
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  MDP_PETSC(MatMult(p_, x, pv_));
  MDP_PETSC(VecCopy(x, u_));
  MDP_PETSC(VecAbs(u_));
  MDP_PETSC(MatMult(p_, u_, pabs_));
  const PetscScalar *px = nullptr, *pa = nullptr, *xs = nullptr, *rpi = nullptr;
  MDP_PETSC(VecGetArrayRead(pv_, &px));
  MDP_PETSC(VecGetArrayRead(pabs_, &pa));
  MDP_PETSC(VecGetArrayRead(x, &xs));
  MDP_PETSC(VecGetArrayRead(rpi_, &rpi));
  const double g = gamma();
  double bound = 0.0, plain = 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  for (StateIndex i = 0; i < n_; ++i) {
    if (!mixed_[i]) {  // terminal: the equation is x_s = 0
      bound = std::isnan(xs[i]) ? inf : std::max(bound, std::abs(xs[i]));
      plain = std::isnan(xs[i]) ? inf : std::max(plain, std::abs(xs[i]));
      continue;
    }
    double acc = 0.0, abs_acc = 0.0;
    for (RowIndex k = b_.state_rows[i]; k < b_.state_rows[i + 1]; ++k) {
      const double w = weights[static_cast<std::size_t>(k)];
      if (!(w > 0.0)) continue;
      acc += w * px[k];
      abs_acc += w * pa[k];
    }
    const double res = rpi[i] - (xs[i] - g * acc);
    const double magnitude = abs_rpi_[i] + std::abs(xs[i]) + g * abs_acc;
    const double e = std::abs(res) + 1.01 * terms_[static_cast<std::size_t>(i)] * u * magnitude;
    bound = std::isnan(e) ? inf : std::max(bound, e);
    plain = std::isnan(res) ? inf : std::max(plain, std::abs(res));
  }
  MDP_PETSC(VecRestoreArrayRead(rpi_, &rpi));
  MDP_PETSC(VecRestoreArrayRead(x, &xs));
  MDP_PETSC(VecRestoreArrayRead(pabs_, &pa));
  MDP_PETSC(VecRestoreArrayRead(pv_, &px));
  double buf[2] = {bound, plain};
  MPI_Allreduce(MPI_IN_PLACE, buf, 2, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  computed = buf[1];
  return buf[0] * (1.0 + 4.0 * u);
}

std::vector<double> Engine::q_of(const std::vector<double>& value) {
  OwnedVec x;
  make_vec(value, x);
  return q_values(x);
}

void Engine::make_vec(const std::vector<double>& value, OwnedVec& x) {
  MDP_PETSC(VecDuplicate(v_, x.out()));
  PetscScalar* a = nullptr;
  MDP_PETSC(VecGetArray(x, &a));
  std::copy(value.begin(), value.end(), a);
  MDP_PETSC(VecRestoreArray(x, &a));
}

std::vector<double> Engine::local_values(Vec x) {
  const PetscScalar* a = nullptr;
  MDP_PETSC(VecGetArrayRead(x, &a));
  std::vector<double> out(a, a + n_);
  MDP_PETSC(VecRestoreArrayRead(x, &a));
  return out;
}

void Engine::policy_backup(Vec in, Vec out) {
  MDP_PETSC(MatMult(ppi_, in, out));
  MDP_PETSC(VecAYPX(out, gamma(), rpi_));
}

void Engine::certify(Vec v, Vec w, double rho, const BackupExtremes& x, std::vector<double>& value,
                     std::vector<double>& lower, std::vector<double>& upper, double& bound) {
  const MacqueenShifts sh = macqueen_shifts(gamma(), rho, x);
  const PetscScalar* c = nullptr;
  (void)v;
  MDP_PETSC(VecGetArrayRead(w, &c));
  value.resize(static_cast<std::size_t>(n_));
  lower.resize(value.size());
  upper.resize(value.size());
  for (StateIndex i = 0; i < n_; ++i) {
    if (b_.state_rows[i] == b_.state_rows[i + 1]) {
      value[i] = lower[i] = upper[i] = 0.0;
      continue;
    }
    lower[i] = c[i] + sh.lower_shift;
    upper[i] = c[i] + sh.upper_shift;
    value[i] = c[i] + sh.value_shift;
  }
  MDP_PETSC(VecRestoreArrayRead(w, &c));
  bound = sh.half_width;
}

void Engine::initial_values(Vec v) {
  double worst_best = std::numeric_limits<double>::infinity();
  for (StateIndex i = 0; i < n_; ++i) {
    if (b_.state_rows[i] == b_.state_rows[i + 1]) continue;
    double best = -std::numeric_limits<double>::infinity();
    for (RowIndex k = b_.state_rows[i]; k < b_.state_rows[i + 1]; ++k) best = std::max(best, r_[k]);
    worst_best = std::min(worst_best, best);
  }
  worst_best = -global_max(-worst_best);
  double c = 0.0;
  if (std::isfinite(worst_best) && worst_best < 0.0) c = worst_best / (1.0 - gamma());
  PetscScalar* a = nullptr;
  MDP_PETSC(VecGetArray(v, &a));
  for (StateIndex i = 0; i < n_; ++i) a[i] = b_.state_rows[i] == b_.state_rows[i + 1] ? 0.0 : c;
  MDP_PETSC(VecRestoreArray(v, &a));
}

double Engine::optimal_rows(Vec v, double bound, std::vector<std::int64_t>& counts,
                            std::vector<RowIndex>& rows, std::vector<double>* q_out) {
  std::vector<double> local(static_cast<std::size_t>(n_));
  const PetscScalar* a = nullptr;
  MDP_PETSC(VecGetArrayRead(v, &a));
  std::copy(a, a + n_, local.begin());
  MDP_PETSC(VecRestoreArrayRead(v, &a));
  // optimal_action_tolerance grows with max |v|: the global one is the max of the local ones.
  const double tol = global_max(optimal_action_tolerance(local, bound));
  const std::vector<double> q = q_values(v);
  counts.assign(static_cast<std::size_t>(n_), 0);
  rows.clear();
  for (StateIndex i = 0; i < n_; ++i) {
    double top = -std::numeric_limits<double>::infinity();
    for (RowIndex k = b_.state_rows[i]; k < b_.state_rows[i + 1]; ++k) top = std::max(top, q[k]);
    for (RowIndex k = b_.state_rows[i]; k < b_.state_rows[i + 1]; ++k)
      if (q[k] >= top - tol) {
        rows.push_back(b_.first_row + k);
        ++counts[static_cast<std::size_t>(i)];
      }
  }
  if (q_out) *q_out = q;
  return tol;
}

}  // namespace mdp::distributed::detail
