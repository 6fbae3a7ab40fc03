#pragma once
/// @file
/// The exact-grid reference for mountain car (issue 14, item 7): a fine grid over (x, ẋ), a
/// tabular model of the TRUE dynamics learned by sampling states uniformly in every (cell,
/// throttle) (the pendulum's design, `sample_uniform_in_cells`), solved exactly with its
/// certified bound; its greedy policy is then flown on the true continuous dynamics from the
/// task's start distribution. What an approximate learner's greedy policy is measured against.

#include <cstdint>
#include <functional>
#include <vector>

#include "mdp/env/discretised_environment.hpp"
#include "mdp/experiment/metrics.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/mountain_car.hpp"
#include "mdp/solve/solution.hpp"
#include "mdp/sysid/model_learner.hpp"

namespace mdp::problems {

/// How the grid reference is built.
struct MountainCarGridOptions {
  int x_cells = 200;                  ///< cells on [x_min, x_max)
  int v_cells = 200;                  ///< cells on [−v_max, v_max]
  std::int64_t samples = 10;          ///< states drawn uniformly per (cell, throttle)
  std::uint64_t seed = 1;             ///< the seed of the sampling
  double gamma = 1.0;                 ///< the model's discount (1: the book's total reward)
  double epsilon = 1e-6;              ///< the solver's tolerance
  MountainCarDynamics dynamics = {};  ///< the true dynamics
  /// Progress of the sampling (pairs done, total); return false to stop (then the result is
  /// not solved and `partial` is set).
  std::function<bool(std::int64_t, std::int64_t)> observer;
};

/// The solved grid model.
struct MountainCarGrid {
  GridDiscretiser grid;              ///< the cells (the goal is one more, terminal state)
  StateIndex goal = 0;               ///< the index of the terminal goal state (= grid.num_cells())
  LearnedModel learned;              ///< the sampled model (rows in throttle order)
  Solution solution;                 ///< its exact solution with the certified bound
  std::vector<int> policy;           ///< the greedy throttle (0, 1, 2) per cell; −1 for the goal
  std::int64_t simulator_steps = 0;  ///< one-step calls of the true dynamics made to learn it
  bool partial = false;              ///< the observer stopped the sampling (nothing solved)
  double solve_seconds = 0.0;        ///< the solver's wall time

  /// The cell of a continuous state (the goal state when x ≥ x_max).
  StateIndex cell_of(MountainCarState s) const noexcept;
  /// The greedy throttle in `s` (1 at the goal).
  int action(MountainCarState s) const noexcept;
};

/// Builds and solves the grid model of `options`. Throws `InvalidArgument` for grid sizes
/// below 2 or samples below 1, and `SolverError` if the solver refuses the model.
MountainCarGrid solve_mountain_car_grid(const MountainCarGridOptions& options);

/// What flying a policy on the true continuous dynamics measured.
struct MountainCarFlights {
  int flights = 0;                       ///< episodes flown
  int successes = 0;                     ///< episodes that reached the goal within the step limit
  double success_rate = 0.0;             ///< successes / flights
  Summary steps;                         ///< steps to the goal over the successful episodes
  std::vector<double> step_counts;       ///< per episode (the limit when it failed)
  std::vector<MountainCarState> starts;  ///< the start states drawn
};

/// Flies `policy` (throttle 0, 1 or 2 from a state) for `flights` episodes on `dynamics`, each
/// starting at x ~ U[−0.6, −0.4), ẋ = 0 drawn from `Rng(seed, stream_offset + i)` (the draw of
/// `MountainCarTask::reset`), stopping at the goal or after `max_steps` steps (a failure).
MountainCarFlights fly_mountain_car(const MountainCarDynamics& dynamics,
                                    const std::function<int(MountainCarState)>& policy, int flights,
                                    std::uint64_t seed, int max_steps = 10'000,
                                    std::uint64_t stream_offset = 0);

}  // namespace mdp::problems
