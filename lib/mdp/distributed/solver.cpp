#include "mdp/distributed/solver.hpp"

#include <mpi.h>
#include <petscksp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "mdp/distributed/engine.hpp"
#include "mdp/distributed/gather.hpp"
#include "mdp/distributed/petsc_check.hpp"
#include "mdp/distributed/session.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/bounds.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::distributed {

namespace {

using detail::Engine;
using detail::gather_one;
using detail::global_extremes;
using detail::global_max;
using detail::global_sum;
using detail::OwnedKsp;
using detail::OwnedVec;

std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// The peak resident set of this process (VmHWM of /proc/self/status), 0 if unavailable.
std::int64_t peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;
  return 0;
}

void fill_report(DistributedReport& rep, const StateBlock& b, const Engine& e) {
  MPI_Comm_size(PETSC_COMM_WORLD, &rep.ranks);
  rep.first_state = gather_partition(b);
  rep.nonzeros = gather_one<std::int64_t>(b.num_local_nonzeros(), MPI_INT64_T);
  rep.halo = gather_one<std::int64_t>(e.halo(), MPI_INT64_T);
  rep.block_bytes = gather_one<std::int64_t>(static_cast<std::int64_t>(b.bytes()), MPI_INT64_T);
  rep.peak_rss_bytes = gather_one<std::int64_t>(peak_rss_bytes(), MPI_INT64_T);
}

// A Krylov solver for (I − γP_π) v = r_π with the defaults of this backend — BiCGSTAB with
// Jacobi preconditioning — then whatever -ksp_* / -pc_* options the user gave.
void make_ksp(OwnedKsp& ksp) {
  MDP_PETSC(KSPCreate(PETSC_COMM_WORLD, ksp.out()));
  MDP_PETSC(KSPSetType(ksp, KSPBCGS));
  PC pc = nullptr;
  MDP_PETSC(KSPGetPC(ksp, &pc));
  MDP_PETSC(PCSetType(pc, PCJACOBI));
  MDP_PETSC(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE));
  MDP_PETSC(KSPSetFromOptions(ksp));
}

// One Krylov solve; returns its iterations. A breakdown into NaN is an error; any other
// failure to converge is left to the outer certificate, which does not depend on it.
std::int64_t ksp_solve(KSP ksp, Mat a, Vec b, Vec x, double atol, std::int64_t max_it,
                       double& seconds) {
  Stopwatch clock;
  MDP_PETSC(KSPSetOperators(ksp, a, a));
  MDP_PETSC(KSPSetTolerances(ksp, 1e-14, atol, PETSC_DEFAULT,
                             static_cast<PetscInt>(std::min<std::int64_t>(max_it, 1 << 30))));
  MDP_PETSC(KSPSolve(ksp, b, x));
  KSPConvergedReason reason;
  MDP_PETSC(KSPGetConvergedReason(ksp, &reason));
  if (reason == KSP_DIVERGED_NANORINF)
    throw SolverError("the Krylov solver broke down (values are no longer finite)");
  PetscInt its = 0;
  MDP_PETSC(KSPGetIterationNumber(ksp, &its));
  seconds += clock.seconds();
  return its;
}

void ksp_names(KSP ksp, DistributedReport& rep) {
  KSPType kt = nullptr;
  PCType pt = nullptr;
  PC pc = nullptr;
  MDP_PETSC(KSPGetType(ksp, &kt));
  MDP_PETSC(KSPGetPC(ksp, &pc));
  MDP_PETSC(PCGetType(pc, &pt));
  rep.ksp_type = kt ? kt : "";
  rep.pc_type = pt ? pt : "";
}

void require_discounted(double gamma, const char* what) {
  if (!(gamma < 1.0))
    throw SolverError(std::string("the petsc backend ") + what +
                      " needs a discount below 1; this model has discount 1: solve it with the "
                      "serial stochastic-shortest-path solver (--backend serial)");
}

}  // namespace

DistributedSolution solve(const StateBlock& block, const DistributedOptions& options) {
  const SolveMethod method = options.method;
  if (method != SolveMethod::value_iteration && method != SolveMethod::modified_policy_iteration &&
      method != SolveMethod::policy_iteration)
    throw InvalidArgument("the petsc backend runs vi, mpi and pi; '" + to_string(method) +
                          "' is serial only (--backend serial)");
  require_discounted(block.discount, "solver");
  const SolveOptions& so = options.solve;
  if (!(so.epsilon > 0.0)) throw InvalidArgument("epsilon must be positive");
  if (so.mpi_sweeps < 0)
    throw InvalidArgument("the number of partial-evaluation sweeps must be non-negative");

  Stopwatch clock;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  std::unique_ptr<Engine> engine;
  collective([&] { engine = std::make_unique<Engine>(block); });
  Engine& e = *engine;
  DistributedSolution out;
  Solution& sol = out.solution;
  sol.method = method;
  DistributedReport& rep = out.report;
  const double gamma = e.gamma();
  const double c = gamma / (1.0 - gamma);
  Vec v = e.v(), w = e.w(), u = e.u();
  OwnedKsp ksp;
  if (method == SolveMethod::value_iteration) {
    MDP_PETSC(VecSet(v, 0.0));
  } else {
    e.initial_values(v);
  }
  if (method == SolveMethod::policy_iteration) {
    make_ksp(ksp);
    ksp_names(ksp, rep);
  }
  const double vi_threshold = so.epsilon * (1.0 - gamma) / gamma;
  std::vector<double> value, lower, upper;
  for (std::int64_t n = 1;; ++n) {
    const std::int64_t changes = global_sum(e.bellman(v, w));
    ++rep.bellman_sweeps;
    bool stop = false;
    const BackupExtremes x0 = e.local_extremes(v, w);
    IterationRecord rec;
    rec.iteration = n;
    rec.policy_changes = changes;
    // The observer runs on rank 0; its verdict reaches every rank with the extremes.
    BackupExtremes x = global_extremes(x0, stop);
    rec.span = x.hi - x.lo;
    rec.max_change = std::max(std::abs(x.lo), std::abs(x.hi));
    rec.bound = c * rec.span / 2.0;
    rec.seconds = clock.seconds();
    if (rank == 0 && so.observer && !so.observer(rec)) stop = true;
    {
      double flag = stop ? 1.0 : 0.0;
      flag = global_max(flag);
      stop = flag > 0.0;
    }
    if (!std::isfinite(rec.span))
      throw SolverError(to_string(method) + " diverged at iteration " + std::to_string(n) +
                        " (values are no longer finite)");
    const bool done = method == SolveMethod::value_iteration ? rec.span < vi_threshold
                                                             : c * rec.span < so.epsilon;
    if (done || stop || n >= so.max_iterations) {
      // As the serial solvers: the backup w = T v certifies; the rounding allowance is that of
      // backing up a vector as large as w.
      double bound = 0.0;
      e.certify(v, w, e.rounding(w), x, value, lower, upper, bound);
      rec.bound = bound;
      if (so.record_trace) sol.trace.push_back(rec);
      sol.error_bound = bound;
      if (done && bound > so.epsilon)
        throw SolverError("epsilon " + short_number(so.epsilon) +
                          " is below what double precision can certify for this model (about " +
                          short_number(bound) + "); use a larger epsilon");
      if (!done && !stop)
        throw SolverError(to_string(method) + " reached the iteration cap (" + std::to_string(n) +
                              " iterations) with error bound " + short_number(bound) +
                              ", above epsilon " + short_number(so.epsilon) +
                              "; raise max_iterations or epsilon",
                          {OptionField::max_iterations, OptionField::epsilon});
      sol.iterations = n;
      sol.partial = stop && !done;
      break;
    }
    if (so.record_trace) sol.trace.push_back(rec);
    if (method == SolveMethod::value_iteration) {
      std::swap(v, w);
    } else if (method == SolveMethod::modified_policy_iteration) {
      if (changes > 0 || n == 1) collective([&] { e.build_policy(e.greedy(), false); });
      // Partial evaluation v_{n+1} = T_π^m w, rotating the three vectors v, w, u.
      Vec a = w, b = u;
      for (int k = 0; k < so.mpi_sweeps; ++k) {
        e.policy_backup(a, b);
        std::swap(a, b);
        ++rep.policy_sweeps;
      }
      Vec old_v = v;
      v = a;
      w = old_v;
      u = b;
    } else {
      if (changes > 0 || n == 1) collective([&] { e.build_policy(e.greedy(), true); });
      // Solve (I − γP_π) v = r_π from w = T_π v, to a residual below α ‖Tv − v‖∞.
      MDP_PETSC(VecCopy(w, v));
      rep.ksp_iterations += ksp_solve(ksp, e.system(), e.rpi(), v, options.alpha * rec.max_change,
                                      100000, rep.seconds_in_ksp);
    }
  }
  out.optimal_tolerance = 0.0;
  std::vector<std::int64_t> counts;
  std::vector<RowIndex> rows;
  std::vector<double> q;
  // The optimal-action sets and Q come from the returned values, as in the serial reports.
  OwnedVec mid;
  e.make_vec(value, mid);
  out.optimal_tolerance =
      e.optimal_rows(mid, sol.error_bound, counts, rows, so.compute_q ? &q : nullptr);
  rep.seconds_in_bellman = e.seconds_in_bellman;
  fill_report(rep, block, e);
  // Gather on rank 0.
  sol.value = detail::gather_to_root(value, MPI_DOUBLE);
  sol.lower = detail::gather_to_root(lower, MPI_DOUBLE);
  sol.upper = detail::gather_to_root(upper, MPI_DOUBLE);
  const std::vector<RowIndex> policy = detail::gather_to_root(e.greedy(), MPI_INT64_T);
  std::vector<ActionIndex> local_actions, local_optimal_actions;
  for (const RowIndex k : e.greedy())
    local_actions.push_back(k == kNoRow ? -1 : block.row_action[k - block.first_row]);
  for (const RowIndex k : rows)
    local_optimal_actions.push_back(block.row_action[k - block.first_row]);
  out.policy_actions = detail::gather_to_root(local_actions, MPI_INT32_T);
  const std::vector<ActionIndex> all_optimal_actions =
      detail::gather_to_root(local_optimal_actions, MPI_INT32_T);
  {
    // State names as one character array with lengths.
    std::vector<char> chars;
    std::vector<std::int64_t> lengths;
    for (const auto& n : block.state_names) {
      chars.insert(chars.end(), n.begin(), n.end());
      lengths.push_back(static_cast<std::int64_t>(n.size()));
    }
    const auto all_chars = detail::gather_to_root(chars, MPI_CHAR);
    const auto all_lengths = detail::gather_to_root(lengths, MPI_INT64_T);
    std::size_t at = 0;
    for (const auto n : all_lengths) {
      out.state_names.emplace_back(all_chars.data() + at, static_cast<std::size_t>(n));
      at += static_cast<std::size_t>(n);
    }
  }
  const std::vector<std::int64_t> all_counts = detail::gather_to_root(counts, MPI_INT64_T);
  const std::vector<RowIndex> all_rows = detail::gather_to_root(rows, MPI_INT64_T);
  if (so.compute_q) {
    // Q is per row: its rows' actions and each state's number of rows label it on rank 0.
    sol.q = detail::gather_to_root(q, MPI_DOUBLE);
    out.row_actions = detail::gather_to_root(block.row_action, MPI_INT32_T);
    std::vector<std::int64_t> local_rows;
    for (StateIndex i = 0; i < block.num_local_states(); ++i)
      local_rows.push_back(block.state_rows[i + 1] - block.state_rows[i]);
    out.rows_per_state = detail::gather_to_root(local_rows, MPI_INT64_T);
  }
  if (rank == 0) {
    sol.policy = Policy(policy.begin(), policy.end());
    out.optimal.resize(all_counts.size());
    out.optimal_actions.resize(all_counts.size());
    std::size_t at = 0;
    for (std::size_t s = 0; s < all_counts.size(); ++s)
      for (std::int64_t i = 0; i < all_counts[s]; ++i) {
        out.optimal_actions[s].push_back(all_optimal_actions[at]);
        out.optimal[s].push_back(all_rows[at++]);
      }
  }
  sol.seconds = clock.seconds();
  return out;
}

DistributedEvaluation evaluate(const StateBlock& block, const std::vector<RowIndex>& policy_rows,
                               double tolerance, std::int64_t max_iterations, bool compute_q) {
  require_discounted(block.discount, "evaluation");
  if (!(tolerance > 0.0)) throw InvalidArgument("the tolerance must be positive");
  // Validated inside `collective`: a bad row on one rank is an error on every rank, not a
  // hang of the others in the engine's collective construction.
  collective([&] {
    if (policy_rows.size() != static_cast<std::size_t>(block.num_local_states()))
      throw InvalidArgument("the policy has the wrong number of states for this block");
    for (StateIndex i = 0; i < block.num_local_states(); ++i) {
      const RowIndex k = policy_rows[static_cast<std::size_t>(i)];
      const RowIndex lo = block.first_row + block.state_rows[i],
                     hi = block.first_row + block.state_rows[i + 1];
      if (lo == hi ? k != kNoRow : (k < lo || k >= hi))
        throw InvalidArgument("the policy's row for state " +
                              std::to_string(block.first_state + i) + " is not one of its rows");
    }
  });
  Stopwatch clock;
  std::unique_ptr<Engine> engine;
  collective([&] {
    engine = std::make_unique<Engine>(block);
    engine->build_policy(policy_rows, true);
  });
  Engine& e = *engine;
  DistributedEvaluation out;
  OwnedKsp ksp;
  make_ksp(ksp);
  ksp_names(ksp, out.report);
  Vec v = e.v(), w = e.w();
  MDP_PETSC(VecSet(v, 0.0));
  const double gamma = e.gamma();
  // Start from the accuracy the bound needs in exact arithmetic, (1−γ)·tolerance, and tighten
  // tenfold while rounding or a loose Krylov stop leaves the bound above the tolerance.
  double atol = tolerance * (1.0 - gamma) / 4.0;
  std::vector<double> value, lower, upper;
  double bound = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 6; ++attempt) {
    out.iterations +=
        ksp_solve(ksp, e.system(), e.rpi(), v, atol, max_iterations, out.report.seconds_in_ksp);
    e.policy_backup(v, w);
    bool stop = false;
    const BackupExtremes x = global_extremes(e.local_extremes(v, w), stop);
    out.residual = std::max(std::abs(x.lo), std::abs(x.hi));
    e.certify(v, w, e.rounding(w), x, value, lower, upper, bound);
    if (bound <= tolerance) break;
    atol /= 10.0;
  }
  if (!(bound <= tolerance))
    throw SolverError("the petsc evaluation reached error bound " + short_number(bound) +
                          ", above the tolerance " + short_number(tolerance) +
                          "; raise the tolerance or max_iterations",
                      {OptionField::max_iterations});
  out.error_bound = bound;
  out.inverse_norm = 1.0 / (1.0 - gamma);
  out.report.ksp_iterations = out.iterations;
  fill_report(out.report, block, e);
  if (compute_q) out.q = detail::gather_to_root(e.q_of(value), MPI_DOUBLE);
  out.value = detail::gather_to_root(value, MPI_DOUBLE);
  out.seconds = clock.seconds();
  return out;
}

DistributedEvaluation evaluate_stochastic(const StateBlock& block,
                                          const std::vector<double>& row_probabilities,
                                          double tolerance, std::int64_t max_iterations,
                                          bool compute_q) {
  require_discounted(block.discount, "evaluation");
  if (!(tolerance > 0.0)) throw InvalidArgument("the tolerance must be positive");
  if (max_iterations < 1) throw InvalidArgument("max_iterations must be positive");
  Stopwatch clock;
  std::unique_ptr<Engine> engine;
  collective([&] {
    // Validated on every rank inside `collective`, so that a bad entry on one rank cannot leave
    // the others waiting; the rules and tolerance of the serial validate_policy.
    if (row_probabilities.size() != static_cast<std::size_t>(block.num_local_rows()))
      throw InvalidArgument("the stochastic policy has " +
                            std::to_string(row_probabilities.size()) + " entries for " +
                            std::to_string(block.num_local_rows()) + " rows of this block");
    for (StateIndex i = 0; i < block.num_local_states(); ++i) {
      const StateIndex s = block.first_state + i;
      if (block.state_rows[i] == block.state_rows[i + 1]) continue;
      double sum = 0.0;
      for (RowIndex k = block.state_rows[i]; k < block.state_rows[i + 1]; ++k) {
        const double p = row_probabilities[static_cast<std::size_t>(k)];
        if (!(p >= 0.0) || !std::isfinite(p))
          throw InvalidArgument("the policy's probability of action '" +
                                block.action_names[static_cast<std::size_t>(block.row_action[k])] +
                                "' in state '" + block.state_names[static_cast<std::size_t>(i)] +
                                "' is not a probability");
        sum += p;
      }
      if (std::abs(sum - 1.0) > 1e-9)
        throw InvalidArgument("the policy's probabilities in state '" +
                              block.state_names[static_cast<std::size_t>(i)] + "' (state " +
                              std::to_string(s) + ") sum to " + std::to_string(sum) + ", not 1");
    }
  });
  // Apart from the validation: the engine's construction is itself collective, so a rank must
  // not enter it while another is leaving with a bad entry.
  collective([&] {
    engine = std::make_unique<Engine>(block);
    engine->build_mixture(row_probabilities);
  });
  Engine& e = *engine;
  DistributedEvaluation out;
  OwnedKsp ksp;
  make_ksp(ksp);
  ksp_names(ksp, out.report);
  Vec v = e.v();
  MDP_PETSC(VecSet(v, 0.0));
  const double gamma = e.gamma();
  // The serial certificate (policy_evaluation.cpp, iterative method): v_π − v = (I − γP_π)⁻¹ρ
  // for the exact residual ρ = r_π − (I − γP_π)v, and (I − γP_π)⁻¹ = Σ (γP_π)^k is
  // non-negative with row sums 1/(1−γ), so ‖v_π − v‖∞ ≤ ‖ρ‖∞/(1−γ). `residual_bound_mixed`
  // bounds ‖ρ‖∞ in exact arithmetic (computed residual plus its rounding), so the product
  // certifies v itself whatever the Krylov solver did — it only decides how many iterations
  // are spent. The factor (1 + 10⁻¹⁵) covers the rounding of 1/(1−γ), as in the serial code.
  const double inverse_norm = 1.0 / (1.0 - gamma) * (1.0 + 1e-15);
  const double target = tolerance / inverse_norm;
  double computed = 0.0;
  double bound = e.residual_bound_mixed(v, row_probabilities, computed);
  bool floor_reached = false;
  // Each pass solves from the current v (a nonzero initial guess) to a residual norm below a
  // quarter of what the target leaves after the rounding allowance, then recomputes the true
  // certified residual; a pass whose Krylov stop was too loose (the preconditioned 2-norm is
  // what KSP measures, or its recurrence drifted) is followed by one ten times tighter.
  double atol_scale = 0.25;
  for (int attempt = 0; attempt < 8 && bound > target; ++attempt) {
    // As the serial solve_iterative: stop when rounding alone keeps the bound above the
    // target — once the computed residual is no larger than the rounding allowance, so that a
    // Krylov pass cut short (by the iteration cap, a breakdown) is not taken for the floor.
    const double allowance = bound - computed;
    if (allowance > 0.5 * target && computed <= allowance) {
      floor_reached = true;
      break;
    }
    if (out.iterations >= max_iterations) break;
    // Ask for a residual that leaves room for the allowance, or (when the allowance is above
    // the target) for one below the allowance: then the next check finds the floor.
    const double atol = atol_scale * std::max(target - allowance, allowance);
    out.iterations += std::max<std::int64_t>(
        ksp_solve(ksp, e.system(), e.rpi(), v, atol, max_iterations - out.iterations,
                  out.report.seconds_in_ksp),
        1);
    const double nb = e.residual_bound_mixed(v, row_probabilities, computed);
    if (!(nb < 0.5 * bound)) atol_scale /= 10.0;
    bound = nb;
  }
  if (!std::isfinite(bound))
    throw SolverError("the petsc evaluation failed: the values are not finite");
  if (bound > target && (!floor_reached || out.iterations >= max_iterations))
    throw SolverError("the petsc evaluation reached error bound " +
                          short_number(bound * inverse_norm) + ", above the tolerance " +
                          short_number(tolerance) + "; raise the tolerance or max_iterations",
                      {OptionField::max_iterations});
  out.residual = bound;
  out.inverse_norm = inverse_norm;
  out.error_bound = bound * inverse_norm;
  out.report.ksp_iterations = out.iterations;
  fill_report(out.report, block, e);
  const std::vector<double> value = e.local_values(v);
  if (compute_q) out.q = detail::gather_to_root(e.q_of(value), MPI_DOUBLE);
  out.value = detail::gather_to_root(value, MPI_DOUBLE);
  out.seconds = clock.seconds();
  return out;
}

}  // namespace mdp::distributed
