#pragma once
// The problems the learner tests train on, from the problem library.

#include <string>

#include "mdp/problems/registry.hpp"

namespace mdptest {

/// The model of a problem spec such as "cliff-walk" or "random-walk:states=5".
inline mdp::Mdp problem(const std::string& spec) {
  return mdp::problems::make_problem(spec).mdp;
}

/// A small stochastic gridworld (tests/learn/stochastic-3x4.map): Russell & Norvig's 4×3 world
/// — goal top right (entering it: +0.9), pit below it (−1.1), a wall in the middle, −0.1 per
/// move — discounted by 0.9; moves slip to either side with probability 0.1 each; episodes
/// start uniformly in the 9 non-terminal cells. Its optimal actions win by 0.071 at least.
inline mdp::Mdp stochastic_grid() {
  return problem(std::string("gridworld:map=") + MDPLAB_SOURCE_DIR +
                 "/tests/learn/stochastic-3x4.map");
}

}  // namespace mdptest
