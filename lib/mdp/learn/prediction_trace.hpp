#pragma once
/// @file
/// Monte Carlo and TD(0) prediction written out update by update on given experience, for
/// teaching: the returns that follow every visit, which of them each method averages, and
/// every update the real learners make (reported through their `UpdateObserver`).

#include <cstdint>
#include <string>
#include <vector>

#include "mdp/env/trajectory_environment.hpp"
#include "mdp/learn/learner.hpp"

namespace mdp {

/// The return that follows one time step of a recorded episode.
struct VisitReturn {
  std::int64_t t = 0;        ///< the time step t (0-based)
  StateIndex state = 0;      ///< S_t
  double reward = 0.0;       ///< R_{t+1}
  double ret = 0.0;          ///< G_t = R_{t+1} + γG_{t+1} (G_T = 0), S&B eq. 3.9
  bool first_visit = false;  ///< S_t does not occur in S_0 … S_{t−1}
};

/// The returns of every time step of `episode` under discount `gamma`, computed backwards as
/// the Monte Carlo learners compute them (G ← γG + R_{t+1}), so the numbers are bit-for-bit
/// theirs. Returned in time order.
std::vector<VisitReturn> episode_returns(const RecordedEpisode& episode, double gamma);

/// What the three Monte Carlo prediction methods did with one episode.
struct MonteCarloEpisodeTrace {
  std::vector<VisitReturn> visits;  ///< every time step with its return
  /// The states (other than the terminal one) this episode never visits: no return is
  /// appended for them, and their estimates do not move.
  std::vector<StateIndex> unvisited;
  /// The updates of first-visit MC (S&B §5.1), as its learner reported them (backwards in t).
  std::vector<UpdateRecord> first_visit;
  /// The updates of every-visit MC (S&B §5.1).
  std::vector<UpdateRecord> every_visit;
  /// The updates of constant-α MC (S&B eq. 6.1).
  std::vector<UpdateRecord> constant_alpha;
};

/// First-visit, every-visit and constant-α Monte Carlo on the episodes of `env`, in order.
struct MonteCarloTrace {
  double gamma = 1.0;                            ///< the discount
  double alpha = 0.0;                            ///< constant-α MC's step size
  std::vector<MonteCarloEpisodeTrace> episodes;  ///< one per recorded episode
  /// Returns(s) of first-visit MC: every return averaged into V(s), in the order appended.
  std::vector<std::vector<double>> first_visit_returns;
  /// Returns(s) of every-visit MC.
  std::vector<std::vector<double>> every_visit_returns;
  std::vector<double> first_visit_value;     ///< V after all episodes (first-visit learner)
  std::vector<double> every_visit_value;     ///< V after all episodes (every-visit learner)
  std::vector<double> constant_alpha_value;  ///< V after all episodes (constant-α learner)
};

/// Replays every episode of `env` once through the real `mc-first-visit`, `mc-every-visit` and
/// `mc-constant-alpha` learners (step size `alpha` for the last), recording their updates.
/// The discount is `env.discount()`. Throws `InvalidArgument` for α outside (0, 1].
MonteCarloTrace trace_monte_carlo(const TrajectoryEnvironment& env, double alpha);

/// One observed transition (S, R, S') for TD(0).
struct ObservedStep {
  StateIndex state = 0;   ///< S
  double reward = 0.0;    ///< R
  StateIndex next = 0;    ///< S' (ignored when `terminal`)
  bool terminal = false;  ///< S' is terminal: V(S') = 0
};

/// One TD(0) update with the estimates after it.
struct TdUpdate {
  UpdateRecord update;  ///< what the learner reported (target R + γV(S'), δ, α, V before/after)
  double next_value = 0.0;    ///< V(S') the target used (0 when terminal)
  std::vector<double> value;  ///< V of every state after the update
};

/// TD(0) on a given sequence of transitions.
struct TdTrace {
  double gamma = 1.0;               ///< the discount
  double alpha = 0.0;               ///< the step size
  std::vector<TdUpdate> updates;    ///< one per transition, in order
  std::vector<double> final_value;  ///< V after the last update
};

/// Feeds `steps` one at a time to the real `td0` learner (`TdZero::update`, S&B §6.1) over
/// states named `state_names` (a terminal state is appended), from V = 0. Throws
/// `InvalidArgument` for a state out of range, α outside (0, 1] or γ outside (0, 1].
TdTrace trace_td0(const std::vector<std::string>& state_names,
                  const std::vector<ObservedStep>& steps, double gamma, double alpha);

}  // namespace mdp
