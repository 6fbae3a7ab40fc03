#pragma once
/// @file
/// Many independent, seeded runs of a vector (approximate) learner on a continuous task, in
/// parallel, with periodic greedy evaluations: the machinery behind `mdplab learn --problem
/// cartpole --algo …` and the approximation experiments.
///
/// **Seed model** (as `run_experiment`): run i makes its learner and trains with draws from
/// `Rng(seed, i)` only, on its own clone of the task; its greedy evaluations draw from a
/// second stream, `Rng(seed, evaluation_stream(i))`, so that evaluating more or less often
/// does not change the training. Records are stored by run index and aggregated in run order:
/// results are identical for any thread count.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "mdp/env/vector_environment.hpp"
#include "mdp/learn/vector_learner.hpp"

namespace mdp {

/// What one episode of a vector learner produced.
struct VectorEpisodeStats {
  double total_reward = 0.0;  ///< undiscounted return
  std::int64_t length = 0;    ///< steps
  bool terminated = false;    ///< ended in a terminal state
  bool truncated = false;     ///< cut by the task's step limit or the caller's budget
};

/// Runs one episode of `learner` on `env`: reset, then act → step → observe until the task
/// terminates or truncates, or `max_steps` (> 0) steps were taken (then the episode is cut,
/// counted as truncated); then `end_episode`.
VectorEpisodeStats run_vector_episode(VectorLearner& learner, VectorEnvironment& env, Rng& rng,
                                      std::int64_t max_steps = 0);

/// The greedy policy's performance over some evaluation episodes.
struct GreedyEvaluation {
  std::int64_t episode = 0;      ///< training episodes completed when it was taken
  std::int64_t steps = 0;        ///< training steps taken by then
  int episodes = 0;              ///< evaluation episodes
  double mean_return = 0.0;      ///< mean undiscounted return
  double ci95 = 0.0;             ///< half-width of its 95% Student-t interval
  double mean_length = 0.0;      ///< mean episode length
  double terminated_rate = 0.0;  ///< fraction of episodes that ended by termination
  /// Fraction of successful episodes, by the task's `termination_meaning()`: those that
  /// terminated (`goal`), those that lasted until the step limit or the caller's `max_steps`
  /// (`failure`); NaN for a `neutral` task.
  double success_rate = 0.0;
};

/// Flies `learner`'s greedy policy (ties to the lowest action) for `episodes` episodes on
/// `env` (its own step limit; every episode also stops after `max_steps` > 0 steps), drawing
/// resets and noise from `rng`. The learner is not changed (its feature map may assign tile
/// indices).
GreedyEvaluation evaluate_greedy(const VectorLearner& learner, VectorEnvironment& env, int episodes,
                                 Rng& rng, std::int64_t max_steps = 0);

/// How a vector experiment runs. Exactly one of `episodes` and `steps` must be positive.
struct VectorRunOptions {
  int runs = 1;                 ///< independent runs
  std::uint64_t seed = 0;       ///< run i draws from Rng(seed, i)
  int threads = 0;              ///< worker threads (0: one per hardware thread), at most `runs`
  std::int64_t episodes = 0;    ///< train for this many episodes …
  std::int64_t steps = 0;       ///< … or this many steps (the last episode is cut)
  std::int64_t eval_every = 0;  ///< evaluate the greedy policy every this many episodes (0: never)
  int eval_episodes = 10;       ///< episodes per evaluation
  /// Evaluate after training too (besides every `eval_every`), when `eval_episodes` > 0.
  bool eval_at_end = true;
  /// Called once per run with its fresh learner (on the run's thread).
  std::function<void(std::size_t run, VectorLearner&)> on_learner;
  /// Called once per run that finished its budget, on the run's thread, with the trained
  /// learner (after `prepare_evaluation`, before it is destroyed): lets a caller score the final
  /// greedy policy its own way (e.g. on a task's own success notion) without keeping learners.
  std::function<void(std::size_t run, const VectorLearner&)> on_trained;
  /// Called about ten times a second on the calling thread with the work done and the total
  /// (episodes, or steps); returning false stops every run at its next episode boundary and
  /// the result is marked partial.
  std::function<bool(std::int64_t done, std::int64_t total)> on_progress;
};

/// What one run produced.
struct VectorRunRecord {
  std::vector<double> episode_return;          ///< undiscounted return per training episode
  std::vector<std::int64_t> episode_length;    ///< length per training episode
  std::int64_t truncated_episodes = 0;         ///< training episodes cut short
  std::int64_t steps = 0;                      ///< environment steps of training
  std::int64_t evaluation_steps = 0;           ///< environment steps of the evaluations
  std::int64_t updates = 0;                    ///< the learner's gradient/fitting updates
  std::vector<GreedyEvaluation> evaluations;   ///< in order
  std::vector<LearnerDiagnostic> diagnostics;  ///< the learner's own report after training
  double seconds = 0.0;                        ///< wall time of this run (thread time share)
  bool started = false;                        ///< the run began
  bool complete = false;                       ///< the run finished its budget
};

/// The result of a vector experiment.
struct VectorRunResult {
  const VectorAlgorithmInfo* algorithm = nullptr;  ///< what was run
  std::vector<VectorRunRecord> runs;               ///< one per run, in run order
  bool partial = false;                            ///< stopped early
  int threads = 1;                                 ///< worker threads used
  double seconds = 0.0;                            ///< wall time

  /// Runs that began.
  std::size_t started_runs() const noexcept;
  /// The fewest training episodes completed by any run that began.
  std::int64_t common_episodes() const noexcept;
  /// Mean over started runs of each of the first `common_episodes()` episodes' return.
  std::vector<double> mean_episode_return() const;
  /// The same mean of episode lengths.
  std::vector<double> mean_episode_length() const;
};

/// The stream of run i's greedy evaluations (distinct from every training stream).
constexpr std::uint64_t evaluation_stream(std::size_t run) noexcept {
  return 0x8000'0000'0000'0000ULL | run;
}

/// Trains `options.runs` learners of `algorithm` with settings `values` on clones of
/// `prototype`. Throws `InvalidArgument` for bad options or settings (before any thread
/// starts) and rethrows the first exception a run raised.
VectorRunResult run_vector_experiment(const VectorEnvironment& prototype,
                                      const VectorAlgorithmInfo& algorithm,
                                      const ParameterValues& values,
                                      const VectorRunOptions& options);

}  // namespace mdp
