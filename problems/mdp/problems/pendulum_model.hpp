#pragma once
/// @file
/// The pendulum's tabular model learned from its simulator (notes §4), and flying a tabular
/// policy back on the true, noisy simulator.
///
/// Two designs feed the generic `ModelLearner`:
/// - **uniform in cell**: N states drawn uniformly in every (cell, force), one simulated step
///   each (`sample_uniform_in_cells`); no episodes;
/// - **trajectories**: counts from random-force episodes started where the task starts.
/// Pairs without data default to the pessimistic rule: → FAIL with the failure reward
/// (balance), a self-loop with the worst reward seen (swing-up).

#include <cstdint>
#include <functional>
#include <vector>

#include "mdp/model/policy.hpp"
#include "mdp/problems/pendulum_task.hpp"
#include "mdp/sysid/cell_sampling.hpp"
#include "mdp/sysid/model_learner.hpp"

namespace mdp::problems {

/// Called with (work done, total work); return false to stop early.
using WorkObserver = std::function<bool(std::int64_t done, std::int64_t total)>;

/// How the model of a pendulum task is learned.
struct PendulumModelOptions {
  /// N, the states drawn per (cell, force) of the uniform-in-cell design.
  std::int64_t samples = 100;
  /// Number of random-force episodes of the trajectory design.
  std::int64_t episodes = 3000;
  std::uint64_t seed = 1;  ///< the seed of every draw
  /// Streams used are `stream_offset + k`; keeps this model's draws apart from others'.
  std::uint64_t stream_offset = 0;
  WorkObserver observer;  ///< progress and interruption
};

/// A learned pendulum model and how it was obtained.
struct PendulumModel {
  LearnedModel learned;                    ///< the model and per-row sample counts
  std::int64_t simulator_transitions = 0;  ///< one-step simulator calls made to learn it
  std::string design;                      ///< "uniform-in-cell, N = 100 per (cell, force)", …
  bool partial = false;                    ///< the observer stopped the sampling
};

/// The unvisited-pair rule used for `task`: → FAIL with the failure reward (balance), a
/// pessimistic self-loop with the smallest observed reward (swing-up).
UnvisitedPolicy pendulum_unvisited_policy(const PendulumTask& task);

/// The pendulum seen through its cells, as the uniform-in-cell design samples it: a state drawn
/// uniformly in the cell (`task.sample_in_cell`), one noisy step of `task.simulator` under the
/// action's force, and the successor's model cell with the task's reward. `task` must outlive
/// the sampler.
CellSampler pendulum_cell_sampler(const PendulumTask& task);

/// The uniform-in-cell design on `task.simulator` (which may be a fitted plant rather than
/// the true one). Parallel over (cell, force) pairs; the result does not depend on the number
/// of threads.
PendulumModel learn_pendulum_model_uniform(const PendulumTask& task,
                                           const PendulumModelOptions& options);

/// The trajectory design: `options.episodes` episodes on `task.simulator` from the task's
/// start distribution, each force drawn uniformly every step; a balance episode ends when the
/// model cell is FAIL, a swing-up episode after `task.episode_steps` steps.
PendulumModel learn_pendulum_model_trajectories(const PendulumTask& task,
                                                const PendulumModelOptions& options);

/// A tabular controller: the action position for each cell (−1 for FAIL).
using CellPolicy = std::vector<int>;

/// The action positions of a policy of a model whose rows follow the position order (as a
/// `ModelLearner`'s do): position = row − row_begin(s).
CellPolicy cell_policy(const Mdp& model, const Policy& policy);

/// The first random stream of evaluation flights: above every stream the model samplers use
/// for grids up to 10⁸ (cell, force) pairs, so flights never reuse a model's draws.
inline constexpr std::uint64_t kFlightStreams = 1'000'000'000;

/// Options of `fly_policy`.
struct FlightOptions {
  int flights = 100;       ///< independent flights from the task's start distribution
  int steps = 3000;        ///< steps per flight (balance: 3000 = 300 s; swing-up: 200 = 20 s)
  std::uint64_t seed = 1;  ///< flight i draws from `Rng(seed, stream_offset + i)`
  std::uint64_t stream_offset = kFlightStreams;  ///< keeps flights apart from model streams
  WorkObserver observer;                         ///< progress (flights done) and interruption
};

/// What the flights did.
struct FlightResult {
  int flights = 0;                ///< flights flown (fewer than asked if interrupted)
  int steps = 0;                  ///< steps per flight
  double seconds_per_step = 0.1;  ///< the control period
  /// Balance: steps each flight stayed up (`steps` when it never failed).
  std::vector<int> steps_up;
  /// Balance: flights that stayed up for all `steps`.
  int successes = 0;
  /// Balance: successes / flights.
  double success_rate = 0.0;
  /// Swing-up: the first time (s) each flight had |θ| < upright angle (+∞ if never).
  std::vector<double> time_to_upright;
  /// Swing-up: flights that reached upright.
  int reached_upright = 0;
  /// Swing-up: the median of `time_to_upright` (+∞ when half the flights never got there).
  double median_time_to_upright = 0.0;
  /// Mean reward per step over all flights (the task's reward on the true state).
  double mean_reward_per_step = 0.0;
  /// Mean |θ| over the last 10 s of the flights that lasted that long (balance: how tightly
  /// it balances).
  double mean_abs_theta_last_10s = 0.0;
  /// Fraction of the last 10 s spent within ±30° of upright (swing-up: does it stay up).
  double fraction_up_last_10s = 0.0;
  /// Simulator transitions the flights took (a failing step counts).
  std::int64_t transitions = 0;
  bool partial = false;  ///< interrupted by the observer
};

/// Flies `policy` on `task.simulator` with its noise: each flight starts from
/// `task.sample_start`, looks up its cell with `task.cell_of` every step and applies the force
/// of the policy's action. Flights run in parallel with one stream each (thread-count
/// independent).
FlightResult fly_policy(const PendulumTask& task, const CellPolicy& policy,
                        const FlightOptions& options);

/// Parses a force list `-50/-10/0/10/50` (also accepts commas or spaces); throws
/// `InvalidArgument` for a malformed list.
std::vector<double> parse_force_list(const std::string& text);

/// Registers `pendulum-balance` and `pendulum-swingup`: their factories build the LEARNED
/// model (uniform-in-cell sampling, parameters `samples` and `seed`).
void register_pendulum();

}  // namespace mdp::problems
