#pragma once
/// @file
/// Registration of every problem of the library (called once, on first use of the registry).

namespace mdp::problems {

/// Registers every problem in `problems/` (defined in all.cpp).
void register_all_problems();

}  // namespace mdp::problems
