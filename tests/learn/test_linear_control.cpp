// Linear control learners: with one-hot features over the states of a finite problem they are
// the tabular learners — the same actions, returns and action values, draw for draw — and with
// tile coding semi-gradient Sarsa learns mountain car.

#include <catch2/catch.hpp>

#include <memory>

#include "learn/problems.hpp"
#include "mdp/env/indexed_vector_environment.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/vector_run.hpp"
#include "mdp/learn/learner.hpp"
#include "mdp/learn/linear_control.hpp"
#include "mdp/learn/vector_catalogue.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/mountain_car.hpp"

namespace {

struct Pair {
  const char* tabular;
  const char* linear;
};

// Trains the tabular learner and its linear counterpart with one-hot features side by side on
// the same stream and returns the largest difference of any action value after any episode
// (and checks that every episode has the same length and return).
double max_difference(const mdp::Mdp& m, Pair p, const mdp::ParameterValues& extra, int n,
                      double lambda, int episodes) {
  mdp::MdpEnvironment tab(std::make_shared<const mdp::MdpSampler>(m), 1000);
  mdp::IndexedVectorEnvironment vec(tab);
  mdp::LearnerConfig config;
  config.algorithm = p.tabular;
  config.alpha = mdp::StepSize::constant(0.4);
  config.exploration = mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(0.2));
  config.n = n;
  config.lambda = lambda;
  auto tl = mdp::make_learner(config, tab);
  mdp::ParameterValues values{{"features", "onehot:bins=" + std::to_string(m.num_states())},
                              {"alpha", "0.4"},
                              {"epsilon", "0.2"}};
  for (const auto& [k, v] : extra) values[k] = v;
  mdp::Rng init(0, 0);
  auto vl = mdp::make_vector_learner(mdp::vector_algorithm_info(p.linear), vec, values, init);
  mdp::Rng a(7, 0), b(7, 0);
  double worst = 0.0;
  const mdp::ActionLayout layout(tab);
  std::vector<double> q(static_cast<std::size_t>(vec.num_actions()));
  for (int e = 0; e < episodes; ++e) {
    const mdp::EpisodeStats es = mdp::run_episode(*tl, tab, a, 0);
    const mdp::VectorEpisodeStats ev = mdp::run_vector_episode(*vl, vec, b, 0);
    REQUIRE(es.length == ev.length);
    REQUIRE(es.total_reward == ev.total_reward);
    const std::vector<double> tq = tl->action_values();
    for (mdp::StateIndex s = 0; s < layout.num_states(); ++s) {
      if (layout.size(s) == 0) continue;
      const double obs[] = {static_cast<double>(s)};
      vl->action_values(obs, q);
      for (int k = 0; k < layout.size(s); ++k)
        worst = std::max(worst, std::abs(tq[layout.begin(s) + k] - q[k]));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("one-hot linear control is tabular control, draw for draw", "[learn][linear]") {
  // Same stream, same ε-greedy draws, same arithmetic (q = 0 + 1·w, w += α·1·δ·1): the values
  // agree exactly, not merely statistically, on the cliff (deterministic) and on a stochastic
  // gridworld (slips drawn from the shared stream).
  for (const mdp::Mdp& m : {mdptest::problem("cliff-walk"), mdptest::stochastic_grid()}) {
    CHECK(max_difference(m, {"sarsa", "sarsa-linear"}, {}, 1, 0.0, 60) == 0.0);
    CHECK(max_difference(m, {"q-learning", "q-learning-linear"}, {}, 1, 0.0, 60) == 0.0);
    CHECK(max_difference(m, {"sarsa-n", "sarsa-n-linear"}, {{"n", "3"}}, 3, 0.0, 60) == 0.0);
  }
}

TEST_CASE("vector learners refuse settings they do not read", "[learn][linear]") {
  mdp::problems::MountainCarTask car;
  mdp::Rng rng(0, 0);
  const auto& info = mdp::vector_algorithm_info("sarsa-linear");
  CHECK_THROWS_WITH(mdp::make_vector_learner(info, car, {{"lambda", "0.9"}}, rng),
                    Catch::Contains("lambda") && Catch::Contains("alpha"));
  CHECK_THROWS_WITH(mdp::vector_algorithm_info("sarsa-deep"),
                    Catch::Contains("sarsa-deep") && Catch::Contains("true-online-sarsa"));
  CHECK_THROWS_AS(mdp::make_vector_learner(info, car, {{"epsilon", "2"}}, rng),
                  mdp::InvalidArgument);
}

TEST_CASE("semi-gradient Sarsa with tile coding learns mountain car", "[learn][linear]") {
  // S&B Figure 10.2: with 8 tilings, α = 0.5/8 and ε = 0, episodes fall from about a thousand
  // steps to roughly 200 or fewer within 50 episodes (the book's curve at episode 50 is
  // ≈ 200–250 steps averaged over 100 runs). Over 3 runs the mean of episodes 41–50 varies by
  // a few tens of steps; 400 is a bound that a learner that does not learn (≥ 1000 steps) or
  // one with a broken update cannot meet, and the first episode must be long (> 300 steps:
  // the book's first episodes exceed 500).
  mdp::problems::MountainCarTask car(1.0, 10000);
  mdp::VectorRunOptions o;
  o.runs = 3;
  o.seed = 1;
  o.episodes = 50;
  o.eval_episodes = 0;
  const auto r = mdp::run_vector_experiment(car, mdp::vector_algorithm_info("sarsa-linear"),
                                            {{"alpha", "0.5"}, {"epsilon", "0"}}, o);
  const auto len = r.mean_episode_length();
  REQUIRE(len.size() == 50);
  double late = 0.0;
  for (int e = 40; e < 50; ++e) late += len[e] / 10.0;
  CHECK(len[0] > 300.0);
  CHECK(late < 400.0);
  // Results do not depend on the thread count.
  o.threads = 1;
  const auto r1 = mdp::run_vector_experiment(car, mdp::vector_algorithm_info("sarsa-linear"),
                                             {{"alpha", "0.5"}, {"epsilon", "0"}}, o);
  CHECK(r1.mean_episode_length() == len);
}
