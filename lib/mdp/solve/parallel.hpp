#pragma once
/// @file
/// When a loop is worth an OpenMP parallel region.
///
/// Waking a thread team costs microseconds on an idle machine and whole scheduler time slices
/// (milliseconds) on an oversubscribed one, so only loops with enough work run in parallel.
/// Every parallel loop in the solvers writes disjoint outputs or reduces with min/max (exact in
/// any order), or sums in fixed blocks, so results never depend on the thread count.

#include <cstdint>

#include "mdp/model/mdp.hpp"

namespace mdp {

/// Work (memory operations, roughly) below which a sweep over a model runs on one thread: the
/// static floor of the run-time choice (sweep_threads.hpp). Measured (docs/performance.md,
/// "When a second thread pays"): below about 3·10³ states (10⁵ rows + nonzeros) a parallel
/// region under load cost a scheduler time slice on average, 100–1000 times the sweep, while
/// on a quiet machine it could save at most half of a 50 µs sweep.
inline constexpr std::int64_t kParallelWork = std::int64_t{1} << 17;
/// The floor when the cores are idle (`cores_idle_for`, sweep_threads.hpp): there a 2-thread
/// region costs microseconds, and on the quiet 2-core machine two threads beat one from about
/// 10² states (3.6·10³ rows + nonzeros; docs/performance.md). Below 2¹⁴ a whole solve is tens of
/// microseconds, less than reading the machine's load.
inline constexpr std::int64_t kIdleParallelWork = std::int64_t{1} << 14;
/// Length below which an elementwise vector loop runs on one thread.
inline constexpr std::int64_t kParallelVector = std::int64_t{1} << 18;

/// Whether a sweep over every row of `m` is worth a parallel region.
inline bool parallel_sweep(const Mdp& m) noexcept {
  return m.num_nonzeros() + m.num_rows() >= kParallelWork;
}

}  // namespace mdp
