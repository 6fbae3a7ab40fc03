// The max-bias learner environment with rewards drawn from the true N(−0.1, 1).

#include <catch2/catch.hpp>

#include <cmath>

#include "mdp/model/mdp.hpp"
#include "mdp/problems/max_bias.hpp"

TEST_CASE("max-bias: B's rewards drawn from N(-0.1, 1), the model keeps the mean",
          "[problems][max-bias]") {
  mdp::problems::MaxBiasNormalEnvironment env;
  REQUIRE(env.model() != nullptr);
  // The exact model: B's every action pays exactly its expectation −0.1.
  const mdp::Mdp& m = *env.model();
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    if (m.state_names()[s] == "B")
      for (auto k = m.row_begin(s); k < m.row_end(s); ++k)
        CHECK(m.expected_rewards()[k] == Approx(-0.1));
  // 40 000 draws: the sample mean has standard error 0.005 and the sample variance 0.007;
  // ±0.025 and ±0.05 are 5 and 7 standard errors. What tells the normal from the 7-point
  // Gauss–Hermite law (which has the same moments up to the 13th) is the tail: a normal lands
  // beyond 3.75σ with probability 1.8e-4 (7 expected here), the 7-point law never.
  mdp::Rng rng(5, 0);
  double sum = 0, sq = 0;
  int tail = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    REQUIRE(env.reset(rng) == 0);          // A
    mdp::StepResult r = env.step(0, rng);  // left → B, reward 0
    CHECK(r.reward == 0.0);
    r = env.step(static_cast<int>(rng.below(10)), rng);
    REQUIRE(r.terminated);
    sum += r.reward;
    sq += r.reward * r.reward;
    tail += std::abs(r.reward + 0.1) > 3.75;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  CHECK(mean == Approx(-0.1).margin(0.025));
  CHECK(var == Approx(1.0).margin(0.05));
  CHECK(tail >= 1);  // P(none of 40 000 beyond 3.75σ) = e^{−7} ≈ 0.001 for a true normal
}
