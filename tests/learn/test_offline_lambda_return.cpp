// The offline λ-return algorithm (S&B §12.1) against its definition: the λ-return as the
// weighted sum of n-step returns (eq. 12.2, 12.3) computed by brute force, its special cases
// λ = 0 (offline TD(0)) and λ = 1 (constant-α Monte Carlo), and convergence on the random walk.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/env/trajectory_environment.hpp"
#include "mdp/learn/learner.hpp"
#include "mdp/model/policy.hpp"

namespace {

mdp::LearnerConfig config(const std::string& algo, const mdp::Environment& env, double alpha,
                          double lambda) {
  mdp::LearnerConfig c;
  c.algorithm = algo;
  c.alpha = mdp::StepSize::constant(alpha);
  c.lambda = lambda;
  c.policy.assign(static_cast<std::size_t>(mdp::ActionLayout(env).num_slots()), 1.0);
  return c;
}

// One episode of the offline λ-return algorithm by the book's definition: every n-step return
// G_{t:t+n} = R_{t+1} + … + γ^{n−1}R_{t+n} + γ^n V(S_{t+n}) from the values V0 the episode
// started with, G^λ_t = (1−λ) Σ_{n=1}^{T−t−1} λ^{n−1} G_{t:t+n} + λ^{T−t−1} G_t (eq. 12.3), then
// V(S_t) ← V(S_t) + α[G^λ_t − V(S_t)] for t = 0 … T−1 (eq. 12.4).
void brute_force_episode(std::vector<double>& v, const std::vector<int>& s,
                         const std::vector<double>& r, double alpha, double lambda, double gamma) {
  const std::vector<double> v0 = v;
  const int T = static_cast<int>(r.size());
  std::vector<double> target(static_cast<std::size_t>(T));
  for (int t = 0; t < T; ++t) {
    auto n_step = [&](int n) {  // G_{t:t+n}, the full return when t + n ≥ T
      double g = 0.0, d = 1.0;
      for (int i = t; i < std::min(t + n, T); ++i)
        g += d * r[static_cast<std::size_t>(i)], d *= gamma;
      if (t + n < T) g += d * v0[static_cast<std::size_t>(s[static_cast<std::size_t>(t + n)])];
      return g;
    };
    double g = 0.0;
    for (int n = 1; n <= T - t - 1; ++n) g += (1 - lambda) * std::pow(lambda, n - 1) * n_step(n);
    g += std::pow(lambda, T - t - 1) * n_step(T - t);
    target[static_cast<std::size_t>(t)] = g;
  }
  for (int t = 0; t < T; ++t) {
    double& x = v[static_cast<std::size_t>(s[static_cast<std::size_t>(t)])];
    x += alpha * (target[static_cast<std::size_t>(t)] - x);
  }
}

}  // namespace

TEST_CASE("the offline lambda-return algorithm performs the updates of its definition",
          "[learn][lambda-return]") {
  // Two episodes with revisits, so that the second uses the values the first left; γ = 0.9.
  const double alpha = 0.3, gamma = 0.9;
  const std::vector<std::string> episodes{"A,1,B,-2,A,0,C,3", "B,1,C,0,B,2,A,-1,C,5"};
  for (double lambda : {0.0, 0.5, 0.9, 1.0}) {
    INFO("λ = " << lambda);
    auto env = mdp::TrajectoryEnvironment::parse(episodes, gamma);
    auto learner = mdp::make_learner(config("offline-lambda-return", env, alpha, lambda), env);
    std::vector<int> updates;
    learner->set_update_observer([&](const mdp::UpdateRecord& u) { updates.push_back(u.state); });
    mdp::Rng rng(0);
    std::vector<double> v(4, 0.0);  // A, B, C, terminal
    const std::vector<std::vector<int>> states{{0, 1, 0, 2}, {1, 2, 1, 0, 2}};
    const std::vector<std::vector<double>> rewards{{1, -2, 0, 3}, {1, 0, 2, -1, 5}};
    for (int e = 0; e < 2; ++e) {
      run_episode(*learner, env, rng);
      brute_force_episode(v, states[static_cast<std::size_t>(e)],
                          rewards[static_cast<std::size_t>(e)], alpha, lambda, gamma);
      const auto got = learner->state_values();
      for (int s = 0; s < 3; ++s)
        CHECK(got[static_cast<std::size_t>(s)] ==
              Approx(v[static_cast<std::size_t>(s)]).margin(1e-14));
    }
    // The updates come at the end of each episode, in time order (eq. 12.4).
    CHECK(updates == std::vector<int>{0, 1, 0, 2, 1, 2, 1, 0, 2});
  }
}

TEST_CASE("the offline lambda-return algorithm is offline TD(0) at 0 and constant-alpha MC at 1",
          "[learn][lambda-return]") {
  // Without revisits the order of the updates does not matter, so λ = 1 is constant-α MC
  // exactly; λ = 0 bootstraps from the episode's starting values (0 here): V(S_t) = α R_{t+1}.
  const std::vector<std::string> episodes{"A,1,B,2,C,4"};
  auto env1 = mdp::TrajectoryEnvironment::parse(episodes, 0.5);
  auto env2 = mdp::TrajectoryEnvironment::parse(episodes, 0.5);
  auto lr = mdp::make_learner(config("offline-lambda-return", env1, 0.5, 1.0), env1);
  auto mc = mdp::make_learner(config("mc-constant-alpha", env2, 0.5, 0.9), env2);
  mdp::Rng r1(0), r2(0);
  run_episode(*lr, env1, r1);
  run_episode(*mc, env2, r2);
  CHECK(lr->state_values() == mc->state_values());
  // G_0 = 1 + 0.5·2 + 0.25·4 = 3, G_1 = 2 + 0.5·4 = 4, G_2 = 4, times α = 0.5.
  CHECK(lr->state_values() == std::vector<double>{1.5, 2.0, 2.0, 0.0});

  auto env3 = mdp::TrajectoryEnvironment::parse(episodes, 0.5);
  auto td = mdp::make_learner(config("offline-lambda-return", env3, 0.5, 0.0), env3);
  mdp::Rng r3(0);
  run_episode(*td, env3, r3);
  CHECK(td->state_values() == std::vector<double>{0.5, 1.0, 2.0, 0.0});
}

TEST_CASE("the offline lambda-return algorithm learns the 19-state walk's true values",
          "[learn][lambda-return]") {
  // Example 7.1: true values (k − 10)/10. With α = 0.01 and 3000 episodes the stationary noise
  // of each estimate is about √(α/2 · Var(G^λ)) ≤ √(0.005) ≈ 0.07 in the worst state, so its
  // mean over 8 runs is within 0.05 of the truth with a wide margin (> 2 SE), bias included
  // (the initial error 0.9 decays as (1 − α)^(visits), visits ≥ 300 per state).
  const mdp::Mdp m = mdptest::problem("random-walk:states=19");
  mdp::MdpEnvironment env(m);
  mdp::LearnerConfig c;
  c.algorithm = "offline-lambda-return";
  c.alpha = mdp::StepSize::constant(0.01);
  c.lambda = 0.8;
  c.policy = mdp::uniform_policy(m);
  std::vector<double> mean(static_cast<std::size_t>(m.num_states()), 0.0);
  for (int run = 0; run < 8; ++run) {
    auto l = mdp::make_learner(c, env);
    mdp::Rng rng(7, static_cast<std::uint64_t>(run));
    for (int e = 0; e < 3000; ++e) run_episode(*l, env, rng);
    const auto v = l->state_values();
    for (std::size_t s = 0; s < v.size(); ++s) mean[s] += v[s] / 8;
  }
  for (mdp::StateIndex s = 1; s <= 19; ++s) {
    INFO(m.state_name(s));
    CHECK(mean[static_cast<std::size_t>(s)] == Approx((s - 10) / 10.0).margin(0.05));
  }
}
