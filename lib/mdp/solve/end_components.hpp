#pragma once
/// @file
/// The graph structure of a model: strongly connected components, (maximal) end components,
/// and whether termination can be reached — what the discount-1 analysis (ssp.hpp) is built on.

#include <vector>

#include "mdp/model/policy.hpp"

namespace mdp {

/// An end component: states closed under `rows` (every successor of every row is in the set)
/// and strongly connected by them.
struct EndComponent {
  std::vector<StateIndex> states;  ///< in increasing order
  std::vector<RowIndex> rows;      ///< the internal rows, in increasing order
};

/// The maximal end components of the sub-model made of the rows with `allowed[k] != 0`
/// (terminal states excluded), by the standard refinement: take strongly connected
/// components, drop rows that leave their component or reach a state without rows, repeat
/// until nothing changes (de Alfaro 1997; Baier & Katoen, *Principles of Model Checking*,
/// Alg. 47). Iterative (no recursion), O(rounds × nonzeros).
std::vector<EndComponent> maximal_end_components(const Mdp& m, std::vector<char> allowed);

/// Strongly connected components (Tarjan 1972, iterative so that a million states cannot
/// overflow the call stack) of the graph whose vertices are the states with `state_active[s]`
/// and whose edges are the positive-probability transitions of the rows with `row_active[k]`
/// (to active states). `comp` receives a component id per active state (-1 elsewhere); returns
/// the number of components. Components are numbered in reverse topological order.
int strongly_connected_components(const Mdp& m, const std::vector<char>& state_active,
                                  const std::vector<char>& row_active, std::vector<int>& comp);

/// What the backward search from the terminal states found.
struct TerminationSearch {
  /// In each state that can reach a terminal state, the first row found with positive
  /// probability of reaching a state of a lower search layer (kNoRow elsewhere): a proper
  /// policy on those states.
  Policy policy;
  /// The first state from which no policy can reach a terminal state, or -1 if there is none.
  StateIndex stuck = -1;
};

/// Breadth-first search backwards from the terminal states over transitions of positive
/// probability, layer by layer. O(nonzeros).
TerminationSearch search_termination(const Mdp& m);

/// The proper policy of `search_termination`; throws `SolverError` naming a state that cannot
/// reach any terminal state, whatever the actions. Meaningful for any discount.
Policy proper_policy(const Mdp& m);

/// For each state, whether `policy` reaches a terminal state from it with probability 1.
std::vector<char> terminates_under(const Mdp& m, const Policy& policy);

}  // namespace mdp
