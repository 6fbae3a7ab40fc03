#include "mdp/lab/classic/cliff.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/reference.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/lab/classic/epsilon_soft.hpp"
#include "mdp/problems/cliff_walk.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kDefaultRuns = 100;
constexpr int kEpisodes = 500;
constexpr double kAlpha = 0.5;
constexpr double kEpsilon = 0.1;
constexpr int kSmoothing = 10;   // episodes in the graph's moving average
constexpr int kLevelFrom = 100;  // the settled level: the mean of episodes 101 … 500
constexpr int kMaxPath = 100;    // a greedy path longer than this loops
// Readings of the graph (its curves hover about these levels after the first ~50 episodes).
const FigureReading kSarsaLevel{"Sarsa's sum of rewards per episode", -25.0, 5.0,
                                "Example 6.6 graph"};
const FigureReading kQLevel{"Q-learning's sum of rewards per episode", -50.0, 8.0,
                            "Example 6.6 graph"};
// The optimal path: along the edge of the cliff, −1 a move.
constexpr int kOptimalMoves = 13;

// The path the greedy policy (first maximising action) takes from the start on the
// deterministic cliff model: its return and length (length kMaxPath + 1 if it loops).
struct Path {
  double ret = 0.0;
  int length = 0;
  std::vector<StateIndex> states;
};

Path greedy_path(const Mdp& m, StateIndex start, const std::vector<int>& greedy) {
  Path p;
  StateIndex s = start;
  while (!m.is_terminal(s) && p.length <= kMaxPath) {
    p.states.push_back(s);
    const RowIndex k = m.row_begin(s) + greedy[s];
    const NonzeroIndex z = m.nz_begin(k);  // deterministic: one successor
    p.ret += m.rewards()[z];
    s = m.next_states()[z];
    ++p.length;
  }
  return p;
}

}  // namespace

ExperimentInfo cliff_info() {
  ExperimentInfo i;
  i.name = "cliff";
  i.title = "Sarsa versus Q-learning on the cliff walk";
  i.source = "Example 6.6 (its graph)";
  i.description =
      "The 4×12 cliff walk (−1 a move, −100 and back to the start for stepping into the cliff, "
      "γ = 1). Sarsa and Q-learning with ε-greedy ε = 0.1 and α = 0.5 for 500 episodes: the sum "
      "of rewards per episode (mean over runs, smoothed over 10 episodes), the level each "
      "settles at, and where their greedy policies walk.";
  i.default_runs = kDefaultRuns;
  i.typical_time = "about 0.1 s";
  i.published = {
      as_published(kSarsaLevel),
      as_published(kQLevel),
      {"online performance", "Sarsa better than Q-learning", PublishedKind::text, "Example 6.6"},
      {"Q-learning's policy", "the optimal path along the edge of the cliff", PublishedKind::text,
       "Example 6.6"},
      {"Sarsa's policy", "the longer, safer path through the upper part", PublishedKind::text,
       "Example 6.6"}};
  i.run = [](const RunOptions& o) { return cliff(o); };
  return i;
}

Result cliff(const RunOptions& options) {
  const int runs = resolve_runs(options, kDefaultRuns, "cliff");
  const Stopwatch clock;
  Result res =
      start_result(cliff_info(), "Sutton & Barto (2nd ed.), Example 6.6", runs, options.seed);
  res.settings = {
      {"task", "cliff walk 4×12, −1 per move, −100 for the cliff (back to S), γ = 1"},
      {"methods", "Sarsa (§6.4), Q-learning (§6.5)"},
      {"exploration", "ε-greedy, ε = 0.1 (ties broken at random)"},
      {"step size", "α = 0.5"},
      {"initial values", "Q = 0"},
      {"episodes per run", std::to_string(kEpisodes)},
      {"runs", std::to_string(runs) + " (the book does not say how many)"},
      {"graph", "mean over runs, moving average over " + std::to_string(kSmoothing) + " episodes"},
      {"settled level", "mean sum of rewards over episodes " + std::to_string(kLevelFrom + 1) +
                            "–" + std::to_string(kEpisodes)}};

  const problems::Problem cliff = problems::cliff_walk({1.0, -100.0});
  const Mdp& m = cliff.mdp;
  const MdpEnvironment env(m);
  const StateIndex start = *m.find_state("r3c0");
  const ExactReference ref = control_reference(m, env.sampler()->start_distribution());

  // The exact limits: Q-learning's Q → Q*, so it behaves ε-greedily around π*; Sarsa
  // evaluates its own ε-greedy behaviour, whose best form is the optimum of the ε-soft model.
  const Evaluation around_optimal =
      evaluate_policy(m, epsilon_greedy_policy(m, ref.optimal_rows, kEpsilon));
  // Policy iteration on the ε-soft model from π*: its default start (the first action
  // everywhere) drifts into the left wall so hard that the goal is ~10¹⁷ steps away, too
  // ill-conditioned to certify, whereas π*'s ε-greedy behaviour ends in a few dozen steps and
  // every improvement only shortens that.
  Policy start_policy(static_cast<std::size_t>(m.num_states()), kNoRow);
  for (StateIndex s = 0; s < m.num_states(); ++s)
    if (!m.is_terminal(s)) start_policy[s] = ref.optimal_rows[s].front();
  const Solution best_soft = policy_iteration(epsilon_soft_mdp(m, kEpsilon), {}, &start_policy);

  res.checks.push_back(exact_check(
      "optimal-return", "optimal return from S (π*)", -static_cast<double>(kOptimalMoves),
      ref.v[start], 1e-9 + ref.error_bound,
      std::to_string(kOptimalMoves) + " moves along the edge of the cliff (Example 6.6)"));

  const std::vector<std::string> names{"Sarsa", "Q-learning"};
  const std::vector<std::string> algos{"sarsa", "q-learning"};
  StageProgress progress(options, {1.0, 1.0});
  std::vector<ExperimentResult> results;
  for (std::size_t k = 0; k < algos.size(); ++k) {
    LearnerConfig config;
    config.algorithm = algos[k];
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
    results.push_back(std::move(r));
  }

  Plot plot;
  plot.id = "sum-of-rewards";
  plot.title = "Example 6.6: sum of rewards during episode (mean over runs, smoothed)";
  plot.x_label = "episodes";
  plot.y_label = "sum of rewards during episode";
  plot.y_min = -100.0;
  plot.y_max = 0.0;
  Table levels;
  levels.id = "levels";
  levels.title = "Settled level and greedy paths";
  levels.columns = {"method", "level (episodes 101–500)", "exact limit", "greedy path",
                    "runs on the optimal path"};
  std::vector<std::vector<double>> level(results.size());
  std::vector<int> optimal_paths(results.size(), 0), safe_paths(results.size(), 0);
  std::vector<Path> path0(results.size());
  for (std::size_t k = 0; k < results.size(); ++k) {
    const ExperimentResult& r = results[k];
    const std::vector<double> mean = r.mean_episode_return();
    Curve c;
    c.name = names[k];
    for (int e = 0; e < kEpisodes; ++e) {
      const int from = std::max(0, e - kSmoothing + 1);
      double sum = 0.0;
      for (int j = from; j <= e; ++j) sum += mean[static_cast<std::size_t>(j)];
      c.x.push_back(e + 1);
      c.y.push_back(sum / (e - from + 1));
    }
    plot.curves.push_back(std::move(c));
    for (int i = 0; i < runs; ++i) {
      const RunRecord& run = r.runs[static_cast<std::size_t>(i)];
      double sum = 0.0;
      for (int e = kLevelFrom; e < kEpisodes; ++e)
        sum += run.episode_return[static_cast<std::size_t>(e)];
      level[k].push_back(sum / (kEpisodes - kLevelFrom));
      const Path p = greedy_path(m, start, run.greedy);
      optimal_paths[k] += p.length == kOptimalMoves && p.ret == -kOptimalMoves;
      safe_paths[k] += p.length > kOptimalMoves && p.length <= kMaxPath && p.ret > -100.0;
      if (i == 0) path0[k] = p;
    }
  }
  res.plots.push_back(std::move(plot));

  const double limits[2] = {best_soft.value[start], around_optimal.value[start]};
  const FigureReading* published[2] = {&kSarsaLevel, &kQLevel};
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Summary est = summarize(level[k]);
    // The book does not say how many runs its curves average, so its own noise is taken as
    // that of a single run's 400-episode mean (book_runs = 1): the widest case.
    res.checks.push_back(reading_check(std::string(k == 0 ? "sarsa" : "q-learning") + "-level",
                                       names[k] + ": sum of rewards per episode, settled",
                                       *published[k], est, 1, "; book's runs unknown, taken as 1"));
    levels.rows.push_back(
        {text_cell(names[k]),
         Cell{format_number(est.mean, 4) + " ± " + format_number(est.standard_error(), 2),
              est.mean},
         number_cell(limits[k], 4),
         text_cell(path0[k].length > kMaxPath
                       ? "loops"
                       : std::to_string(path0[k].length) + " moves, return " +
                             format_number(path0[k].ret)),
         text_cell(std::to_string(optimal_paths[k]) + " / " + std::to_string(runs))});
  }
  res.tables.push_back(std::move(levels));

  res.checks.push_back(
      info_row("q-learning-limit", "Q-learning's limit: ε-greedy around π* (exact)", "",
               format_number(around_optimal.value[start], 4), "policy evaluation of ε-greedy(π*)",
               "Q → Q*: the online return approaches this as α → 0"));
  res.checks.push_back(info_row("sarsa-limit", "Sarsa's limit: the best ε-greedy policy (exact)",
                                "", format_number(best_soft.value[start], 4),
                                "optimum of the ε-soft model (§5.4)",
                                "Sarsa learns the value of its own ε-greedy behaviour"));
  res.checks[res.checks.size() - 2].measured_value = around_optimal.value[start];
  res.checks.back().measured_value = best_soft.value[start];

  if (results.size() == 2) {
    std::vector<double> d;
    for (int i = 0; i < runs; ++i)
      d.push_back(level[0][static_cast<std::size_t>(i)] - level[1][static_cast<std::size_t>(i)]);
    const Summary est = summarize(d);
    const double z = est.standard_error() > 0 ? est.mean / est.standard_error() : 0.0;
    res.checks.push_back(
        significance_claim("sarsa-better-online", "online performance: Sarsa above Q-learning",
                           "Sarsa better", "by " + format_number(est.mean, 3) + " per episode", z,
                           "Example 6.6", "paired difference of the settled levels"));
    res.checks.push_back(claim_check(
        "q-learning-path", "Q-learning's greedy path", "the optimal path along the cliff",
        std::to_string(optimal_paths[1]) + " of " + std::to_string(runs) + " runs on the " +
            std::to_string(kOptimalMoves) + "-move optimal path",
        2 * optimal_paths[1] > runs, "Example 6.6", "holds if most runs' greedy path is optimal"));
    res.checks.push_back(claim_check("sarsa-path", "Sarsa's greedy path",
                                     "longer and safer, through the upper part",
                                     std::to_string(safe_paths[0]) + " of " + std::to_string(runs) +
                                         " runs on a longer path that reaches the goal",
                                     2 * safe_paths[0] > runs, "Example 6.6",
                                     "holds if most runs' greedy path is longer than " +
                                         std::to_string(kOptimalMoves) + " moves and never falls"));

    // Run 0's two greedy paths on the grid, as in the book's inset.
    const auto& grid = *cliff.grid;
    Table paths;
    paths.id = "paths";
    paths.title = "Greedy paths of run 0 (S start, G goal, C cliff; s Sarsa, q Q-learning, b both)";
    for (int c = 0; c < grid.cols; ++c) paths.columns.push_back(std::to_string(c));
    for (int row = 0; row < grid.rows; ++row) {
      std::vector<Cell> cells;
      for (int col = 0; col < grid.cols; ++col) {
        const std::size_t cell = static_cast<std::size_t>(row * grid.cols + col);
        const StateIndex s = grid.cell_state[cell];
        std::string mark(1, grid.cell_kind[cell]);
        if (mark == "S" || mark == "G" || mark == "C") {
          cells.push_back(text_cell(mark));
          continue;
        }
        const bool on_s =
            std::find(path0[0].states.begin(), path0[0].states.end(), s) != path0[0].states.end();
        const bool on_q =
            std::find(path0[1].states.begin(), path0[1].states.end(), s) != path0[1].states.end();
        cells.push_back(text_cell(on_s && on_q ? "b" : on_s ? "s" : on_q ? "q" : "."));
      }
      paths.rows.push_back(std::move(cells));
    }
    res.tables.push_back(std::move(paths));
  }
  res.notes.push_back(
      "The exact limits hold as α → 0 (for Sarsa: the best ε-greedy policy, which Sarsa's "
      "on-policy values approach). With α = 0.5 the learned Q stay noisy, so each level differs "
      "a little from its limit; the table shows by how much.");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
