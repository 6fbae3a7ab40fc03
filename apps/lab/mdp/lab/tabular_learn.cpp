#include "mdp/lab/tabular_learn.hpp"

#include <omp.h>

#include <fmt/format.h>

#include <algorithm>
#include <future>

#include "mdp/experiment/run_pool.hpp"
#include "mdp/model/error.hpp"

namespace mdp::lab {

LearnReport TabularLearnRun::report() const {
  LearnReport r;
  r.lm = &lm;
  r.m = &mdp();
  r.info = info;
  r.config = &config;
  r.env = &*env;
  r.result = &result;
  r.ref = ref ? &*ref : nullptr;
  r.summary = summary ? &*summary : nullptr;
  r.notes = notes;
  r.policy_name = policy_name;
  r.step_mode = training.step_mode;
  r.budget = training.budget;
  r.seed = seed;
  r.optimistic = is_optimistic(mdp(), config.gamma ? *config.gamma : mdp().discount(),
                               training.limit, config.initial_value.value);
  r.render = render;
  return r;
}

std::unique_ptr<TabularLearnRun> run_tabular_learn(LoadedModel model,
                                                   const TabularLearnRequest& q) {
  if (!q.info) throw mdp::InvalidArgument("run_tabular_learn: no algorithm given");
  const mdp::AlgorithmInfo& info = *q.info;
  auto run = std::make_unique<TabularLearnRun>(std::move(model));
  TabularLearnRun& r = *run;
  r.info = &info;
  r.render = q.render;
  r.seed = q.seed;
  r.regammaed = regamma(r.lm.mdp, q.gamma);
  const mdp::Mdp& m = r.mdp();
  r.training = resolve_training(r.lm.source, m, q.training, {&info});

  auto sampler = std::make_shared<const mdp::MdpSampler>(m);
  r.env.emplace(sampler, r.training.limit);
  if (r.lm.afterstates) r.game.emplace(sampler, r.lm.afterstates, r.training.limit);
  const mdp::Environment& prototype =
      r.game ? static_cast<const mdp::Environment&>(*r.game) : *r.env;
  if (!sampler->start_note().empty()) r.notes.push_back(sampler->start_note());
  if (r.training.limit_default)
    r.notes.push_back(fmt::format(
        "episodes are cut (truncated) after {} steps (--max-episode-steps)", r.training.limit));

  r.config = make_config(info, m, q.params, r.training.step_mode && r.training.continuing);

  // The exact reference (and, for prediction, the policy to evaluate).
  std::optional<mdp::ExactReference> control_ref;
  auto need_control_ref = [&]() -> const mdp::ExactReference& {
    if (!control_ref) control_ref = mdp::control_reference(m, sampler->start_distribution());
    return *control_ref;
  };
  r.policy_name = q.policy;
  if (info.kind == mdp::LearnerKind::prediction) {
    EvaluatedPolicy ep = resolve_policy(m, q.policy, need_control_ref);
    r.config.policy = std::move(ep.pi);
    r.policy_name = std::move(ep.name);
  }
  std::string no_reference_note;
  auto compute_reference = [&] {
    try {
      if (info.kind == mdp::LearnerKind::control)
        r.ref = need_control_ref();
      else
        r.ref = mdp::prediction_reference(m, r.config.policy, sampler->start_distribution());
    } catch (const mdp::SolverError& e) {
      no_reference_note = std::string("no exact reference: ") + e.what();
    }
  };
  // With two or more threads the exact reference is solved beside the runs rather than before
  // them: it reads only the model, the runs only the sampler, and nothing of it reaches them,
  // so the output is the same; on one thread it stays before the runs (one thread means one).
  // On random 10^5 the reference is about a sixth of `mdplab learn --runs 8`'s CPU time. The
  // reference's thread gets the OpenMP threads the runs leave free, at least one (OpenMP's
  // thread count is per thread: the CLI's --threads sets it on the main thread only, and a new
  // thread would otherwise start a team of the process default beside the runs, more threads
  // than cores).
  std::future<void> reference_done;
  if (!q.no_reference) {
    const int runners = mdp::pool_threads(static_cast<std::size_t>(q.runs), q.threads);
    if (runners >= 2) {
      const int omp_threads = std::max(1, omp_get_max_threads() - runners);
      reference_done = std::async(std::launch::async, [omp_threads, &compute_reference] {
        omp_set_num_threads(omp_threads);
        compute_reference();
      });
    } else {
      compute_reference();
    }
  }

  mdp::ExperimentOptions o;
  o.runs = q.runs;
  o.seed = q.seed;
  o.threads = q.threads;
  o.interleave = q.interleave;
  (r.training.step_mode ? o.steps : o.episodes) = r.training.budget;
  if (q.on_progress)
    o.on_progress = [&q, steps = r.training.step_mode](std::int64_t done, std::int64_t total) {
      return q.on_progress(done, total, steps);
    };
  r.result = mdp::run_experiment(prototype, r.config, o);
  if (reference_done.valid()) reference_done.get();
  if (!no_reference_note.empty()) r.notes.push_back(no_reference_note);
  if (r.ref) r.summary = mdp::summarize_runs(m, *r.ref, r.result);
  return run;
}

}  // namespace mdp::lab
