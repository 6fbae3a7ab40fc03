// The sweep kernels' performance devices must not change a single bit: row_dot's prefetch and
// huge_page_vector's page advice are hints only.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "mdp/solve/row_dot.hpp"
#include "mdp/util/huge_pages.hpp"
#include "mdp/util/random.hpp"

using namespace mdp;

TEST_CASE("row_dot sums each row exactly as a plain loop does", "[solve][kernels]") {
  // Rows of every length from 0 to 40 over a vector of 1000 states, the last rows ending at the
  // model's last nonzero (where the prefetch index must be clamped, not run past the end).
  Rng rng(17);
  std::vector<NonzeroIndex> begin{0};
  std::vector<StateIndex> next;
  std::vector<double> prob, x(1000);
  for (double& xi : x) xi = rng.uniform(-50.0, 50.0);
  for (int len = 0; len <= 40; ++len) {
    for (int i = 0; i < len; ++i) {
      next.push_back(static_cast<StateIndex>(rng.below(x.size())));
      prob.push_back(rng.uniform());
    }
    begin.push_back(static_cast<NonzeroIndex>(next.size()));
  }
  const NonzeroIndex last = static_cast<NonzeroIndex>(next.size()) - 1;
  for (std::size_t k = 0; k + 1 < begin.size(); ++k) {
    double plain = 0.0;
    for (NonzeroIndex j = begin[k]; j < begin[k + 1]; ++j) plain += prob[j] * x[next[j]];
    const double fast = row_dot(prob.data(), next.data(), x.data(), begin[k], begin[k + 1], last);
    CHECK(std::memcmp(&plain, &fast, sizeof plain) == 0);
  }
}

TEST_CASE("huge_page_vector holds n copies of the value at every size", "[solve][kernels]") {
  // Below the advice threshold, just above it, and well above it (where the 2 MB-aligned
  // interior is advised before the first write).
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{1000},
                        (std::size_t{4} << 20) / sizeof(double) + 3, std::size_t{3'000'001}}) {
    const std::vector<double> v = huge_page_vector(n, -2.5);
    REQUIRE(v.size() == n);
    std::size_t wrong = 0;
    for (double x : v) wrong += x != -2.5;
    CHECK(wrong == 0);
  }
}
