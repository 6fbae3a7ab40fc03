// Watkins Q(lambda) trained on the pendulum simulator.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "mdp/lab/pendulum_qlambda.hpp"
#include "mdp/learn/learner.hpp"
#include "mdp/problems/pendulum_environment.hpp"

using namespace mdp::problems;
using namespace mdp::lab;

TEST_CASE("Q(lambda) on the simulator learns to balance for 300 s", "[problems][pendulum][slow]") {
  // Notes §5: Watkins Q(λ = 0.9), α 0.1, ε 0.1, Q0 = 0, quad reward, scored every 25 episodes
  // on 100 starts for 10 s: median 1362 episodes (1225–1625 over 6 learners) to ≥ 95 %, final
  // 300-s success 99–100 %. One seed here, with the bar confirmed by 100 flights of 300 s,
  // inside a budget of 3000 episodes; fewer than 300 episodes would beat the notes' model-based
  // learner (375) and signal a broken scorer rather than a fast learner.
  QLambdaOptions o;
  o.seed = 1;
  const QLambdaResult r = train_q_lambda(PendulumTask::balance(), o);
  INFO("episodes " << r.episodes_to_target << ", transitions " << r.transitions_to_target
                   << ", final " << r.flight.success_rate);
  REQUIRE(r.reached);
  CHECK(r.flight.success_rate >= 0.95);
  CHECK(r.flight.flights == 100);
  CHECK(r.flight.steps == 3000);
  CHECK(r.episodes_to_target >= 300);
  CHECK(r.episodes_to_target <= 3000);
  CHECK(r.transitions == r.transitions_to_target);
  CHECK(r.curve.size() == static_cast<std::size_t>(r.episodes / 25));
  CHECK(r.evaluation_transitions > 0);
  // Deterministic given the seed (checked on a short budget).
  o.max_episodes = 200;
  const QLambdaResult a = train_q_lambda(PendulumTask::balance(), o);
  const QLambdaResult b = train_q_lambda(PendulumTask::balance(), o);
  CHECK(a.transitions == b.transitions);
  CHECK(a.flight.steps_up == b.flight.steps_up);
  CHECK(a.transitions == r.curve[7].transitions);  // the same first 200 episodes
}
