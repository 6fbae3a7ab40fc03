#pragma once
/// @file
/// The walkthroughs of prediction on given experience: Monte Carlo (first-visit, every-visit
/// and constant-α, return by return) and TD(0) (transition by transition, each target and TD
/// error). The experience is written as walkthrough_input.hpp describes.

#include <string>
#include <vector>

#include "mdp/lab/walkthrough.hpp"
#include "mdp/lab/walkthrough_registry.hpp"

namespace mdp::lab {

/// What both prediction walkthroughs take besides their experience.
struct PredictionWalkthroughOptions {
  std::string file;    ///< read the experience from this file, one item per line
  double gamma = 1.0;  ///< the discount γ, in (0, 1]
  double alpha = 0.5;  ///< the step size α, in (0, 1] (constant-α MC; TD(0))
};

/// The options of `monte-carlo`.
struct MonteCarloWalkthroughOptions : PredictionWalkthroughOptions {
  /// The episodes `S0,R1,S1,R2,...,S(T-1),RT`, one per item; with no file either, the
  /// episodes A,-2,B,+3,A,-2,B,+3,A,-2 and B,+1,C,+2.
  std::vector<std::string> episodes;
};

/// The options of `td0`.
struct Td0WalkthroughOptions : PredictionWalkthroughOptions {
  /// Transitions `S,R,S'` (or episodes, expanded into theirs); with no file either, the
  /// transitions A,+3,A  A,-2,B  B,+1,terminal.
  std::vector<std::string> transitions;
};

/// First-visit, every-visit and constant-α Monte Carlo prediction on the episodes, from V = 0.
/// Throws `ParseError`/`InvalidArgument` for malformed input and `InvalidArgument` for γ or α
/// outside (0, 1].
Narration narrate_monte_carlo(const MonteCarloWalkthroughOptions& options);

/// TD(0) on the transitions, in order, from V = 0 (Sutton & Barto eq. 6.2). Throws as
/// `narrate_monte_carlo`.
Narration narrate_td0(const Td0WalkthroughOptions& options);

/// The registry entry of `monte-carlo`.
WalkthroughInfo monte_carlo_walkthrough();

/// The registry entry of `td0`.
WalkthroughInfo td0_walkthrough();

}  // namespace mdp::lab
