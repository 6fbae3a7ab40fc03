#pragma once
/// @file
/// The inner product of one transition row with a value vector, the kernel of every sweep.

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "mdp/model/types.hpp"

namespace mdp {

/// How many nonzeros ahead `row_dot` prefetches the gathered value.
inline constexpr NonzeroIndex kGatherPrefetch = 32;

/// Σ_j prob[j]·x[next[j]] over the nonzeros j = b .. e−1 of one row, summed in index order, so
/// that every caller gets the same bits whatever the thread count. `last` is the index of the
/// model's last nonzero.
///
/// Why the prefetch: on a large model whose successors are scattered (a random MDP with 10⁶
/// states), the sweep's stream through P is cheap and the random gathers x[next[j]] are what it
/// waits for — each can miss every cache. Issuing the gather `kGatherPrefetch` nonzeros ahead
/// (across row and state boundaries: the nonzeros of a sweep are contiguous) keeps many misses
/// in flight instead of one; it changes no arithmetic.
inline double row_dot(const double* prob, const StateIndex* next, const double* x, NonzeroIndex b,
                      NonzeroIndex e, NonzeroIndex last) noexcept {
  double acc = 0.0;
  for (NonzeroIndex j = b; j < e; ++j) {
    __builtin_prefetch(x + next[std::min(j + kGatherPrefetch, last)]);
    acc += prob[j] * x[next[j]];
  }
  return acc;
}

/// `row_dot` for a row far enough from the model's end that every prefetch stays inside it
/// (`e + kGatherPrefetch <= last + 1`): the same sum in the same order, without the clamp.
inline double row_dot_inside(const double* prob, const StateIndex* next, const double* x,
                             NonzeroIndex b, NonzeroIndex e) noexcept {
  double acc = 0.0;
  for (NonzeroIndex j = b; j < e; ++j) {
    __builtin_prefetch(x + next[j + kGatherPrefetch]);
    acc += prob[j] * x[next[j]];
  }
  return acc;
}

/// The nonzeros [first, end) of row k, from the row offsets `offsets` (offsets[k] …
/// offsets[k + 1]: the model's `row_nonzeros`, or a copy's) or, when every row has N > 0
/// nonzeros, computed as k·N … (k + 1)·N without a load. The one place the kernels take a row's
/// extent from.
template <int N, class Offset>
std::pair<NonzeroIndex, NonzeroIndex> row_range(const Offset* offsets, std::int64_t k) noexcept {
  if constexpr (N > 0)
    return {static_cast<NonzeroIndex>(k) * N, static_cast<NonzeroIndex>(k + 1) * N};
  else
    return {static_cast<NonzeroIndex>(offsets[k]), static_cast<NonzeroIndex>(offsets[k + 1])};
}

namespace detail {
/// The fold behind `with_row_length` over the unrolled lengths `Ns`.
template <class F, int... Ns>
decltype(auto) with_row_length(NonzeroIndex n, F& f, std::integer_sequence<int, Ns...>) {
  using Result = decltype(f(std::integral_constant<int, 0>{}));
  if constexpr (std::is_void_v<Result>) {
    if (!((n == Ns && (f(std::integral_constant<int, Ns>{}), true)) || ...))
      f(std::integral_constant<int, 0>{});
  } else {
    Result result{};
    const bool unrolled =
        ((n == Ns && (result = f(std::integral_constant<int, Ns>{}), true)) || ...);
    return unrolled ? result : f(std::integral_constant<int, 0>{});
  }
}
}  // namespace detail

/// Calls `f(std::integral_constant<int, N>{})` with N = n when rows of n nonzeros have an
/// unrolled kernel (2–6, 8, 12 and 16: the common models), else with N = 0, the general kernel;
/// returns what `f` returns. The kernels of the sweeps and of policy evaluation take N as a
/// template parameter: with N > 0 row k's nonzeros start at k·N and the inner product's trip
/// count is a constant.
template <class F>
decltype(auto) with_row_length(NonzeroIndex n, F&& f) {
  return detail::with_row_length(n, f, std::integer_sequence<int, 2, 3, 4, 5, 6, 8, 12, 16>{});
}

}  // namespace mdp
