#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <string>

#include "mdp/util/huge_pages.hpp"

namespace {

constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;

bool huge_aligned(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % kHuge == 0;
}

}  // namespace

TEST_CASE("HugePageVector puts large arrays on 2 MB boundaries and keeps small ones ordinary",
          "[util]") {
  // 3.2 MB, the Q table of random 10^5 x 4: the whole array starts on a huge-page boundary, so
  // it can be backed by two huge pages (huge_page_vector could advise at most one of them).
  mdp::HugePageVector<double> q(400000, 1.5);
  CHECK(huge_aligned(q.data()));
  CHECK(q.size() == 400000);
  CHECK(q.front() == 1.5);
  CHECK(q.back() == 1.5);
  // Growing reallocates through the same allocator and keeps the contents.
  std::iota(q.begin(), q.end(), 0.0);
  q.resize(700000, -1.0);
  CHECK(huge_aligned(q.data()));
  CHECK(q[399999] == 399999.0);
  CHECK(q[400000] == -1.0);
  // Copies (Double Q-learning's second table) use the allocator too.
  const mdp::HugePageVector<double> copy = q;
  CHECK(huge_aligned(copy.data()));
  CHECK(copy == q);

  // Below one huge page: an ordinary allocation (rounding 1 kB up to 2 MB would waste memory).
  mdp::HugePageVector<double> small(128, 2.0);
  CHECK(small.size() == 128);
  CHECK(small[127] == 2.0);
  mdp::HugePageVector<double> empty;
  empty.push_back(3.0);
  CHECK(empty.front() == 3.0);
}

TEST_CASE("HugePageVector refuses an impossible size with an exception, not a crash", "[util]") {
  mdp::HugePageAllocator<double> a;
  CHECK_THROWS_AS(a.allocate(static_cast<std::size_t>(-1) / 4), std::bad_array_new_length);
}
