#pragma once
/// @file
/// The whole pendulum loop behind `mdplab pendulum`: learn a tabular model from the
/// simulator, solve it exactly, fly the greedy policy on the true noisy simulator — and, for
/// comparison, train Watkins's Q(λ) on the simulator directly until it reaches the same bar,
/// counting the simulator transitions each approach needed.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mdp/lab/pendulum_qlambda.hpp"
#include "mdp/problems/pendulum_model.hpp"
#include "mdp/problems/pendulum_sysid.hpp"
#include "mdp/solve/solution.hpp"

namespace mdp::lab {

/// Where the tabular model comes from.
enum class PendulumModelSource {
  counts,        ///< uniform-in-cell sampling of the true simulator
  trajectories,  ///< counts from random-force episodes on the true simulator
  fitted         ///< identify (m, M, l) from noisy data, then sample the fitted simulator
};

/// The source's name (`counts`, `trajectories`, `fitted`).
std::string to_string(PendulumModelSource s);
/// Parses a source name; throws `InvalidArgument` listing the choices otherwise.
PendulumModelSource parse_model_source(const std::string& name);

/// Reports which stage is running and how far it is; return false to stop (the result is then
/// partial).
using StageObserver =
    std::function<bool(const std::string& stage, std::int64_t done, std::int64_t total)>;

/// Everything the loop needs.
struct PendulumStudyOptions {
  problems::PendulumTask task =
      problems::PendulumTask::balance();                     ///< the task, with its true simulator
  PendulumModelSource source = PendulumModelSource::counts;  ///< how the model is learned
  /// N per (cell, force) for `counts` and `fitted` (0: 30 for balance, 200 for swing-up).
  std::int64_t samples = 0;
  std::int64_t episodes = 3000;                       ///< episodes of the `trajectories` design
  problems::PendulumRecordingOptions recording;       ///< the data of the `fitted` source
  problems::PendulumFitOptions fit;                   ///< the fit of the `fitted` source
  SolveMethod method = SolveMethod::value_iteration;  ///< the exact solver
  double epsilon = 1e-6;                              ///< its certified tolerance
  int flights = 100;                                  ///< evaluation flights of the final policies
  /// Steps per evaluation flight (0: 3000 = 300 s for balance, 200 = 20 s for swing-up).
  int flight_steps = 0;
  bool run_q_lambda = true;  ///< also train Q(λ) on the simulator
  QLambdaOptions q_lambda;   ///< its settings
  int q_learners = 1;        ///< independent Q(λ) learners (each from its own stream)
  std::uint64_t seed = 1;    ///< every random choice flows from this seed
  StageObserver observer;    ///< progress and interruption
};

/// What the model-based approach did.
struct ModelBasedResult {
  std::string design;                ///< how the model was learned
  StateIndex states = 0;             ///< states of the learned model
  int actions = 0;                   ///< actions
  RowIndex rows = 0;                 ///< state–action rows
  NonzeroIndex nonzeros = 0;         ///< nonzeros of P̂
  std::int64_t unvisited_rows = 0;   ///< rows filled by the unvisited policy
  std::int64_t min_row_samples = 0;  ///< fewest samples behind a visited row
  std::int64_t max_row_samples = 0;  ///< most samples behind a row
  /// Transitions taken on the TRUE simulator (for `fitted`: the recorded data only).
  std::int64_t transitions_sampled = 0;
  /// Transitions drawn from the fitted simulator to build the model (`fitted` only).
  std::int64_t model_transitions = 0;
  double sample_seconds = 0.0;               ///< wall time to learn the model
  std::optional<problems::PendulumFit> fit;  ///< the identified plant (`fitted` only)
  problems::PendulumPlant true_plant;        ///< the plant the data came from
  Solution solution;                         ///< the exact solve (method, iterations, time, bound)
  problems::FlightResult flight;             ///< the greedy policy flown on the true simulator
};

/// The whole result.
struct PendulumStudyResult {
  problems::PendulumTask task;                               ///< the task as run
  PendulumModelSource source = PendulumModelSource::counts;  ///< the model source
  std::uint64_t seed = 1;                                    ///< the seed
  ModelBasedResult model;                                    ///< the model-based approach
  /// The model-free learners, one result each (empty when not run or interrupted before).
  std::vector<QLambdaResult> q_lambda;
  bool partial = false;  ///< interrupted: some parts are missing or short
};

/// Runs the loop. Throws `InvalidArgument` for bad options.
PendulumStudyResult run_pendulum_study(const PendulumStudyOptions& options);

}  // namespace mdp::lab
