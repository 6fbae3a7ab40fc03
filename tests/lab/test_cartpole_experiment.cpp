// The cart-pole study: tabular Q-learning with GLIE and optimistic initial values.
#include <catch2/catch.hpp>

#include <cmath>

#include "mdp/lab/cartpole_experiment.hpp"
#include "mdp/problems/cartpole.hpp"
#include "mdp/problems/cartpole_environment.hpp"

using namespace mdp::problems;
using namespace mdp::lab;

TEST_CASE("cartpole experiment: optimism and GLIE beat zero-initialised constant epsilon",
          "[problems][cartpole][slow]") {
  // 4 configurations × 12 runs × 600 episodes. At 1000 episodes and 20 runs the default
  // experiment gives last-window returns 100 ± 12 (constant ε, Q0 = 0), 169 ± 4 (constant ε,
  // optimistic), 123 ± 6 (GLIE, 0), 177 ± 2 (GLIE, optimistic). The optimistic-vs-zero gap is
  // many confidence half-widths wide, so it must show at 600 episodes too; the GLIE-vs-constant
  // gap at Q0 = 0 is not, and is not asserted.
  CartPoleExperimentOptions o;
  o.runs = 12;
  o.episodes = 600;
  o.greedy_episodes = 5;
  const auto r = run_cartpole_experiment(o);
  REQUIRE(r.configs.size() == 4);
  CHECK_FALSE(r.partial);
  for (const auto& c : r.configs) {
    INFO(c.label << ": " << c.final_return << " ± " << c.final_return_ci);
    CHECK(c.mean_return.size() == 600);
    CHECK(c.moving_average.size() == 600);
    CHECK(c.final_return > 20.0);  // better than random after training
    CHECK(c.final_return <= 200.0);
  }
  const auto& zero_const = r.configs[0];
  const auto& opt_const = r.configs[1];
  const auto& zero_glie = r.configs[2];
  const auto& opt_glie = r.configs[3];
  CHECK(opt_const.final_return - zero_const.final_return >
        opt_const.final_return_ci + zero_const.final_return_ci);
  CHECK(opt_glie.final_return - zero_glie.final_return >
        opt_glie.final_return_ci + zero_glie.final_return_ci);
  CHECK(opt_const.initial_value == Approx(100.0));
  // Results do not depend on the thread count.
  o.runs = 3;
  o.episodes = 50;
  o.threads = 1;
  const auto one = run_cartpole_experiment(o);
  o.threads = 2;
  const auto two = run_cartpole_experiment(o);
  for (std::size_t c = 0; c < 4; ++c)
    CHECK(one.configs[c].mean_return == two.configs[c].mean_return);
}
