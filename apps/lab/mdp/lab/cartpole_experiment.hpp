#pragma once
/// @file
/// `mdplab experiment cartpole`: tabular Q-learning on the discretised cart-pole with constant
/// ε versus the GLIE schedule ε_k = b/(b+k), each from zero and from optimistic initial
/// values (S&B §2.6, §5.4, §6.5) — four configurations, many seeded runs, 200-step episodes,
/// reporting the moving-average return.
///
/// What it teaches. The reward is +1 per step, so every true value is positive (up to
/// 1/(1−γ) = 100): Q0 = 0 is *pessimistic* — the first action tried in a cell at once looks
/// better than the untried one, and only ε-exploration ever corrects that — while
/// Q0 = 1/(1−γ) is an upper bound on every value, so each untried action looks best until
/// tried ("optimism in the face of uncertainty"), which explores systematically even when ε
/// has decayed.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mdp/problems/cartpole.hpp"

namespace mdp::lab {

/// The experiment's settings.
struct CartPoleExperimentOptions {
  problems::CartPoleDiscretisation discretisation;  ///< bins and velocity ranges
  double gamma = 0.99;                              ///< discount of Q-learning
  int max_steps = 200;                              ///< episode step limit (CartPole-v0's 200)
  int runs = 20;                                    ///< independent runs per configuration
  std::int64_t episodes = 1000;                     ///< training episodes per run
  double alpha = 0.1;                               ///< constant step size
  double epsilon = 0.1;                             ///< the constant-ε configurations' ε
  double glie_b = 100.0;  ///< the GLIE configurations' b in ε_k = b/(b+k)
  /// The optimistic initial value (0: 1/(1−γ), an upper bound on every value).
  double optimistic_value = 0.0;
  int window = 100;           ///< moving-average window (episodes)
  int greedy_episodes = 100;  ///< greedy test episodes per run after training
  std::uint64_t seed = 1;     ///< run i of configuration c draws from Rng(seed + c, i)
  int threads = 0;            ///< worker threads (0: one per hardware thread)
  /// Called on the calling thread with (episodes done, total) over all configurations;
  /// return false to stop (the result is then partial).
  std::function<bool(std::int64_t done, std::int64_t total)> progress;
};

/// One configuration's result.
struct CartPoleConfigResult {
  std::string label;                   ///< e.g. "GLIE, Q0 = 100"
  std::string exploration;             ///< the exploration rule as used, e.g. "ε_k = 100/(100+k)"
  double initial_value = 0.0;          ///< Q0
  std::vector<double> mean_return;     ///< per episode: the mean return over runs
  std::vector<double> moving_average;  ///< trailing `window`-episode mean of `mean_return`
  /// Mean over runs of each run's average return over its last `window` episodes …
  double final_return = 0.0;
  /// … and the 95% confidence half-width of that mean (1.96 · sd / √runs).
  double final_return_ci = 0.0;
  /// First episode whose moving average reaches 195 (CartPole-v0's reward threshold), or −1.
  std::int64_t episodes_to_195 = -1;
  /// Mean length of the greedy policy's test episodes (up to `max_steps`), over runs.
  double greedy_length = 0.0;
  /// Runs whose greedy policy lasted `max_steps` in every test episode.
  int greedy_solved_runs = 0;
  std::int64_t steps = 0;  ///< environment steps over all runs
};

/// The experiment's result.
struct CartPoleExperimentResult {
  CartPoleExperimentOptions options;          ///< the settings used (callbacks cleared)
  std::vector<CartPoleConfigResult> configs;  ///< four configurations, in the order above
  bool partial = false;                       ///< stopped early
  int threads = 1;                            ///< worker threads used
  double seconds = 0.0;                       ///< wall time
};

/// Runs the four configurations. Deterministic given the seed, for any thread count.
/// Throws `InvalidArgument` for bad settings.
CartPoleExperimentResult run_cartpole_experiment(const CartPoleExperimentOptions& options);

}  // namespace mdp::lab
