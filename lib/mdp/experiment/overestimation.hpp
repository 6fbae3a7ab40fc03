#pragma once
/// @file
/// Over-estimation of a learned Q-function (van Hasselt, Guez & Silver 2016, §4 and Fig. 3):
/// the value the learner predicts for its own greedy policy at the start, Q(s₀, argmax_a
/// Q(s₀, a)), against the discounted return that policy actually obtains from s₀, measured by
/// running it.

#include <cstdint>

#include "mdp/env/vector_environment.hpp"
#include "mdp/learn/vector_learner.hpp"
#include "mdp/util/random.hpp"

namespace mdp {

/// The mean over start states of the predicted and the obtained value of the greedy policy.
struct OverestimationMeasure {
  double predicted = 0.0;    ///< mean of max_a Q(s₀, a)
  double obtained = 0.0;     ///< mean of the greedy policy's discounted return G₀ from s₀
  double bias = 0.0;         ///< predicted − obtained
  double mean_length = 0.0;  ///< mean episode length of the greedy rollouts
  int episodes = 0;          ///< start states drawn
};

/// Draws `episodes` start states from `env` and rolls out `learner`'s greedy policy from each,
/// accumulating Σ γᵗ R_{t+1}. The Q-function estimates an infinite-horizon value (a learner
/// bootstraps through truncation), so the rollout is not cut at the task's step limit but at
/// `horizon` steps, chosen so that γ^horizon is negligible (γ = 0.99, horizon 3000: 8·10⁻¹⁴ of
/// the value). The environment's step limit is restored afterwards.
OverestimationMeasure measure_overestimation(const VectorLearner& learner, VectorEnvironment& env,
                                             double gamma, int episodes, Rng& rng,
                                             std::int64_t horizon = 3000);

}  // namespace mdp
