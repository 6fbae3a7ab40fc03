#include "mdp/lab/classic/prediction_curves.hpp"

#include <cmath>
#include <limits>

namespace mdp::classic {

double rms_error(std::span<const double> v, std::span<const double> truth,
                 const std::vector<char>& counted) {
  double ss = 0.0;
  int n = 0;
  for (std::size_t s = 0; s < v.size(); ++s)
    if (counted[s]) {
      const double d = v[s] - truth[s];
      ss += d * d;
      ++n;
    }
  const double r = n > 0 ? std::sqrt(ss / n) : 0.0;
  return std::isfinite(r) ? r : std::numeric_limits<double>::infinity();
}

ErrorCurves prediction_error_curves(const Environment& env, const LearnerConfig& config,
                                    std::span<const double> truth, ExperimentOptions options) {
  std::vector<char> counted(static_cast<std::size_t>(env.num_states()));
  for (StateIndex s = 0; s < env.num_states(); ++s) counted[s] = !env.is_terminal(s);
  ErrorCurves out;
  out.rms.resize(static_cast<std::size_t>(options.runs));
  auto record = [&](std::size_t run, const Learner& learner) {
    out.rms[run].push_back(rms_error(learner.state_values(), truth, counted));
  };
  options.on_learner = [&](std::size_t run, Learner& learner) { record(run, learner); };
  options.on_episode = [&](std::size_t run, const EpisodeStats&, const Learner& learner) {
    record(run, learner);
  };
  const ExperimentResult r = run_experiment(env, config, options);
  out.complete = !r.partial;
  out.threads = r.threads;
  return out;
}

MeanCurve mean_curve(const ErrorCurves& curves) {
  MeanCurve m;
  std::size_t len = std::numeric_limits<std::size_t>::max();
  for (const auto& run : curves.rms) len = std::min(len, run.size());
  if (curves.rms.empty()) len = 0;
  for (std::size_t e = 0; e < len; ++e) {
    const Summary est = summarize(at_episode(curves, e));
    m.mean.push_back(est.mean);
    m.standard_error.push_back(est.standard_error());
  }
  return m;
}

std::vector<double> at_episode(const ErrorCurves& curves, std::size_t episode) {
  std::vector<double> v;
  v.reserve(curves.rms.size());
  for (const auto& run : curves.rms) v.push_back(run[episode]);
  return v;
}

std::vector<StudyCurve> alpha_study(const Environment& env, const std::vector<StudyMethod>& methods,
                                    const std::vector<double>& alphas,
                                    std::span<const double> truth, int runs, int episodes,
                                    const RunOptions& options, StageProgress& progress,
                                    std::size_t first_stage, int* threads_used) {
  std::vector<StudyCurve> out;
  std::size_t stage = first_stage;
  for (const StudyMethod& method : methods) {
    StudyCurve curve;
    curve.label = method.label;
    for (double alpha : alphas) {
      LearnerConfig config = method.config;
      config.alpha = StepSize::constant(alpha);
      ExperimentOptions o;
      o.runs = runs;
      o.seed = options.seed;
      o.threads = options.threads;
      o.episodes = episodes;
      if (!progress.begin(stage)) return out;
      o.on_progress = progress.callback(stage++);
      const ErrorCurves c = prediction_error_curves(env, config, truth, o);
      if (!c.complete || progress.stopped()) return out;
      if (threads_used) *threads_used = c.threads;
      // The measure: the error at the end of episodes 1 … episodes, averaged (per run).
      std::vector<double> per_run;
      for (const auto& run : c.rms) {
        double sum = 0.0;
        for (int e = 1; e <= episodes; ++e) sum += run[static_cast<std::size_t>(e)];
        per_run.push_back(sum / episodes);
      }
      curve.alphas.push_back(alpha);
      curve.error.push_back(summarize(per_run));
      curve.runs.push_back(std::move(per_run));
    }
    out.push_back(std::move(curve));
  }
  return out;
}

std::pair<std::size_t, double> best_alpha(const StudyCurve& curve) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < curve.error.size(); ++i)
    if (curve.error[i].mean < curve.error[best].mean) best = i;
  return {best,
          curve.error.empty() ? std::numeric_limits<double>::quiet_NaN() : curve.error[best].mean};
}

}  // namespace mdp::classic
