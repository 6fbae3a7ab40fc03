// Learner updates checked exactly on given experience: the textbook's worked numbers, a
// brute-force forward view, and algorithms that must coincide in special cases.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/env/trajectory_environment.hpp"
#include "mdp/learn/learner.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/model/policy.hpp"

namespace {

mdp::LearnerConfig prediction_config(const std::string& algo, const mdp::Environment& env,
                                     double alpha = 0.5) {
  mdp::LearnerConfig c;
  c.algorithm = algo;
  c.alpha = mdp::StepSize::constant(alpha);
  c.policy.assign(static_cast<std::size_t>(mdp::ActionLayout(env).num_slots()), 1.0);
  return c;
}

}  // namespace

TEST_CASE("first-visit and every-visit Monte Carlo average the returns of the book's episode",
          "[learn][mc]") {
  // The episode A,-2,B,+3,A,-2,B,+3,A,-2 with γ = 1: the returns from each time are
  // t: 0  1  2  3  4      (states A B A B A)
  // G: 0  2 -1  1 -2
  // First visits: G(A) = 0 (t = 0), G(B) = 2 (t = 1). Every visit: A averages 0, −1, −2 = −1
  // and B averages 2, 1 = 1.5.
  auto env = mdp::TrajectoryEnvironment::parse({"A,-2,B,+3,A,-2,B,+3,A,-2"});
  REQUIRE(env.state_names() == std::vector<std::string>{"A", "B", "terminal"});
  mdp::Rng rng(0);
  auto first = mdp::make_learner(prediction_config("mc-first-visit", env), env);
  run_episode(*first, env, rng);
  CHECK(first->state_values() == std::vector<double>{0.0, 2.0, 0.0});

  auto env2 = mdp::TrajectoryEnvironment::parse({"A,-2,B,+3,A,-2,B,+3,A,-2"});
  auto every = mdp::make_learner(prediction_config("mc-every-visit", env2), env2);
  std::vector<mdp::UpdateRecord> updates;
  every->set_update_observer([&](const mdp::UpdateRecord& u) { updates.push_back(u); });
  run_episode(*every, env2, rng);
  CHECK(every->state_values()[0] == Approx(-1.0));
  CHECK(every->state_values()[1] == Approx(1.5));
  // The updates come backwards in time, with the sample-average step 1/N.
  REQUIRE(updates.size() == 5);
  CHECK(updates[0].step == 4);
  CHECK(updates[0].target == -2.0);
  CHECK(updates[2].step_size == Approx(0.5));

  // Constant-α MC (eq. 6.1) with α = 0.5 from 0, backwards: A: −2 → −1, then (−1 − (−1))/2 → −1,
  // then 0: −1 + 0.5·(0 + 1) = −0.5; B: 1 → 0.5, then 2: 0.5 + 0.75 = 1.25.
  auto env3 = mdp::TrajectoryEnvironment::parse({"A,-2,B,+3,A,-2,B,+3,A,-2"});
  auto constant = mdp::make_learner(prediction_config("mc-constant-alpha", env3), env3);
  run_episode(*constant, env3, rng);
  CHECK(constant->state_values()[0] == Approx(-0.5));
  CHECK(constant->state_values()[1] == Approx(1.25));
}

TEST_CASE("TD(0) performs the book's updates one transition at a time", "[learn][td]") {
  // Transitions A→A (+3), A→B (−2), B→terminal (+1), α = 0.5, γ = 1, from zero:
  // V(A) = 0 + 0.5·(3 + 0 − 0) = 1.5; V(A) = 1.5 + 0.5·(−2 + 0 − 1.5) = −0.25;
  // V(B) = 0 + 0.5·(1 + 0 − 0) = 0.5.
  auto env = mdp::TrajectoryEnvironment::parse({"A,+3,A,-2,B,+1"});
  auto td = mdp::make_learner(prediction_config("td0", env), env);
  std::vector<mdp::UpdateRecord> u;
  td->set_update_observer([&](const mdp::UpdateRecord& r) { u.push_back(r); });
  mdp::Rng rng(0);
  const auto stats = run_episode(*td, env, rng);
  CHECK(stats.length == 3);
  CHECK(stats.total_reward == 2.0);
  CHECK(stats.terminated);
  REQUIRE(u.size() == 3);
  CHECK(u[0].new_value == 1.5);
  CHECK(u[1].error == -3.5);
  CHECK(u[1].new_value == -0.25);
  CHECK(u[2].state == 1);
  CHECK(u[2].new_value == 0.5);
}

TEST_CASE("n-step TD uses the n-step return and truncates it at the end", "[learn][td]") {
  // A,1,B,2,C,4 (then terminal), n = 2, α = 1, γ = 0.5, from zero:
  // τ=0: G = 1 + 0.5·2 + 0.25·V(C)=0 → V(A) = 2;  τ=1: G = 2 + 0.5·4 = 4 → V(B) = 4;
  // τ=2: G = 4 → V(C) = 4.
  auto env = mdp::TrajectoryEnvironment::parse({"A,1,B,2,C,4"}, 0.5);
  auto c = prediction_config("td-n", env, 1.0);
  c.n = 2;
  auto td = mdp::make_learner(c, env);
  mdp::Rng rng(0);
  run_episode(*td, env, rng);
  CHECK(td->state_values() == std::vector<double>{2.0, 4.0, 4.0, 0.0});
  // A second pass now bootstraps: τ=0: G = 1 + 0.5·2 + 0.25·V(C)=4 → V(A) = 3.
  run_episode(*td, env, rng);
  CHECK(td->state_values()[0] == 3.0);
}

TEST_CASE("true online TD(lambda) equals the online lambda-return algorithm", "[learn][td]") {
  // The forward view of S&B §12.4 computed by brute force: at every horizon h the weights are
  // recomputed from the start of the episode towards the truncated λ-returns G^λ_{t:h}
  // (eq. 12.9), whose n-step returns bootstrap from the online weights w_{t+n−1}. True online
  // TD(λ) (§12.5) must produce exactly the same weights (van Seijen et al. 2016).
  const double alpha = 0.3, gamma = 0.9, lambda = 0.8;
  const std::vector<std::string> episodes{"A,1,B,0,A,-1,C,2,B,1", "C,0,C,3,A,-2", "B,5"};
  auto env = mdp::TrajectoryEnvironment::parse(episodes, gamma);
  auto c = prediction_config("true-online-td-lambda", env, alpha);
  c.lambda = lambda;
  auto learner = mdp::make_learner(c, env);

  std::vector<double> w(static_cast<std::size_t>(env.num_states()), 0.0);
  mdp::Rng rng(0);
  for (const auto& ep : env.episodes()) {
    const auto& S = ep.states;
    const auto& R = ep.rewards;  // R[t] is R_{t+1}
    const std::size_t T = S.size();
    std::vector<std::vector<double>> online{w};  // online[k] = w_k^k
    for (std::size_t h = 1; h <= T; ++h) {
      std::vector<double> x = online[0];
      for (std::size_t t = 0; t < h; ++t) {
        // G_{t:t+n}: bootstrap from V(S_{t+n}) under w_{t+n−1} unless t+n reaches T.
        auto n_step = [&](std::size_t n) {
          double g = 0.0, d = 1.0;
          for (std::size_t i = t; i < t + n && i < T; ++i) g += d * R[i], d *= gamma;
          if (t + n < T) g += d * online[t + n - 1][S[t + n]];
          return g;
        };
        double g = 0.0;
        for (std::size_t n = 1; n + t < h; ++n)
          g += (1 - lambda) * std::pow(lambda, static_cast<double>(n - 1)) * n_step(n);
        g += std::pow(lambda, static_cast<double>(h - t - 1)) * n_step(h - t);
        x[S[t]] += alpha * (g - x[S[t]]);
      }
      online.push_back(x);
    }
    w = online.back();
    run_episode(*learner, env, rng);
    const auto v = learner->state_values();
    for (std::size_t s = 0; s < w.size(); ++s) CHECK(v[s] == Approx(w[s]).margin(1e-12));
  }
}

TEST_CASE("the one-step special cases coincide exactly with the one-step methods", "[learn][td]") {
  // TD(λ) with λ = 0 and n-step TD with n = 1 are TD(0); n-step Sarsa with n = 1 and Sarsa(λ)
  // with λ = 0 are Sarsa. Each pair draws the same random numbers in the same order, so their
  // values must be identical, not merely close. Prediction on the random walk, control on the
  // stochastic gridworld (where actions differ).
  const mdp::Mdp m = mdptest::problem("random-walk:states=5");
  const mdp::Mdp grid = mdptest::stochastic_grid();
  mdp::MdpEnvironment walk_env(m, 1000), grid_env(grid, 1000);
  auto run = [&](mdp::LearnerConfig c) {
    const mdp::Environment& env = c.policy.empty() ? grid_env : walk_env;
    auto l = mdp::make_learner(c, env);
    auto e = env.clone();
    mdp::Rng rng(42);
    for (int i = 0; i < 200; ++i) run_episode(*l, *e, rng);
    return l->action_values().empty() ? l->state_values() : l->action_values();
  };
  mdp::LearnerConfig p;
  p.policy = mdp::uniform_policy(m);
  p.alpha = mdp::StepSize::constant(0.1);
  p.algorithm = "td0";
  const auto td0 = run(p);
  p.algorithm = "td-lambda";
  p.lambda = 0.0;
  CHECK(run(p) == td0);
  p.trace = mdp::TraceKind::replacing;
  CHECK(run(p) == td0);
  p.algorithm = "td-n";
  p.n = 1;
  CHECK(run(p) == td0);

  mdp::LearnerConfig q;
  q.alpha = mdp::StepSize::constant(0.2);
  q.algorithm = "sarsa";
  const auto sarsa = run(q);
  q.algorithm = "sarsa-n";
  q.n = 1;
  CHECK(run(q) == sarsa);
  q.algorithm = "sarsa-lambda";
  q.lambda = 0.0;
  CHECK(run(q) == sarsa);
}

TEST_CASE("Q-learning Sarsa and Expected Sarsa bootstrap from their own targets",
          "[learn][control]") {
  // One state with two actions: "stay" (reward 0, back to the state) and "exit" (reward 1,
  // terminal). α = 1, γ = 1, ε = 0.5, Q starts at 10 (optimistic). The first episode ends with
  // an exit, so the second starts from Q = {stay: 10, exit: 1}. If its first action is "stay",
  // the targets are: Q-learning max Q = 10; Expected Sarsa 0.5·(10 + 1)/2 + 0.5·10 = 7.75;
  // Sarsa Q(s, A') — 10 or 1 according to the action it takes next.
  mdp::MdpBuilder b;
  const auto s = b.add_state("s");
  const auto end = b.add_state("end");
  const auto stay = b.add_action("stay"), exit = b.add_action("exit");
  b.add_transition(s, stay, s, 1.0, 0.0);
  b.add_transition(s, exit, end, 1.0, 1.0);
  b.set_terminal(end);
  b.set_start_state(s);
  const mdp::Mdp m = b.build();
  mdp::MdpEnvironment env(m);
  int checked = 0;
  for (const std::string algo : {"q-learning", "sarsa", "expected-sarsa"}) {
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      mdp::LearnerConfig c;
      c.algorithm = algo;
      c.alpha = mdp::StepSize::constant(1.0);
      c.exploration = mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(0.5));
      c.initial_value = 10.0;
      auto l = mdp::make_learner(c, env);
      mdp::Rng rng(seed);
      run_episode(*l, env, rng);
      REQUIRE(l->action_values()[1] == 1.0);  // exit: the target is R = 1, no bootstrap
      std::vector<mdp::UpdateRecord> u;
      l->set_update_observer([&](const mdp::UpdateRecord& r) { u.push_back(r); });
      run_episode(*l, env, rng);
      if (u.size() < 2 || u[0].action != 0) continue;  // the second episode began with an exit
      ++checked;
      if (algo == "q-learning") CHECK(u[0].target == 10.0);
      if (algo == "expected-sarsa") CHECK(u[0].target == 7.75);
      if (algo == "sarsa") CHECK(u[0].target == (u[1].action == 0 ? 10.0 : 1.0));
    }
  }
  CHECK(checked >= 15);  // each algorithm met the case in several seeds
}

TEST_CASE("prediction learners reject a missing or invalid policy", "[learn]") {
  const mdp::Mdp m = mdptest::problem("random-walk:states=5");
  mdp::MdpEnvironment env(m);
  mdp::LearnerConfig c;
  c.algorithm = "td0";
  CHECK_THROWS_AS(mdp::make_learner(c, env), mdp::InvalidArgument);  // none given
  c.policy = mdp::uniform_policy(m);
  c.policy[0] = 0.7;  // state A now sums to 1.2
  CHECK_THROWS_WITH(mdp::make_learner(c, env), Catch::Contains("state 'A'"));
  c.policy = mdp::uniform_policy(m);
  c.algorithm = "true-online-td-lambda";
  c.alpha = mdp::StepSize::inverse_count();
  CHECK_THROWS_WITH(mdp::make_learner(c, env), Catch::Contains("constant step size"));
  c.algorithm = "no-such";
  CHECK_THROWS_WITH(mdp::make_learner(c, env), Catch::Contains("known: mc-first-visit"));
  c.algorithm = "td-lambda";
  c.alpha = mdp::StepSize::constant(0.1);
  c.lambda = 1.5;
  CHECK_THROWS_WITH(mdp::make_learner(c, env), Catch::Contains("λ must be in [0, 1]"));
}
