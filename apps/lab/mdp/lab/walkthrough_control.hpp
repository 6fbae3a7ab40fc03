#pragma once
/// @file
/// The sarsa-vs-q walkthrough: one episode of Sarsa and one of Q-learning on the cliff walk,
/// step by step with both targets, then the greedy paths each learns (Sutton & Barto Example
/// 6.6, Figure 6.4). The steps are the real learners' (mdp/learn/control_trace.hpp).

#include <cstdint>
#include <string>

#include "mdp/lab/render.hpp"
#include "mdp/lab/walkthrough.hpp"
#include "mdp/lab/walkthrough_registry.hpp"

namespace mdp::lab {

/// The options of `sarsa-vs-q` (the book's settings by default).
struct SarsaVsQWalkthroughOptions {
  std::string problem = "cliff-walk";  ///< an episodic problem spec of the library
  double alpha = 0.5;                  ///< the step size α, in (0, 1]
  double epsilon = 0.1;                ///< ε of the ε-greedy behaviour, in [0, 1]
  /// The episode of run 1 to narrate (1 = the first, from zero values); 0: from episode 100
  /// on, the first in which Q-learning gets the task's worst reward (steps off the cliff).
  std::int64_t narrate_episode = 0;
  std::int64_t episodes = 500;  ///< training episodes per run
  int runs = 10;                ///< independent runs for the majority path and the mean return
  std::uint64_t seed = 0;       ///< run i draws from Rng(seed, i)
  RenderStyle style;            ///< how the greedy paths are drawn
};

/// `auto` as 0, or an episode number ≥ 1, for `narrate_episode`. Throws `InvalidArgument`.
std::int64_t parse_narrated_episode(const std::string& text);

/// Trains Sarsa and Q-learning, narrates one episode of each learner's run 1 and concludes
/// with the greedy paths and the mean returns. Throws `InvalidArgument` for bad options.
Narration narrate_sarsa_vs_q(const SarsaVsQWalkthroughOptions& options);

/// The registry entry of `sarsa-vs-q`.
WalkthroughInfo sarsa_vs_q_walkthrough();

}  // namespace mdp::lab
