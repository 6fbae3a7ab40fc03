// Control methods reach the exact optimum: the recycling robot (continuing), a small
// stochastic gridworld, and the cliff-walk contrast of S&B Figure 6.4.

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "learn/problems.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/problems/registry.hpp"

namespace {

struct Outcome {
  int runs = 0;
  int optimal = 0;         // runs whose greedy policy is optimal in every state
  double mean_rms = 0.0;   // mean over runs of the RMS error of Q against Q*
  double worst_max = 0.0;  // largest |Q − Q*| of any run
  double worst_gap = 0.0;  // largest V*(start) − V^greedy(start)
};

Outcome train(const mdp::Mdp& m, const std::string& algo, const std::string& alpha,
              const std::string& epsilon, std::int64_t episodes, std::int64_t steps,
              std::int64_t episode_limit, int runs = 10,
              mdp::DynaModel dyna = mdp::DynaModel::last) {
  mdp::MdpEnvironment env(m, episode_limit);
  const auto ref = mdp::control_reference(m, env.sampler()->start_distribution());
  mdp::LearnerConfig c;
  c.algorithm = algo;
  c.alpha = mdp::StepSize::parse(alpha);
  c.exploration = mdp::Exploration::epsilon_greedy(mdp::Schedule::parse(epsilon));
  c.n = 4;
  c.lambda = 0.8;
  c.dyna_model = dyna;
  mdp::ExperimentOptions o;
  o.runs = runs;
  o.seed = 7;
  o.episodes = episodes;
  o.steps = steps;
  const auto result = mdp::run_experiment(env, c, o);
  mdp::MetricsEvaluator eval(m, ref);
  Outcome out;
  out.runs = runs;
  for (const auto& r : result.runs) {
    const auto x = eval.of(r);
    out.optimal += x.greedy_optimal;
    out.mean_rms += x.rms_error / runs;
    out.worst_max = std::max(out.worst_max, x.max_error);
    out.worst_gap = std::max(out.worst_gap, x.greedy_value_gap);
  }
  return out;
}

}  // namespace

TEST_CASE("TD control reaches the recycling robot's optimum", "[learn][control]") {
  // A continuing task: 200000 steps per run in episodes cut (truncated, so bootstrapped) every
  // 100 steps. Q* is 16.5–18.3 and the optimal actions win by 0.65 (low) and 0.83 (high).
  // Steps 1/n^0.6 leave a noise of a few hundredths at the end, more on the rows the greedy
  // policy rarely takes; a max error of 1.0 (6%) and a mean RMS of 0.25 are ≈ 3× what a run
  // shows. Sarsa and Expected Sarsa evaluate their own ε-greedy policy, so ε decays (GLIE,
  // ε_k = 20/(20+k) over 2000 episodes) for them to reach Q*; Q-learning and Double Q learn Q*
  // under a constant ε = 0.1.
  const mdp::Mdp m = mdp::problems::make_problem("recycling-robot").mdp;
  for (const auto& [algo, eps] :
       std::vector<std::pair<std::string, std::string>>{{"q-learning", "0.1"},
                                                        {"double-q", "0.1"},
                                                        {"sarsa", "glie:b=20"},
                                                        {"expected-sarsa", "glie:b=20"}}) {
    const Outcome o = train(m, algo, "1/n^0.6", eps, 0, 200000, 100);
    INFO(algo << ": optimal " << o.optimal << "/" << o.runs << ", mean RMS " << o.mean_rms
              << ", worst max " << o.worst_max);
    CHECK(o.optimal == o.runs);
    CHECK(o.mean_rms < 0.25);
    CHECK(o.worst_max < 1.0);
    CHECK(o.worst_gap < 1e-9);
  }
}

TEST_CASE("TD control reaches the optimum of a small stochastic gridworld", "[learn][control]") {
  // Q* lies in [−1.1, 0.9] and the closest optimal action wins by 0.071, so a learner must be
  // within about 0.035 where it matters. 20000 episodes; Q-learning and Double Q with ε = 0.1,
  // Sarsa and Expected Sarsa with GLIE ε_k = 500/(500+k) (0.024 at the end). Bounds are ≈ 2–3×
  // the observed errors: the rarely taken actions (towards the pit) converge slowest.
  // "(Nearly) every run": at least 9 of 10.
  const mdp::Mdp m = mdptest::stochastic_grid();
  for (const auto& [algo, eps, rms] : std::vector<std::tuple<std::string, std::string, double>>{
           {"q-learning", "0.1", 0.06},
           {"double-q", "0.1", 0.08},
           {"sarsa", "glie:b=500", 0.15},
           {"expected-sarsa", "glie:b=500", 0.15}}) {
    const Outcome o = train(m, algo, "1/n^0.6", eps, 20000, 0, 1000);
    INFO(algo << ": optimal " << o.optimal << "/" << o.runs << ", mean RMS " << o.mean_rms
              << ", worst max " << o.worst_max);
    CHECK(o.optimal >= o.runs - 1);
    CHECK(o.mean_rms < rms);
    CHECK(o.worst_max < 0.5);
  }
}

TEST_CASE("the other control methods find the gridworld optima", "[learn][control]") {
  // Monte Carlo ES, n-step Sarsa, Sarsa(λ) and Watkins's Q(λ) on the stochastic gridworld;
  // off-policy MC (weighted importance sampling) learns only from the greedy tails of episodes,
  // so it gets more episodes (50000, ε = 0.2); on-policy MC control converges to the
  // best ε-soft policy, not π* (S&B §5.4), so it is held to near-optimality: a small value gap.
  // Dyna-Q's model stores the last outcome of each pair, which is exact for deterministic tasks
  // only (S&B §8.2), so it runs on the deterministic 4×4 gridworld, where 10 planning steps
  // per real step reach Q* exactly within 200 episodes.
  const mdp::Mdp grid = mdptest::stochastic_grid();
  for (const auto& [algo, alpha, eps] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"mc-es", "0.1", "0"},
           {"mc-off-policy", "0.1", "0.2"},
           {"sarsa-n", "1/n^0.6", "glie:b=500"},
           {"sarsa-lambda", "1/n^0.6", "glie:b=500"},
           {"q-lambda", "1/n^0.6", "0.1"}}) {
    // Off-policy MC learns from the greedy tails of episodes only: give it more of them.
    const Outcome o =
        train(grid, algo, alpha, eps, algo == "mc-off-policy" ? 50000 : 20000, 0, 100);
    INFO(algo << ": optimal " << o.optimal << "/" << o.runs << ", worst gap " << o.worst_gap);
    CHECK(o.optimal >= o.runs - 2);
    CHECK(o.worst_gap < 0.5);
  }
  {
    const Outcome o = train(grid, "mc-on-policy", "0.1", "0.05", 50000, 0, 100);
    INFO("mc-on-policy: optimal " << o.optimal << "/" << o.runs << ", gap " << o.worst_gap);
    CHECK(o.optimal >= o.runs / 2);
    CHECK(o.worst_gap < 0.05);  // V*(start) is about 0.3
  }
  {
    const Outcome o =
        train(mdptest::problem("gridworld:map=sb-4.1"), "dyna-q", "0.5", "0.1", 200, 0, 100);
    INFO("dyna-q: optimal " << o.optimal << "/" << o.runs << ", worst max " << o.worst_max);
    CHECK(o.optimal == o.runs);
    CHECK(o.worst_max < 1e-6);
  }
}

TEST_CASE("Dyna-Q's sample model stays right on a stochastic task", "[learn][control]") {
  // The book's model keeps the last outcome of each pair, so on the stochastic gridworld its
  // planning updates chase single samples: Q stays biased. Keeping every outcome with its
  // count plans with the maximum-likelihood model, which converges to the true one. 2000
  // episodes, 10 planning steps, α = 1/n^0.6: over several seeds the sample model's runs were
  // all optimal with a mean RMS error near 0.04, the last-outcome model's near 0.1.
  const mdp::Mdp grid = mdptest::stochastic_grid();
  const Outcome sample =
      train(grid, "dyna-q", "1/n^0.6", "0.1", 2000, 0, 100, 10, mdp::DynaModel::sample);
  const Outcome last =
      train(grid, "dyna-q", "1/n^0.6", "0.1", 2000, 0, 100, 10, mdp::DynaModel::last);
  INFO("sample model: optimal " << sample.optimal << "/10, mean RMS " << sample.mean_rms
                                << "; last outcome: optimal " << last.optimal << "/10, mean RMS "
                                << last.mean_rms);
  CHECK(sample.optimal >= 9);
  CHECK(sample.mean_rms < 0.07);
  CHECK(last.mean_rms > 1.5 * sample.mean_rms);
}

namespace {

// The greedy path from the cliff's start: the actions' first letters, at most 100 steps.
// `edge_steps` counts moves to the right along row 2, the edge of the cliff: the optimal path
// makes all 11 of them there.
std::string greedy_path(const mdp::Mdp& m, const std::vector<int>& greedy, bool* reaches_goal,
                        int* edge_steps) {
  mdp::StateIndex s = *m.find_state("r3c0");
  std::string path;
  *edge_steps = 0;
  while (!m.is_terminal(s) && path.size() < 100) {
    const auto k = m.row_begin(s) + greedy[s];
    const std::string& name = m.state_name(s);
    if (name.rfind("r2c", 0) == 0 && m.row_action_name(k) == "right") ++*edge_steps;
    path += m.row_action_name(k)[0];
    s = m.next_states()[m.nz_begin(k)];
  }
  *reaches_goal = m.is_terminal(s);
  return path;
}

}  // namespace

TEST_CASE("on the cliff Sarsa earns more online while Q-learning learns the optimal path",
          "[learn][control][cliff]") {
  // Sutton & Barto Example 6.6 / Figure 6.4: α = 0.5, ε = 0.1, 500 episodes. The book reports
  // online returns near −25 for Sarsa and −50 for Q-learning, Q-learning's greedy path along
  // the edge (13 steps, return −13) and Sarsa's safer path further up.
  const mdp::Mdp m = mdptest::problem("cliff-walk");
  mdp::MdpEnvironment env(m);
  auto run = [&](const std::string& algo) {
    mdp::LearnerConfig c;
    c.algorithm = algo;
    c.alpha = mdp::StepSize::constant(0.5);
    c.exploration = mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(0.1));
    mdp::ExperimentOptions o;
    o.runs = 20;
    o.seed = 66;
    o.episodes = 500;
    return mdp::run_experiment(env, c, o);
  };
  auto last100 = [](const mdp::ExperimentResult& r) {
    const auto mean = r.mean_episode_return();
    double s = 0.0;
    for (std::size_t e = mean.size() - 100; e < mean.size(); ++e) s += mean[e];
    return s / 100.0;
  };
  const auto sarsa = run("sarsa");
  const auto q = run("q-learning");
  const double sarsa_online = last100(sarsa), q_online = last100(q);
  INFO("mean online return over the last 100 episodes: Sarsa " << sarsa_online << ", Q-learning "
                                                               << q_online);
  // Over 20 runs × 100 episodes the standard error of each mean is about 1; the book's gap is
  // about 25. "Clearly higher": by more than 10.
  CHECK(sarsa_online > q_online + 10.0);
  CHECK(sarsa_online > -35.0);
  CHECK(sarsa_online < -15.0);
  CHECK(q_online > -65.0);
  CHECK(q_online < -35.0);

  int q_optimal = 0, sarsa_safe = 0, sarsa_goal = 0;
  for (const auto& r : q.runs) {
    bool goal = false;
    int edge = 0;
    const auto path = greedy_path(m, r.greedy, &goal, &edge);
    q_optimal += goal && path.size() == 13 && edge == 11;
  }
  for (const auto& r : sarsa.runs) {
    bool goal = false;
    int edge = 0;
    const auto path = greedy_path(m, r.greedy, &goal, &edge);
    sarsa_goal += goal;
    sarsa_safe += goal && path.size() > 13 && edge <= 5;
  }
  // Q-learning's greedy path is the optimal one in every run.
  CHECK(q_optimal == 20);
  // Sarsa's, whenever it reaches the goal, is longer and keeps away from most of the edge (a
  // run may take a few steps beside the cliff near the start or the goal before climbing away;
  // the majority path takes none). Its values come from noisy α = 0.5 updates of an on-policy
  // estimate, so in a fraction of the runs (about one in six at 500 episodes, over several
  // seeds) the greedy policy is left with a loop far from the cliff — the ε-greedy behaviour
  // escapes it, the greedy path does not. So: most runs, and the majority vote over runs, take
  // the safe path to the goal.
  CHECK(sarsa_safe == sarsa_goal);
  CHECK(sarsa_goal >= 12);
  bool goal = false;
  int edge = 0;
  const auto majority = greedy_path(m, mdp::majority_greedy(sarsa), &goal, &edge);
  INFO("Sarsa's majority greedy path: " << majority);
  CHECK(goal);
  CHECK(edge == 0);
  CHECK(majority.size() > 13);
  const auto q_majority = greedy_path(m, mdp::majority_greedy(q), &goal, &edge);
  CHECK(q_majority == "urrrrrrrrrrrd");
}
