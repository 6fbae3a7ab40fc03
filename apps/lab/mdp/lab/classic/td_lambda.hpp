#pragma once
/// @file
/// `td-lambda`: the λ-methods on the 19-state random walk (Sutton & Barto 2nd ed., Figures
/// 12.3, 12.6 and 12.8).

#include "mdp/lab/classic/registry.hpp"

namespace mdp::classic {

/// Runs Figures 12.3 (the offline λ-return algorithm), 12.6 (TD(λ), accumulating traces) and
/// 12.8 (true online TD(λ)) for λ ∈ {0, 0.4, 0.8, 0.9, 0.95, 0.975, 0.99, 1} and
/// α = 0.05 … 1, with n-step TD (Figure 7.2) beside them as Figure 12.3 compares: the RMS error
/// over the 19 states at the end of each of the first 10 episodes, averaged, over 100 runs.
Result td_lambda(const RunOptions& options = {});

/// The registry entry of `td-lambda`.
ExperimentInfo td_lambda_info();

}  // namespace mdp::classic
