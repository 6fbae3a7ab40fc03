#pragma once
/// @file
/// The model-free side of the pendulum comparison: Watkins's Q(λ) (S&B §12.10) trained on the
/// simulator directly — through `PendulumEnvironment`, seeing only cells and rewards — with
/// its greedy policy scored on the true simulator every few episodes, until it reaches the
/// task's bar or the episode budget runs out (notes §5 "learning on the simulator").

#include <cstdint>
#include <functional>
#include <vector>

#include "mdp/problems/pendulum_model.hpp"

namespace mdp::lab {

/// Settings of the Q(λ) run (notes §2/§5: λ 0.9, α 0.1, ε 0.1, Q0 = 0, replacing traces).
struct QLambdaOptions {
  double alpha = 0.1;          ///< constant step size
  double lambda = 0.9;         ///< trace decay
  double epsilon = 0.1;        ///< ε of the ε-greedy behaviour
  double initial_value = 0.0;  ///< Q0 (0 is optimistic: every reward is ≤ 0)
  /// Discount; the task's γ (0.99) when 0. The same objective as the learned model's.
  double gamma = 0.0;
  std::int64_t max_episodes = 3000;  ///< the training budget
  int check_every = 25;              ///< episodes between scorings of the greedy policy
  /// Quick scoring: flights (0: 100 for balance, as in the notes' 100 starts for 10 s; 20 for
  /// swing-up, the notes' 20 noisy runs) …
  int check_flights = 0;
  /// … and their steps (0: 100 = 10 s for balance, the 200-step episode for swing-up).
  int check_steps = 0;
  /// Balance: the success rate to reach (quick check, then confirmed by the full flights).
  double target_success = 0.95;
  /// Swing-up: the bar is reached once the greedy policy reaches upright in every check
  /// flight with a median time to upright of at most this (s); training then stops. Negative:
  /// no bar, run the whole budget.
  double target_median_time = -1.0;
  /// Flights and steps of the final (and confirming) evaluation.
  int final_flights = 100;
  int final_steps = 0;     ///< 0: the task's episode length
  std::uint64_t seed = 1;  ///< training draws from Rng(seed, stream), evaluation from others
  /// Which learner of several this is: learner i trains from its own stream of the seed, and
  /// every learner is scored on the same flights.
  std::uint64_t learner = 0;
};

/// One scoring of the greedy policy during training.
struct QLambdaCheckpoint {
  std::int64_t episodes = 0;     ///< episodes trained so far
  std::int64_t transitions = 0;  ///< simulator transitions used for training so far
  /// Balance: quick-check success rate; swing-up: fraction of check flights reaching upright.
  double success = 0.0;
  /// Swing-up: median time to upright over the check flights (+∞ if not reached by half).
  double median_time_to_upright = 0.0;
  double mean_reward_per_step = 0.0;  ///< over the check flights
};

/// What the Q(λ) run did.
struct QLambdaResult {
  std::int64_t episodes = 0;     ///< episodes trained
  std::int64_t transitions = 0;  ///< simulator transitions used for training (not scoring)
  /// Simulator transitions spent scoring the greedy policy along the way.
  std::int64_t evaluation_transitions = 0;
  bool reached = false;  ///< the bar was reached within the budget
  /// Episodes when the bar was first reached (balance: confirmed by the full flights), or −1.
  std::int64_t episodes_to_target = -1;
  std::int64_t transitions_to_target = -1;  ///< training transitions at that point, or −1
  /// Swing-up: episodes when the greedy policy first reached upright in every check flight
  /// (at any speed), or −1.
  std::int64_t episodes_to_upright = -1;
  std::int64_t transitions_to_upright = -1;  ///< training transitions at that point, or −1
  std::vector<QLambdaCheckpoint> curve;      ///< every scoring
  problems::FlightResult flight;  ///< the final greedy policy flown like the model-based one
  double seconds = 0.0;           ///< wall time of the run
  bool partial = false;           ///< stopped by the observer
};

/// Medians over independent Q(λ) learners (`QLambdaOptions::learner` = 0 … R−1).
struct QLambdaSummary {
  int learners = 0;          ///< learners summarised
  int reached = 0;           ///< learners that reached the bar
  double episodes = 0.0;     ///< median episodes trained
  double transitions = 0.0;  ///< median training transitions
  /// Median episodes to the bar over the learners that reached it (NaN if none did).
  double episodes_to_target = 0.0;
  double transitions_to_target = 0.0;        ///< the same median of training transitions
  std::int64_t min_episodes_to_target = -1;  ///< fewest episodes to the bar (−1 if none)
  std::int64_t max_episodes_to_target = -1;  ///< most episodes to the bar (−1 if none)
  int reached_upright = 0;  ///< swing-up: learners whose greedy policy got upright in all checks
  double episodes_to_upright = 0.0;         ///< swing-up: median over those (NaN if none)
  double transitions_to_upright = 0.0;      ///< swing-up: the same median of transitions
  double success_rate = 0.0;                ///< balance: median final success rate
  double median_time_to_upright = 0.0;      ///< swing-up: median of the final median times
  double mean_abs_theta_last_10s = 0.0;     ///< balance: median of the final mean |θ|
  double mean_reward_per_step = 0.0;        ///< median of the final mean rewards per step
  std::int64_t evaluation_transitions = 0;  ///< scoring transitions, summed over learners
  bool partial = false;                     ///< some learner was interrupted
};

/// The medians of `runs` (finished flights only).
QLambdaSummary summarize(const std::vector<QLambdaResult>& runs);

/// Trains Q(λ) on `task` (its true simulator) and scores it; `observer` gets (episodes done,
/// budget). Deterministic given `options.seed`.
QLambdaResult train_q_lambda(const problems::PendulumTask& task, const QLambdaOptions& options,
                             const problems::WorkObserver& observer = {});

}  // namespace mdp::lab
