#pragma once
/// @file
/// One episode of a one-step TD control learner (Sarsa or Q-learning) written out step by step,
/// for teaching: what it saw, which action values each target read, and the update the real
/// learner reported through its `UpdateObserver`.

#include <cstdint>
#include <vector>

#include "mdp/learn/learner.hpp"
#include "mdp/model/mdp.hpp"

namespace mdp {

/// One step S, A, R, S' of a control episode and the update it caused.
struct ControlStep {
  std::int64_t t = 0;    ///< the time step t (0-based)
  StateIndex state = 0;  ///< S_t
  int action = 0;        ///< A_t (action position in S_t)
  /// Q(S_t, ·) when A_t was chosen: A_t is greedy when its value is the largest.
  std::vector<double> q_at_choice;
  bool greedy = true;       ///< A_t maximised `q_at_choice` (else an exploratory move)
  double reward = 0.0;      ///< R_{t+1}
  StateIndex next = 0;      ///< S_{t+1}
  bool terminated = false;  ///< S_{t+1} is terminal (every target is then just R)
  /// Q(S_{t+1}, ·) as the update read it (before it was applied); empty when terminated.
  std::vector<double> q_next;
  /// A_{t+1}: the action the behaviour policy took next (-1 when the episode ended).
  int next_action = -1;
  /// R + γQ(S', A'): Sarsa's target (S&B eq. 6.7), with A' = `next_action` (R when terminated).
  /// At the last step of a truncated Sarsa episode A' was chosen but never taken, so it is not
  /// known here: the target is then the learner's own.
  double sarsa_target = 0.0;
  /// R + γ max_a Q(S', a): Q-learning's target (S&B eq. 6.8) (R when terminated).
  double q_learning_target = 0.0;
  UpdateRecord update;  ///< what the learner reported (its target, α, Q before and after)
};

/// One traced episode.
struct ControlEpisodeTrace {
  std::vector<ControlStep> steps;  ///< every step, in order
  EpisodeStats stats;              ///< what `run_episode` returned
};

/// Runs one episode of `learner` (`sarsa` or `q-learning`) on `env` and records every step.
/// The learner's own update targets are checked against the recomputed ones bit for bit, so
/// the narration cannot drift from the code. Throws `InvalidArgument` for another algorithm.
ControlEpisodeTrace trace_control_episode(Learner& learner, Environment& env, Rng& rng,
                                          std::int64_t max_steps = 0);

/// The path the greedy policy `greedy` (an action position per state, as
/// `Learner::greedy_actions` returns) takes through the deterministic model `m` from `start`.
struct GreedyPath {
  std::vector<RowIndex> rows;      ///< the row taken in each state along the path
  std::vector<StateIndex> states;  ///< the states visited (start first, the last one included)
  double total_reward = 0.0;       ///< the undiscounted sum of rewards along the path
  bool reaches_terminal = false;   ///< ended in a terminal state
  bool loops = false;              ///< revisited a state (the greedy policy never ends)
};

/// Follows `greedy` from `start` for at most `max_steps` steps (each row's most likely
/// successor; exact for deterministic models such as the cliff walk).
GreedyPath greedy_path(const Mdp& m, const std::vector<int>& greedy, StateIndex start,
                       std::int64_t max_steps = 10'000);

}  // namespace mdp
