#pragma once
/// @file
/// A cache-blocked copy of the transition rows a sweep reads, for models whose value vector
/// does not fit in the cache.
///
/// Why: a Jacobi sweep computes, for every row k, Σ_j P(j|k) x[next_j]. On a large model with
/// scattered successors (random, 10⁶ states) the gathers x[next_j] are uniformly spread over a
/// vector the size of the cache, which the stream through P keeps evicting, so nearly every
/// one misses (docs/performance.md, "Bellman sweeps"). The blocked layout splits the rows into
/// *row blocks* (consecutive states, at most `row_block` rows) and the states into *column
/// blocks* (`column_block` consecutive states, a slice of x that fits in L2). The nonzeros of
/// one (row block, column block) tile are stored together, sorted by row, as a packed 32-bit
/// (local row, local column) key and the probability: 12 bytes, what the model itself streams
/// per nonzero. A sweep walks a row block tile by tile, adding each nonzero into a per-row
/// partial sum held in cache; only the current slice of x and the row block's partial sums are
/// touched, both cache resident, and x is read once per row block instead of once per nonzero.
///
/// The summation order is fixed by the layout: every row's terms are added one at a time into
/// a sum that starts at 0, column block by column block, and within a block in the model's
/// order. It does not depend on the thread count (threads take whole row blocks). `Mdp`
/// requires the successors of a row to be strictly increasing, so this *is* the model's order:
/// the blocked sweep gives the unblocked sweep's bits. Were it ever another order, the
/// rounding bound of `backup_rounding` (bounds.hpp) would still hold, since recursive
/// summation of n terms errs by at most γ_n Σ|terms| in any order (Higham, *Accuracy and
/// Stability of Numerical Algorithms*, §4.2).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mdp/model/mdp.hpp"

namespace mdp {

/// Whether a sweep uses the blocked layout.
enum class SweepLayout {
  /// The layout measured fastest for the model: for sweeps today always `unblocked`. On the
  /// reference machine (docs/performance.md, "Bellman sweeps") the blocked sweep was no faster
  /// than the prefetching unblocked one at any size up to 10⁶ states, so building it (12 bytes
  /// per nonzero and two passes over the nonzeros) would not pay. Iterative policy evaluation
  /// copies a policy's rows into a compact array when they are at most half of the model's
  /// (`EvaluationMethod::iterative`); `unblocked` keeps them in the model.
  automatic,
  /// The model's own CSR arrays, row by row (bit-for-bit the historical sweep).
  unblocked,
  /// Blocked (tests, benchmarks, machines where it measures faster) when the layout fits in
  /// memory (`blocked_layout_fits`), unblocked otherwise — the results are the same bits either
  /// way. Throws `InvalidArgument` when the model cannot be blocked (a state with more rows
  /// than a row block can address).
  blocked
};

/// The layout of a solver's sweeps and its block sizes.
struct SweepBlocking {
  /// Which layout.
  SweepLayout layout = SweepLayout::automatic;
  /// States per column block, rounded up to a power of two; 0 for `kDefaultColumnBlock`.
  StateIndex column_block = 0;
  /// The most rows in one row block; 0 for `kDefaultRowBlock`.
  std::int64_t row_block = 0;
};

/// Default states per column block: a 512 KB slice of x, half the 1 MB L2 of the machine the
/// defaults were measured on (docs/performance.md).
inline constexpr StateIndex kDefaultColumnBlock = StateIndex{1} << 16;
/// Default rows per row block: 512 KB of partial sums, the other half of L2.
inline constexpr std::int64_t kDefaultRowBlock = std::int64_t{1} << 16;
/// The cache-blocked rows of a sweep: for each state s the model rows `rows[offsets[s]] ..
/// rows[offsets[s+1]−1]` (the "entries" of s), split into tiles as described in the file
/// comment. Built once per solve; it holds 12 bytes per nonzero plus 8 bytes per tile.
class BlockedRows {
 public:
  /// Blocks the entries `rows[offsets[s]..offsets[s+1])` of every state s of `m` (`offsets`
  /// has num_states + 1 elements). Throws `InvalidArgument` when a state has more entries than
  /// a row block may hold.
  BlockedRows(const Mdp& m, std::span<const RowIndex> rows, std::span<const std::size_t> offsets,
              StateIndex column_block = 0, std::int64_t row_block = 0);

  /// Every row of `m`, grouped by state (the layout of the Bellman sweep).
  static BlockedRows all_rows(const Mdp& m, const SweepBlocking& blocking = {});

  /// Bytes held (the memory cost of the layout).
  std::size_t bytes() const noexcept;
  /// The number of row blocks.
  std::int64_t row_blocks() const noexcept {
    return static_cast<std::int64_t>(block_state_.size()) - 1;
  }
  /// The number of column blocks.
  std::int64_t column_blocks() const noexcept { return column_blocks_; }

  /// For every row block, in parallel when `parallel` (whole blocks per thread): computes
  /// acc[i] = Σ_j P_j x[next_j] over the nonzeros of the block's i-th entry, in the layout's
  /// fixed order, then calls `finish(first_state, end_state, first_entry, acc)` and sums what
  /// it returns. `finish` must only write outputs of the states it is given.
  /// (Defined in solve/blocked_apply.hpp, which only the solvers' OpenMP-compiled sources
  /// include: the public headers stay free of OpenMP pragmas.)
  template <class Finish>
  std::int64_t apply(const double* x, bool parallel, Finish&& finish) const;

 private:
  int column_bits_ = 0;
  std::int64_t column_blocks_ = 0;
  std::size_t max_block_entries_ = 0;
  std::vector<StateIndex> block_state_;   // per row block + 1: its first state
  std::vector<std::size_t> block_entry_;  // per row block + 1: its first entry
  std::vector<std::size_t> tile_;         // per tile + 1: its first nonzero (row-block major)
  std::vector<std::uint32_t> key_;        // local entry << column_bits_ | local column
  std::vector<double> prob_;              // the probability of each nonzero
};

/// Whether the blocked layout of `nonzeros` nonzeros (12 bytes each) fits in half of the memory
/// the system reports available (where it reports nothing, it is assumed to fit).
bool blocked_layout_fits(std::int64_t nonzeros);

/// Whether a sweep with these settings uses the blocked layout.
bool use_blocked_layout(const SweepBlocking& blocking, std::int64_t nonzeros);

}  // namespace mdp
