#include "mdp/lab/classic/dyna_maze.hpp"

#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/reference.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/lab/classic/epsilon_soft.hpp"
#include "mdp/model/policy.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kBookRuns = 30;
constexpr int kEpisodes = 50;
constexpr double kAlpha = 0.1;
constexpr double kEpsilon = 0.1;
constexpr int kShortest = 14;        // the shortest path S → G, marked on Figure 8.2's axis
constexpr double kBookFirst = 1700;  // "about 1700 steps"
constexpr const char* kExample = "Example 8.1";
// "Reached ε-optimal performance": the first episode whose mean length is within 20% of the
// exact expected length of an ε-greedy optimal agent.
constexpr double kReachedFactor = 1.2;
const std::vector<int> kPlanning{0, 5, 50};
const std::vector<int> kBookEpisodesToOptimal{25, 5, 3};  // "about 25", "about five", "only three"

// "about 25 (n = 0), 5 (n = 5), 3 (n = 50)".
std::string episodes_to_optimal_text() {
  std::string text = "about ";
  for (std::size_t k = 0; k < kPlanning.size(); ++k)
    text += (k == 0 ? "" : ", ") + std::to_string(kBookEpisodesToOptimal[k]) +
            " (n = " + std::to_string(kPlanning[k]) + ")";
  return text;
}
const std::vector<int> kTableEpisodes{1, 2, 3, 4, 5, 10, 15, 20, 25, 30, 40, 50};

}  // namespace

ExperimentInfo dyna_maze_info() {
  ExperimentInfo i;
  i.name = "dyna-maze";
  i.title = "Dyna-Q planning on the Dyna maze";
  i.source = "Example 8.1, Figure 8.2";
  i.description =
      "The 6×9 Dyna maze (reward +1 on reaching G, γ = 0.95). Tabular Dyna-Q with n = 0 "
      "(plain Q-learning), 5 and 50 planning steps per real step, α = 0.1, ε = 0.1, Q = 0, for "
      "50 episodes: steps per episode, averaged over runs.";
  i.default_runs = kBookRuns;
  i.typical_time = "about 0.1 s";
  i.published = {{"shortest path", std::to_string(kShortest) + " steps", PublishedKind::exact,
                  "Figure 8.2's axis"},
                 {"first episode", "about " + format_number(kBookFirst) + " steps",
                  PublishedKind::text, kExample},
                 {"episodes to ε-optimal performance", episodes_to_optimal_text(),
                  PublishedKind::text, kExample}};
  i.run = [](const RunOptions& o) { return dyna_maze(o); };
  return i;
}

Result dyna_maze(const RunOptions& options) {
  const int runs = resolve_runs(options, kBookRuns, "dyna-maze");
  const Stopwatch clock;
  Result res = start_result(dyna_maze_info(), "Sutton & Barto (2nd ed.), Example 8.1, Figure 8.2",
                            runs, options.seed);
  res.settings = {{"task", "Dyna maze 6×9 (map dyna-maze), +1 on reaching G, γ = 0.95"},
                  {"method", "tabular Dyna-Q (§8.2), model = last outcome of each pair"},
                  {"planning steps n", "0, 5, 50"},
                  {"exploration", "ε-greedy, ε = 0.1 (ties broken at random)"},
                  {"step size", "α = 0.1"},
                  {"initial values", "Q = 0"},
                  {"episodes per run", std::to_string(kEpisodes)},
                  {"runs", std::to_string(runs) + " (the book: " + std::to_string(kBookRuns) + ")"},
                  {"ε-optimal performance reached", "first episode whose mean length ≤ " +
                                                        format_number(kReachedFactor) +
                                                        " × the exact ε-greedy optimal length"}};

  const problems::Problem maze = problems::make_problem("gridworld:map=dyna-maze");
  const Mdp& m = maze.mdp;
  const MdpEnvironment env(m);
  const auto& start_dist = env.sampler()->start_distribution();
  StateIndex start = 0;
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (start_dist[s] == 1.0) start = s;
  const ExactReference ref = control_reference(m, start_dist);
  // With reward 1 at the goal only, V*(S) = γ^(L−1) for the shortest path length L.
  const double shortest = 1.0 + std::log(ref.v[start]) / std::log(m.discount());
  // Expected episode lengths, exactly: a uniform random walk (the first episode) and an
  // ε-greedy agent around π* (ties uniform).
  const Mdp steps = step_count_mdp(m);
  const double random_walk = -evaluate_policy(steps, uniform_policy(m)).value[start];
  const double eps_optimal =
      -evaluate_policy(steps, epsilon_greedy_policy(m, ref.optimal_rows, kEpsilon)).value[start];
  res.checks.push_back(
      exact_check("shortest-path", "shortest path S → G (from V*(S) = γ^(L−1))", kShortest,
                  shortest, 1e-9, "Figure 8.2 (its axis marks " + std::to_string(kShortest) + ")"));

  StageProgress progress(options, {1.0, 2.0, 6.0});
  std::vector<std::vector<double>> mean_length;
  std::vector<ExperimentResult> results;
  for (std::size_t k = 0; k < kPlanning.size(); ++k) {
    LearnerConfig config;
    config.algorithm = "dyna-q";
    config.planning_steps = kPlanning[k];
    config.dyna_model = DynaModel::last;
    config.alpha = StepSize::constant(kAlpha);
    config.exploration = Exploration::epsilon_greedy(Schedule::constant(kEpsilon));
    ExperimentOptions o;
    o.runs = runs;
    o.seed = options.seed;
    o.threads = options.threads;
    o.episodes = kEpisodes;
    auto staged = progress.run(k, env, config, o, res);
    if (!staged) break;
    ExperimentResult& r = *staged;
    mean_length.push_back(r.mean_episode_length());
    results.push_back(std::move(r));
  }

  auto per_run = [&](std::size_t k, int episode) {  // 1-based episode
    std::vector<double> x;
    for (const RunRecord& run : results[k].runs)
      x.push_back(static_cast<double>(run.episode_length[static_cast<std::size_t>(episode - 1)]));
    return x;
  };

  Plot plot;
  plot.id = "steps-per-episode";
  plot.title = "Figure 8.2: steps per episode (episode 1 is left out, as in the book)";
  plot.x_label = "episodes";
  plot.y_label = "steps per episode";
  plot.reference = kShortest;
  plot.reference_label = "shortest path (" + std::to_string(kShortest) + ")";
  plot.y_min = 0.0;
  plot.y_max = 800.0;
  Table table;
  table.id = "steps";
  table.title = "Mean steps per episode (± standard error)";
  table.columns = {"planning n"};
  for (int e : kTableEpisodes) table.columns.push_back("e=" + std::to_string(e));
  for (std::size_t k = 0; k < results.size(); ++k) {
    Curve c;
    c.name = std::to_string(kPlanning[k]) + " planning steps";
    for (int e = 2; e <= kEpisodes; ++e) {
      const Summary est = summarize(per_run(k, e));
      c.x.push_back(e);
      c.y.push_back(est.mean);
      c.lo.push_back(est.mean - 2 * est.standard_error());
      c.hi.push_back(est.mean + 2 * est.standard_error());
    }
    plot.curves.push_back(std::move(c));
    std::vector<Cell> row{number_cell(kPlanning[k])};
    for (int e : kTableEpisodes) {
      const Summary est = summarize(per_run(k, e));
      row.push_back(Cell{
          format_number(est.mean, 4) + " ± " + format_number(est.standard_error(), 2), est.mean});
    }
    table.rows.push_back(std::move(row));
  }
  res.plots.push_back(std::move(plot));
  res.tables.push_back(std::move(table));

  if (!results.empty()) {
    // Every value is 0 until the goal is first reached (reward 0, planning replays zero-reward
    // transitions), so every action ties and the first episode is a uniform random walk.
    const Summary first = summarize(per_run(0, 1));
    res.checks.push_back(
        statistical_check("first-episode", "first episode (n = 0): mean length", random_walk, 0.0,
                          "exact: expected hitting time of the uniform random walk", first, 0, 4));
    res.checks.push_back(info_row(
        "first-episode-book", "the book's first episode", "about " + format_number(kBookFirst),
        "expected " + format_number(random_walk, 4) + ", spread " + format_number(first.stddev, 4) +
            " per episode: " + format_number(kBookFirst) + " lies " +
            format_number((kBookFirst - random_walk) / first.stddev, 2) +
            " standard deviations away",
        kExample,
        "one episode of a random walk: the book's ~" + format_number(kBookFirst) +
            " is a single draw"));
    for (std::size_t k = 0; k < results.size(); ++k) {
      int reached = -1;
      for (int e = 2; e <= kEpisodes && reached < 0; ++e)
        if (mean_length[k][static_cast<std::size_t>(e - 1)] <= kReachedFactor * eps_optimal)
          reached = e;
      const int book = kBookEpisodesToOptimal[k];
      const int tol = std::max(1, static_cast<int>(std::lround(0.4 * book)));
      res.checks.push_back(claim_check(
          "reached-" + std::to_string(kPlanning[k]),
          "n = " + std::to_string(kPlanning[k]) + ": episodes to ε-optimal performance",
          "about " + std::to_string(book),
          reached < 0 ? "not within 50 episodes" : std::to_string(reached),
          reached > 0 && std::abs(reached - book) <= tol, kExample,
          "'about N' taken as N ± " + std::to_string(tol) + "; reached = mean length ≤ " +
              format_number(kReachedFactor) + " × " + format_number(eps_optimal, 4)));
    }
    for (std::size_t k = 0; k < results.size(); ++k) {
      std::vector<double> last;
      for (const RunRecord& run : results[k].runs) {
        double s = 0.0;
        for (int e = kEpisodes - 10; e < kEpisodes; ++e)
          s += static_cast<double>(run.episode_length[static_cast<std::size_t>(e)]);
        last.push_back(s / 10);
      }
      const Summary est = summarize(last);
      res.checks.push_back(
          info_row("level-" + std::to_string(kPlanning[k]),
                   "n = " + std::to_string(kPlanning[k]) + ": mean length, episodes 41–50",
                   format_number(eps_optimal, 4) + " (ε-greedy optimal, exact)",
                   format_number(est.mean, 4) + " ± " + format_number(est.standard_error(), 2),
                   "policy evaluation of ε-greedy(π*)"));
    }
  }
  res.notes.push_back(
      "The book held the seed across n so that every agent's first episode was the same; here "
      "run i of every n starts from Rng(seed, i), but the planning steps draw from the same "
      "generator, so the first episodes differ between n (each is still a uniform random walk).");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
