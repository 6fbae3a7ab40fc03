#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mdp/util/random.hpp"

using mdp::Rng;

TEST_CASE("xoshiro256++ follows the reference recurrence", "[util][rng]") {
  // From the state {1, 2, 3, 4} the reference C code (xoshiro256plusplus.c) gives
  // rotl(1 + 4, 23) + 1 = 41943041 first; the next two values follow the same recurrence by hand.
  Rng r = Rng::from_state(1, 2, 3, 4);
  CHECK(r() == 41943041ULL);
  CHECK(r() == 58720359ULL);
  CHECK(r() == 3588806011781223ULL);
}

TEST_CASE("streams of one seed are distinct and reproducible", "[util][rng]") {
  Rng a(42, 0), b(42, 0), c(42, 1), d(43, 0);
  const auto x = a();
  CHECK(x == b());
  CHECK(x != c());
  CHECK(x != d());
}

TEST_CASE("uniform and below have the right moments", "[util][rng]") {
  Rng r(7);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  std::vector<int> counts(6, 0);
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u, sum2 += u * u;
    ++counts[r.below(6)];
  }
  // Mean 1/2 with standard error sqrt(1/12/n) = 6.5e-4: 5 sigma is 3.2e-3.
  CHECK(std::abs(sum / n - 0.5) < 3.2e-3);
  CHECK(std::abs(sum2 / n - 1.0 / 3.0) < 3.2e-3);
  // Each face has probability 1/6: standard error sqrt(p(1-p)/n) = 8.3e-4; 5 sigma = 4.2e-3.
  for (int c : counts) CHECK(std::abs(c / double(n) - 1.0 / 6.0) < 4.2e-3);
}

TEST_CASE("normal draws have mean 0 and variance 1", "[util][rng]") {
  Rng r(11);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    sum += z, sum2 += z * z;
  }
  // Standard errors: mean 1/sqrt(n) = 2.2e-3, variance sqrt(2/n) = 3.2e-3; 5 sigma bounds.
  CHECK(std::abs(sum / n) < 0.011);
  CHECK(std::abs(sum2 / n - 1.0) < 0.016);
}

TEST_CASE("peek tells the next draw without advancing the generator", "[util][rng]") {
  // The interleaved runs prefetch the alias slot a step will read from peek(): a wrong value
  // would only waste the prefetch, so nothing else would catch it.
  Rng r(5, 2), copy(5, 2);
  for (int i = 0; i < 1000; ++i) {
    const auto seen = r.peek();
    CHECK(r.peek() == seen);  // peeking twice changes nothing
    CHECK(r() == seen);
    CHECK(copy() == seen);  // and the stream is the one without peeks
  }
}
