#pragma once
/// @file
/// Storage backed by transparent huge pages: the value vectors a sweep gathers from, the
/// learners' tables and the sampler's alias slots.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mdp {

/// The size of a transparent huge page on x86-64 Linux.
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// At least `bytes` of storage aligned to `kHugePageBytes`, rounded up to whole huge pages and
/// advised to THP before anything is written to it (pages already touched stay small); release
/// it with `std::free`. The advice is only a hint: where THP is off or `madvise` fails, this is
/// ordinary memory. Throws `std::bad_alloc` when memory runs out.
inline void* allocate_huge_pages(std::size_t bytes) {
  const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* p = std::aligned_alloc(kHugePageBytes, rounded);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure only costs speed
#endif
  return p;
}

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
  constexpr std::uintptr_t kHuge = kHugePageBytes;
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

/// A `std::allocator` replacement that puts large arrays (2 MB and more) on transparent huge
/// pages: the storage is aligned to 2 MB, rounded up to whole huge pages and advised to THP
/// before anything is written to it. Smaller arrays come from `operator new` as usual.
///
/// Why: the learners' tables are read at random, one line per step, and with 4 KB pages a few
/// MB of them (eight interleaved runs' Q tables on random 10^5: 25.6 MB) need more TLB entries
/// than the core has, so each miss also pays a page walk. `huge_page_vector` only advises the
/// 2 MB-aligned interior of an ordinary allocation, which for a 3.2 MB table is at most one
/// huge page; this allocator makes the whole table huge. Only a hint, as there: the contents and
/// every result are the same with THP off.
template <class T>
struct HugePageAllocator {
  using value_type = T;  ///< the element type
  /// Arrays of at least this many bytes are placed on huge pages.
  static constexpr std::size_t kHuge = kHugePageBytes;

  /// A stateless allocator.
  HugePageAllocator() noexcept = default;
  /// Rebinding copy (every instance is interchangeable).
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  /// Storage for `n` objects: 2 MB-aligned, rounded up to whole huge pages and advised to THP
  /// when it is at least `kHuge` bytes; from `operator new` otherwise. Throws
  /// `std::bad_array_new_length` when `n` objects cannot be addressed, `std::bad_alloc` when
  /// memory runs out.
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHuge) return static_cast<T*>(::operator new(bytes));
    return static_cast<T*>(allocate_huge_pages(bytes));
  }
  /// Returns storage from `allocate(n)`.
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHuge)
      ::operator delete(p);
    else
      std::free(p);
  }
  /// Always equal: storage from one instance can be freed by any other.
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

/// A vector whose storage is on huge pages when it is large (see `HugePageAllocator`).
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace mdp
