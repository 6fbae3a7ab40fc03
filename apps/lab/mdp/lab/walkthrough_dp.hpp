#pragma once
/// @file
/// The walkthroughs of dynamic programming: value iteration (every Bellman backup of every
/// sweep, to the certified bound) and policy iteration (each evaluation's linear system and
/// each improvement's backups), on a small discounted model.

#include "mdp/lab/model_source.hpp"
#include "mdp/lab/walkthrough.hpp"
#include "mdp/lab/walkthrough_registry.hpp"

namespace mdp::lab {

/// The problem narrated when no model is given: Sutton & Barto's Example 3.3.
inline constexpr const char* kDpDefaultProblem = "recycling-robot";

/// The options of the dynamic-programming walkthroughs.
struct DpWalkthroughOptions {
  /// The model: discounted, at most 50 states; `kDpDefaultProblem` when neither a file nor a
  /// problem is given.
  ModelSource model;
  double epsilon = 1e-6;  ///< the target: values within ε of V*, an ε-optimal policy
};

/// The options of `value-iteration`.
struct ValueIterationWalkthroughOptions : DpWalkthroughOptions {};

/// The options of `policy-iteration`.
struct PolicyIterationWalkthroughOptions : DpWalkthroughOptions {};

/// Value iteration from V_0 = 0, every backup written out, to the MacQueen bounds. Throws
/// `InvalidArgument` for a model with more than 50 states or with γ = 1.
Narration narrate_value_iteration(const ValueIterationWalkthroughOptions& options);

/// Howard's policy iteration from the policy greedy for V = 0, each linear system and each
/// improvement written out. Throws as `narrate_value_iteration`.
Narration narrate_policy_iteration(const PolicyIterationWalkthroughOptions& options);

/// The registry entry of `value-iteration`.
WalkthroughInfo value_iteration_walkthrough();

/// The registry entry of `policy-iteration`.
WalkthroughInfo policy_iteration_walkthrough();

}  // namespace mdp::lab
