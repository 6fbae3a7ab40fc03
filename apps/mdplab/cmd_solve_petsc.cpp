// `solve --backend petsc` and `evaluate --backend petsc`: the model is read or built on rank 0
// and scattered by blocks of states (mdp/distributed/block.hpp), solved by the distributed
// solvers, and the result gathered on rank 0, which prints it exactly as the serial `solve`
// does, plus what the distributed run did.

#ifdef MDPLAB_HAVE_PETSC

#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "backend.hpp"
#include "mdp/distributed/block.hpp"
#include "mdp/distributed/session.hpp"
#include "mdp/distributed/solver.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/lab/solution_report.hpp"
#include "mdp/model/error.hpp"

namespace mdplab {

namespace {

nlohmann::json report_json(const mdp::distributed::DistributedReport& r) {
  nlohmann::json j;
  j["ranks"] = r.ranks;
  j["first_state"] = r.first_state;
  j["nonzeros_per_rank"] = r.nonzeros;
  j["halo_per_rank"] = r.halo;
  j["block_bytes_per_rank"] = r.block_bytes;
  j["bellman_sweeps"] = r.bellman_sweeps;
  j["policy_sweeps"] = r.policy_sweeps;
  j["ksp_iterations"] = r.ksp_iterations;
  if (!r.ksp_type.empty()) {
    j["ksp_type"] = r.ksp_type;
    j["pc_type"] = r.pc_type;
  }
  j["seconds_in_bellman"] = r.seconds_in_bellman;
  j["seconds_in_ksp"] = r.seconds_in_ksp;
  return j;
}

std::string report_text(const mdp::distributed::DistributedReport& r) {
  mdp::NonzeroIndex lo = -1, hi = 0;
  for (auto z : r.nonzeros) {
    lo = lo < 0 ? z : std::min(lo, z);
    hi = std::max(hi, z);
  }
  std::int64_t halo = 0;
  for (auto h : r.halo) halo += h;
  std::string t = fmt::format(
      "backend petsc on {} rank{}: {} to {} nonzeros per rank, {} successor values exchanged per "
      "backup; {} Bellman backups",
      r.ranks, r.ranks == 1 ? "" : "s", lo, hi, halo, r.bellman_sweeps);
  if (r.policy_sweeps > 0) t += fmt::format(", {} partial-evaluation sweeps", r.policy_sweeps);
  if (!r.ksp_type.empty())
    t += fmt::format(", {} {} iterations ({} preconditioner)", r.ksp_iterations, r.ksp_type,
                     r.pc_type);
  return t + "\n";
}

void note_unused(const mdp::distributed::Session& session) {
  for (const auto& o : session.unused_options())
    std::cerr << "mdplab: note: PETSc option " << o
              << " was not used (-ksp_* and -pc_* options apply to --method pi and to evaluate)\n";
}

}  // namespace

void run_solve_petsc(const PetscSolveRequest& req) {
  check_backend("petsc");
  namespace dist = mdp::distributed;
  dist::Session session(petsc_options());
  const bool root = session.rank() == 0;
  std::optional<LoadedModel> lm;
  dist::collective([&] {
    if (root) lm.emplace(load_model(req.model));
  });
  if (root && req.format == Format::text) print_notes(*lm);
  const dist::StateBlock block = dist::scatter_model(root ? &lm->mdp : nullptr);
  dist::DistributedOptions opts;
  opts.method = mdp::parse_solve_method(req.method);
  opts.solve = req.options;
  opts.alpha = req.alpha;
  Progress progress("solving");
  if (root)
    opts.solve.observer = [&progress, &req](const mdp::IterationRecord& r) {
      progress.update(fmt::format("{} (petsc): iteration {}  span {:.3g}  bound {:.3g}", req.method,
                                  r.iteration, r.span, r.bound));
      return !interrupted();
    };
  dist::DistributedSolution ds = dist::solve(block, opts);
  progress.clear();
  if (root) {
    const mdp::Solution& sol = ds.solution;
    if (req.format == Format::json) {
      nlohmann::json j = solution_json(*lm, sol, req.trace, ds.optimal_tolerance);
      j["backend"] = "petsc";
      j["distributed"] = report_json(ds.report);
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << solution_text(*lm, sol, req.trace, ds.optimal_tolerance);
      std::cout << report_text(ds.report);
      if (req.render) render_solution(std::cout, *lm, sol, detect_render_style());
    }
    note_unused(session);
  }
  if (ds.solution.partial) exit_code() = kExitInterrupted;
}

bool run_evaluate_petsc(const PetscEvaluateRequest& req, std::optional<LoadedModel>& lm,
                        PolicyInput& in, mdp::Evaluation& ev, nlohmann::json& extra) {
  check_backend("petsc");
  namespace dist = mdp::distributed;
  dist::Session session(petsc_options());
  const bool root = session.rank() == 0;
  dist::collective([&] {
    if (!root) return;
    lm.emplace(load_model(req.model));
    in = load_policy(lm->mdp, req.policy);
    if (in.stochastic)
      throw mdp::InvalidArgument(
          "the petsc backend evaluates deterministic policies; this one is stochastic "
          "(--backend serial evaluates it)");
  });
  const dist::StateBlock block = dist::scatter_model(root ? &lm->mdp : nullptr);
  const std::vector<mdp::RowIndex> rows =
      dist::scatter_policy(block, root ? &in.deterministic : nullptr);
  const dist::DistributedEvaluation de =
      dist::evaluate(block, rows, req.tolerance, req.max_iterations);
  if (!root) return false;
  ev.value = de.value;
  ev.method = mdp::EvaluationMethod::iterative;
  ev.error_bound = de.error_bound;
  ev.iterations = de.iterations;
  ev.seconds = de.seconds;
  ev.residual = de.residual;
  ev.inverse_norm = 1.0 / (1.0 - lm->mdp.discount());
  extra = report_json(de.report);
  note_unused(session);
  return true;
}

}  // namespace mdplab

#endif  // MDPLAB_HAVE_PETSC
