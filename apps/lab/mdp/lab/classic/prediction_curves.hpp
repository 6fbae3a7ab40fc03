#pragma once
/// @file
/// Learning curves of prediction learners on the random walks (Example 6.2, Figures 7.2 and
/// 12.3–12.8): the RMS error of V after every episode of every run, and parameter studies
/// over α of the average error over the first episodes.

#include <span>
#include <string>
#include <vector>

#include "mdp/env/environment.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/lab/classic/report.hpp"
#include "mdp/learn/learner.hpp"

namespace mdp::classic {

/// The root-mean-square error of `v` against `truth` over the states where `counted` is true
/// (the book's "RMS error, averaged over states"). A non-finite `v` (a diverged learner) gives
/// +∞.
double rms_error(std::span<const double> v, std::span<const double> truth,
                 const std::vector<char>& counted);

/// Per-run error curves: `rms[i][e]` is run i's RMS error after e episodes (e = 0 is the
/// initial estimate).
struct ErrorCurves {
  std::vector<std::vector<double>> rms;  ///< [run][episode]
  bool complete = false;                 ///< every run finished (not stopped early)
  int threads = 1;                       ///< worker threads used
};

/// Trains `options.runs` independent learners made from `config` on clones of `env` for
/// `options.episodes` episodes each and records their error curves against `truth`
/// (non-terminal states only). `options.on_episode` is overridden.
ErrorCurves prediction_error_curves(const Environment& env, const LearnerConfig& config,
                                    std::span<const double> truth, ExperimentOptions options);

/// The mean over runs of the error curves, and its standard error, per episode.
struct MeanCurve {
  std::vector<double> mean;            ///< per episode
  std::vector<double> standard_error;  ///< per episode
};

/// The mean curve of `curves` over its runs.
MeanCurve mean_curve(const ErrorCurves& curves);

/// The per-run values `rms[i][e]` of one episode.
std::vector<double> at_episode(const ErrorCurves& curves, std::size_t episode);

/// One method of a parameter study (an n of n-step TD, a λ of an eligibility-trace method).
struct StudyMethod {
  std::string label;     ///< legend ("n = 4", "λ = 0.9")
  LearnerConfig config;  ///< the learner; its α is replaced by each α of the study
};

/// One method's results over the α grid: for each α the per-run average, over episodes
/// 1 … `episodes`, of the RMS error at the end of the episode (the measure of Figures 7.2 and
/// 12.3: "average RMS error over 19 states and first 10 episodes").
struct StudyCurve {
  std::string label;                      ///< the method's label
  std::vector<double> alphas;             ///< the α values run
  std::vector<std::vector<double>> runs;  ///< [α][run] the per-run average error
  std::vector<Summary> error;             ///< [α] mean and spread over runs
};

/// Runs every method at every α of `alphas` (all in (0, 1]) for `runs` runs of `episodes`
/// episodes, run i of every point drawing from Rng(seed, i). Stops early, returning the
/// methods completed so far, when `progress` reports a stop (stage `first_stage` + j is the
/// j-th point run).
std::vector<StudyCurve> alpha_study(const Environment& env, const std::vector<StudyMethod>& methods,
                                    const std::vector<double>& alphas,
                                    std::span<const double> truth, int runs, int episodes,
                                    const RunOptions& options, StageProgress& progress,
                                    std::size_t first_stage, int* threads_used = nullptr);

/// The lowest mean error of a curve and where: (index of α, value).
std::pair<std::size_t, double> best_alpha(const StudyCurve& curve);

}  // namespace mdp::classic
