#pragma once
/// @file
/// One rank's share of a model: a contiguous block of states with all their state–action rows.

#include <span>
#include <string>
#include <vector>

#include "mdp/model/mdp.hpp"

namespace mdp::distributed {

/// The rows of states `first_state .. first_state + num_local_states()` of a model, in the
/// layout of `MdpData` (docs/model.md) but with offsets local to the block: `state_rows` and
/// `row_nonzeros` start at 0, while `next_state` holds global state indices. Rank r of N owns
/// the r-th block of a partition into contiguous blocks, so the global numbering of states and
/// rows is the serial model's.
struct StateBlock {
  StateIndex global_states = 0;            ///< S of the whole model
  RowIndex global_rows = 0;                ///< R of the whole model
  NonzeroIndex global_nonzeros = 0;        ///< nonzeros of the whole model
  StateIndex first_state = 0;              ///< the first state owned
  RowIndex first_row = 0;                  ///< the global index of the first row owned
  std::vector<RowIndex> state_rows;        ///< local, size n+1, from 0
  std::vector<ActionIndex> row_action;     ///< the action of each local row
  std::vector<NonzeroIndex> row_nonzeros;  ///< local, size (rows)+1, from 0
  std::vector<StateIndex> next_state;      ///< global successor of each nonzero
  std::vector<double> probability;         ///< probability of each nonzero
  std::vector<double> reward;              ///< reward R(s,a,s') of each nonzero (max form)
  std::vector<std::string> state_names;    ///< the names of the owned states
  std::vector<std::string> action_names;   ///< the global list of action names
  double discount = 1.0;                   ///< γ
  Sense sense = Sense::reward;             ///< how values are reported
  std::string name;                        ///< the model's description

  /// The number of states owned.
  StateIndex num_local_states() const noexcept {
    return static_cast<StateIndex>(state_rows.empty() ? 0 : state_rows.size() - 1);
  }
  /// The number of rows owned.
  RowIndex num_local_rows() const noexcept { return static_cast<RowIndex>(row_action.size()); }
  /// The number of nonzeros owned.
  NonzeroIndex num_local_nonzeros() const noexcept {
    return static_cast<NonzeroIndex>(next_state.size());
  }
  /// The bytes the block's arrays occupy (what "memory per rank ∝ owned nonzeros" measures).
  std::size_t bytes() const noexcept;
};

/// The block of states [first, last) of `m`.
StateBlock block_of(const Mdp& m, StateIndex first, StateIndex last);

/// A partition of S states into `parts` contiguous blocks balanced by weight, where state s
/// weighs `nonzeros[s] + 1` (its transitions, plus one so that terminal states and states
/// are spread too). Returns the first state of each block and S at the end (size parts + 1);
/// blocks may be empty when there are more parts than states.
std::vector<StateIndex> balance_by_nonzeros(std::span<const NonzeroIndex> nonzeros, int parts);

/// Collective: rank 0 passes its model (the others pass nullptr); each rank receives its block
/// of the partition `balance_by_nonzeros` gives for the number of ranks. Rank 0 holds the
/// whole model meanwhile (the input path of a Cassandra file); the other ranks only their rows.
StateBlock scatter_model(const Mdp* model);

/// Checks the invariants of a block built elsewhere (a generator, a binary file): sizes,
/// offsets, successors in [0, S), probabilities in (0, 1] summing to 1 within
/// `row_sum_tolerance`. Throws `ModelError` naming the global state and action.
void validate_block(const StateBlock& block, double row_sum_tolerance = 1e-9);

/// Collective: rank 0 passes a policy of the whole model (a global row per state, kNoRow for
/// terminal states), the others nullptr; each rank receives the entries of its own states.
std::vector<RowIndex> scatter_policy(const StateBlock& block, const std::vector<RowIndex>* policy);

/// The partition of the run: first state of every rank and S at the end (collective).
std::vector<StateIndex> gather_partition(const StateBlock& block);

}  // namespace mdp::distributed
