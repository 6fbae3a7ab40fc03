// The one-hot view of a finite environment, and the over-estimation measure against returns
// computed by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/env/one_hot_environment.hpp"
#include "mdp/experiment/overestimation.hpp"
#include "mdp/problems/max_bias.hpp"
#include "support/chain_vector_environment.hpp"

namespace {

// A fixed Q-function: q̂(s, ·) = (0.2, 1.0) everywhere, so the greedy action is always 1.
class OverFixedLearner final : public mdp::VectorLearner {
 public:
  std::string algorithm() const override { return "fixed"; }
  void start_episode(std::span<const double>) override {}
  int act(mdp::Rng&) override { return 1; }
  void observe(const mdp::VectorTransition&, mdp::Rng&) override {}
  void end_episode() override {}
  void action_values(std::span<const double>, std::span<double> q) const override {
    q[0] = 0.2;
    q[1] = 1.0;
  }
  int num_actions() const noexcept override { return 2; }
};

}  // namespace

TEST_CASE("one-hot view of max-bias encodes states and maps actions mod the state's count",
          "[approx][one-hot]") {
  const mdp::Mdp m = mdp::problems::max_bias({});
  const mdp::MdpEnvironment base(m);
  mdp::OneHotEnvironment view(base);
  CHECK(view.num_actions() == 10);
  CHECK(view.observation_size() == static_cast<int>(m.num_states()));
  mdp::Rng rng(1);
  const auto s0 = view.reset(rng);
  const auto a = *m.find_state("A"), b = *m.find_state("B");
  CHECK(s0[static_cast<std::size_t>(a)] == 1.0);
  CHECK(std::count(s0.begin(), s0.end(), 0.0) == static_cast<long>(s0.size()) - 1);
  CHECK(view.position(a, 7) == 1);  // odd: right
  CHECK(view.position(a, 4) == 0);  // even: left
  CHECK(view.position(b, 7) == 7);
  const mdp::VectorStepResult r = view.step(4, rng);  // left: to B, reward 0
  CHECK_FALSE(r.terminated);
  CHECK(r.reward == 0.0);
  CHECK(view.observation()[static_cast<std::size_t>(b)] == 1.0);
  CHECK(view.step(3, rng).terminated);
  view.reset(rng);
  CHECK(view.step(9, rng).terminated);  // right from A ends the episode
}

TEST_CASE("over-estimation is the predicted start value minus the greedy return",
          "[approx][overestimation]") {
  // Chain of 4 with γ = 0.9: going right from state 0 reaches the end on the 3rd step, so the
  // greedy return is γ² = 0.81 from every start; the fixed learner predicts max(0.2, 1) = 1.
  mdp::test::ChainVectorEnvironment env(4, 0.9, 2);
  const OverFixedLearner learner;
  mdp::Rng rng(5);
  const mdp::OverestimationMeasure m = mdp::measure_overestimation(learner, env, 0.9, 3, rng);
  CHECK(m.predicted == Approx(1.0));
  CHECK(m.obtained == Approx(0.81));
  CHECK(m.bias == Approx(0.19));
  CHECK(m.mean_length == Approx(3.0));  // the step limit of 2 was lifted for the rollout
  CHECK(env.max_episode_steps() == 2);  // and restored
}
