// The replay memory: ring-buffer overwriting, gathering, and uniform sampling.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mdp/approx/replay_memory.hpp"
#include "mdp/model/error.hpp"

TEST_CASE("replay memory keeps the last N transitions and gathers them column-wise",
          "[approx][replay]") {
  mdp::ReplayMemory memory(3, 2);
  for (int k = 0; k < 5; ++k) {
    const std::vector<double> s{double(k), -double(k)}, s2{double(k) + 0.5, 0.0};
    memory.add(s, k % 2, 10.0 * k, s2, k == 4);
  }
  CHECK(memory.size() == 3);
  CHECK(memory.added() == 5);
  // Slots 0, 1, 2 now hold transitions 3, 4, 2 (3 and 4 overwrote 0 and 1).
  const std::vector<std::int64_t> slots{0, 1, 2};
  mdp::ReplayBatch b;
  memory.gather(slots, b);
  CHECK(b.states(0, 0) == 3.0);
  CHECK(b.states(1, 1) == -4.0);
  CHECK(b.next_states(0, 2) == 2.5);
  CHECK(b.actions == std::vector<int>{1, 0, 0});
  CHECK(b.rewards[1] == 40.0);
  CHECK(b.continues[1] == 0.0);
  CHECK(b.continues[0] == 1.0);
  const std::vector<double> wrong{1.0};
  CHECK_THROWS_AS(memory.add(wrong, 0, 0, wrong, false), mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::ReplayMemory(0, 2), mdp::InvalidArgument);
  mdp::Rng rng(1);
  CHECK_THROWS_AS(mdp::ReplayMemory(4, 1).sample_indices(1, rng), mdp::InvalidArgument);
}

TEST_CASE("replay memory samples slots uniformly", "[approx][replay]") {
  // 10 slots, 20,000 draws: each count is Binomial(20000, 0.1), sd = √1800 ≈ 42.4; 5 sd
  // (212) bounds all ten counts with probability > 1 − 10⁻⁵ for a uniform sampler, while a
  // sampler that skipped a slot or favoured the newest would be off by ~2000.
  mdp::ReplayMemory memory(10, 1);
  for (int k = 0; k < 10; ++k) {
    const std::vector<double> s{double(k)};
    memory.add(s, 0, 0.0, s, false);
  }
  mdp::Rng rng(42);
  std::vector<int> counts(10, 0);
  for (const auto slot : memory.sample_indices(20000, rng))
    ++counts[static_cast<std::size_t>(slot)];
  for (const int c : counts) CHECK(std::abs(c - 2000) < 212);
}
