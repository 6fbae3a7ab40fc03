#pragma once
/// @file
/// Value vectors backed by transparent huge pages, for the vectors a sweep gathers from.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mdp {

/// `n` copies of `value` in a `std::vector` whose storage the kernel is asked to back with
/// transparent huge pages (2 MB) when it is large.
///
/// Why: a Bellman sweep over a model with scattered successors reads the value vector at random.
/// With 4 KB pages an 8 MB vector spans 2048 pages, more than the TLB holds, so most gathers
/// add a page walk to their cache miss; with 2 MB pages the whole vector needs four TLB entries.
/// The advice is given before the first write (reserve, advise, then fill), since pages already
/// touched stay small. It is only a hint: where THP is off or `madvise` fails, this is an
/// ordinary vector. The contents are the same either way.
inline std::vector<double> huge_page_vector(std::size_t n, double value) {
  std::vector<double> v;
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (n * sizeof(double) >= 2 * kHuge) {
    const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t end = (begin + n * sizeof(double)) & ~(kHuge - 1);
    if (end > first) madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);
  }
#endif
  v.assign(n, value);
  return v;
}

}  // namespace mdp
