#include "mdp/lab/classic/max_bias.hpp"

#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/problems/max_bias.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kBookRuns = 10'000;
constexpr int kEpisodes = 300;
constexpr double kAlpha = 0.1;
constexpr double kEpsilon = 0.1;
constexpr double kOptimal = kEpsilon / 2;  // ε-greedy with "right" greedy goes left ε/2 of the time
constexpr double kFirstEpisode = 0.5;      // all Q = 0: the first choice at A is a coin toss

// A count with its thousands set apart ("10 000").
std::string grouped(int n) {
  std::string text = std::to_string(n);
  for (int i = static_cast<int>(text.size()) - 3; i > 0; i -= 3)
    text.insert(static_cast<std::size_t>(i), " ");
  return text;
}

// A fraction as the figure shows it: "5%".
std::string percent(double p) {
  return format_number(100 * p) + "%";
}
// Readings of Figure 6.5.
const FigureReading kQPeak{"Q-learning's peak", 0.70, 0.08, "Figure 6.5", true};
const FigureReading kQEnd{"Q-learning at episode 300", 0.10, 0.05, "Figure 6.5", true};
const FigureReading kDoubleEnd{"Double Q-learning at episode 300", 0.05, 0.03, "Figure 6.5", true};

const std::vector<int> kTableEpisodes{1, 2, 5, 10, 20, 50, 100, 200, 300};
const std::vector<int> kSensitivityActions{1, 2, 5, 20};
constexpr int kSensitivityRuns = 2000;

}  // namespace

ExperimentInfo max_bias_info() {
  ExperimentInfo i;
  i.name = "max-bias";
  i.title = "Maximisation bias: Q-learning versus Double Q-learning";
  i.source = "Example 6.7, Figure 6.5";
  i.description =
      "From A, right ends the episode (reward 0) and left leads to B, whose 10 actions all end "
      "it with a reward ~ N(−0.1, 1). Q-learning's max over noisy estimates makes left look good "
      "at first; Double Q-learning's does not. ε-greedy ε = 0.1, α = 0.1, Q = 0, 300 episodes: "
      "the percentage of runs going left from A in each episode.";
  i.default_runs = kBookRuns;
  i.typical_time = "about 0.3 s";
  i.published = {{"left in episode 1 (both methods)", percent(kFirstEpisode), PublishedKind::exact,
                  "all Q = 0, random ties"},
                 {"left under the optimal ε-greedy policy", percent(kOptimal), PublishedKind::exact,
                  "ε/2, Figure 6.5"},
                 as_published(kQPeak),
                 as_published(kQEnd),
                 as_published(kDoubleEnd),
                 {"Q-learning early on", "left much more often than right", PublishedKind::text,
                  "Figure 6.5 caption"},
                 {"Q-learning", "always significantly above " + percent(kOptimal),
                  PublishedKind::text, "Figure 6.5 caption"},
                 {"Double Q-learning", "essentially unaffected by the bias", PublishedKind::text,
                  "Figure 6.5 caption"}};
  i.run = [](const RunOptions& o) { return max_bias(o); };
  return i;
}

Result max_bias(const RunOptions& options) {
  const int runs = resolve_runs(options, kBookRuns, "max-bias");
  const Stopwatch clock;
  Result res = start_result(max_bias_info(), "Sutton & Barto (2nd ed.), Example 6.7, Figure 6.5",
                            runs, options.seed);
  const problems::MaxBiasParams params;
  res.settings = {
      {"task", "A: right → end (0), left → B (0); B: " + std::to_string(params.actions) +
                   " actions → end with reward ~ N(−0.1, 1); γ = 1"},
      {"reward noise",
       "drawn from N(−0.1, 1) itself in the learner's environment; the exact model keeps the "
       "expected reward −0.1 (the 7-point Gauss–Hermite law is compared below)"},
      {"methods", "Q-learning (§6.5), Double Q-learning (§6.7)"},
      {"exploration", "ε-greedy, ε = 0.1 (ties broken at random)"},
      {"step size", "α = 0.1"},
      {"initial values", "Q = 0"},
      {"episodes per run", std::to_string(kEpisodes)},
      {"runs", std::to_string(runs) + " (the book: " + grouped(kBookRuns) + ")"}};

  // The learner's environment draws B's rewards from the normal itself (the book's setting);
  // the finite model behind it keeps their expectation.
  const problems::MaxBiasNormalEnvironment env(params);
  const std::vector<std::string> names{"Q-learning", "Double Q-learning"};
  const std::vector<std::string> algos{"q-learning", "double-q"};
  // The book says only that B has "many" actions; the sensitivity table below re-runs
  // Q-learning with other counts (at most kSensitivityRuns runs each).
  const int sensitivity_runs = std::min(runs, kSensitivityRuns);
  const double share = static_cast<double>(sensitivity_runs) / runs;
  StageProgress progress(options, {1.0, 1.0, share, share, share, share, 1.0});
  // left[k][e]: runs that went left from A in episode e (an episode through B has 2 steps).
  std::vector<std::vector<std::int64_t>> left;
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
    const ExperimentResult& r = *staged;
    std::vector<std::int64_t> count(kEpisodes, 0);
    for (const RunRecord& run : r.runs)
      for (int e = 0; e < kEpisodes; ++e)
        count[static_cast<std::size_t>(e)] += run.episode_length[static_cast<std::size_t>(e)] == 2;
    left.push_back(std::move(count));
  }

  auto p_at = [&](std::size_t k, int episode) {  // episode is 1-based
    return proportion_estimate(left[k][static_cast<std::size_t>(episode - 1)], runs);
  };

  Plot plot;
  plot.id = "left-from-a";
  plot.title = "Figure 6.5: % left actions from A";
  plot.x_label = "episodes";
  plot.y_label = "% left actions from A";
  plot.reference = 100 * kOptimal;
  plot.reference_label = "optimal (ε-greedy)";
  plot.y_min = 0.0;
  plot.y_max = 100.0;
  Table table;
  table.id = "left";
  table.title = "% of runs going left from A in episode e (± standard error)";
  table.columns = {"method"};
  for (int e : kTableEpisodes) table.columns.push_back("e=" + std::to_string(e));
  for (std::size_t k = 0; k < left.size(); ++k) {
    Curve c;
    c.name = names[k];
    for (int e = 1; e <= kEpisodes; ++e) {
      const Summary p = p_at(k, e);
      c.x.push_back(e);
      c.y.push_back(100 * p.mean);
      c.lo.push_back(100 * (p.mean - 2 * p.standard_error()));
      c.hi.push_back(100 * (p.mean + 2 * p.standard_error()));
    }
    plot.curves.push_back(std::move(c));
    std::vector<Cell> row{text_cell(names[k])};
    for (int e : kTableEpisodes) {
      const Summary p = p_at(k, e);
      row.push_back(
          Cell{format_fixed(100 * p.mean, 1) + " ± " + format_fixed(100 * p.standard_error(), 1),
               100 * p.mean});
    }
    table.rows.push_back(std::move(row));
  }
  res.plots.push_back(std::move(plot));
  res.tables.push_back(std::move(table));

  for (std::size_t k = 0; k < left.size(); ++k)
    res.checks.push_back(statistical_check(
        std::string(k == 0 ? "q" : "double-q") + "-episode-1", names[k] + ": left in episode 1",
        kFirstEpisode, 0.0, "exact: all Q = 0, ties broken at random", p_at(k, 1), 0));
  if (!left.empty()) {
    int peak = 1;
    for (int e = 2; e <= kEpisodes; ++e)
      if (left[0][static_cast<std::size_t>(e - 1)] > left[0][static_cast<std::size_t>(peak - 1)])
        peak = e;
    res.checks.push_back(reading_check("q-peak",
                                       "Q-learning: peak (at episode " + std::to_string(peak) + ")",
                                       kQPeak, p_at(0, peak), kBookRuns));
    const Summary pk = p_at(0, peak);
    res.checks.push_back(significance_claim(
        "q-prefers-left", "Q-learning: left more often than right early on",
        "initially much more often left than right",
        format_fixed(100 * pk.mean, 1) + "% left at episode " + std::to_string(peak),
        (pk.mean - kFirstEpisode) / std::max(pk.standard_error(), 1e-300), "Figure 6.5 caption",
        "the peak's excess over " + percent(kFirstEpisode)));
    res.checks.push_back(reading_check("q-episode-300", "Q-learning: left in episode 300", kQEnd,
                                       p_at(0, kEpisodes), kBookRuns));
    // "Always takes it significantly more often than the 5% minimum": the smallest margin over
    // the 300 episodes, in standard errors.
    double worst = std::numeric_limits<double>::infinity();
    int at = 1;
    for (int e = 1; e <= kEpisodes; ++e) {
      const Summary p = p_at(0, e);
      const double z = (p.mean - kOptimal) / std::max(p.standard_error(), 1e-300);
      if (z < worst) worst = z, at = e;
    }
    res.checks.push_back(significance_claim(
        "q-above-optimal",
        "Q-learning: left more often than the optimal " + percent(kOptimal) + ", every episode",
        "always significantly more than " + percent(kOptimal),
        "lowest " + format_fixed(100 * p_at(0, at).mean, 1) + "% (episode " + std::to_string(at) +
            ")",
        worst, "Figure 6.5 caption", "the smallest margin over the 300 episodes"));
  }
  if (left.size() == 2) {
    res.checks.push_back(reading_check("double-q-episode-300",
                                       "Double Q-learning: left in episode 300", kDoubleEnd,
                                       p_at(1, kEpisodes), kBookRuns));
    // "Essentially unaffected by maximization bias": it never prefers left more than the coin
    // of the first episode does.
    double worst = -std::numeric_limits<double>::infinity();
    int at = 1;
    for (int e = 1; e <= kEpisodes; ++e) {
      const Summary p = p_at(1, e);
      const double z = (p.mean - kFirstEpisode) / std::max(p.standard_error(), 1e-300);
      if (z > worst) worst = z, at = e;
    }
    res.checks.push_back(claim_check(
        "double-q-unbiased",
        "Double Q-learning: never drawn left beyond the first episode's " + percent(kFirstEpisode),
        "essentially unaffected by the bias",
        "highest " + format_fixed(100 * p_at(1, at).mean, 1) + "% (episode " + std::to_string(at) +
            ")",
        worst <= 3.0, "Figure 6.5 caption",
        "largest excess over " + percent(kFirstEpisode) + " = " + format_number(worst, 3) +
            " SE (holds if ≤ 3 SE)"));
  }
  // How Q-learning's peak depends on the number of B's actions.
  if (left.size() == 2) {
    Table sens;
    sens.id = "actions-in-b";
    sens.title = "Q-learning's peak against the number of actions in B (" +
                 std::to_string(sensitivity_runs) + " runs each; 10: the runs above)";
    sens.columns = {"actions in B", "peak % left", "at episode", "% left at episode 300"};
    auto row = [&](int actions, const std::vector<std::int64_t>& count, int n) {
      int peak = 1;
      for (int e = 2; e <= kEpisodes; ++e)
        if (count[static_cast<std::size_t>(e - 1)] > count[static_cast<std::size_t>(peak - 1)])
          peak = e;
      const Summary p = proportion_estimate(count[static_cast<std::size_t>(peak - 1)], n);
      const Summary end = proportion_estimate(count.back(), n);
      sens.rows.push_back(
          {number_cell(actions),
           Cell{format_fixed(100 * p.mean, 1) + " ± " + format_fixed(100 * p.standard_error(), 1),
                100 * p.mean},
           number_cell(peak), Cell{format_fixed(100 * end.mean, 1), 100 * end.mean}});
    };
    for (std::size_t j = 0; j < kSensitivityActions.size() && !res.partial; ++j) {
      problems::MaxBiasParams q = params;
      q.actions = kSensitivityActions[j];
      const problems::MaxBiasNormalEnvironment eq(q);
      LearnerConfig config;
      config.algorithm = "q-learning";
      config.alpha = StepSize::constant(kAlpha);
      config.exploration = Exploration::epsilon_greedy(Schedule::constant(kEpsilon));
      ExperimentOptions o;
      o.runs = sensitivity_runs;
      o.seed = options.seed;
      o.threads = options.threads;
      o.episodes = kEpisodes;
      auto staged = progress.run(2 + j, eq, config, o, res);
      if (!staged) break;
      const ExperimentResult& r = *staged;
      std::vector<std::int64_t> count(kEpisodes, 0);
      for (const RunRecord& run : r.runs)
        for (int e = 0; e < kEpisodes; ++e)
          count[static_cast<std::size_t>(e)] +=
              run.episode_length[static_cast<std::size_t>(e)] == 2;
      if (kSensitivityActions[j] > params.actions && sens.rows.size() == j)
        row(params.actions, left[0], runs);
      row(kSensitivityActions[j], count, sensitivity_runs);
    }
    if (!res.partial && sens.rows.size() == kSensitivityActions.size())
      row(params.actions, left[0], runs);
    res.tables.push_back(std::move(sens));
  }
  // The reward law: the normal itself against the 7-point Gauss–Hermite law of the explicit
  // model (same mean and variance, thinner tails), Q-learning with the same runs and seed.
  if (left.size() == 2 && !res.partial) {
    const Mdp mgh = problems::max_bias(params);
    const MdpEnvironment egh(mgh);
    LearnerConfig config;
    config.algorithm = "q-learning";
    config.alpha = StepSize::constant(kAlpha);
    config.exploration = Exploration::epsilon_greedy(Schedule::constant(kEpsilon));
    ExperimentOptions o;
    o.runs = runs;
    o.seed = options.seed;
    o.threads = options.threads;
    o.episodes = kEpisodes;
    if (auto staged = progress.run(2 + kSensitivityActions.size(), egh, config, o, res)) {
      std::vector<std::int64_t> count(kEpisodes, 0);
      for (const RunRecord& run : staged->runs)
        for (int e = 0; e < kEpisodes; ++e)
          count[static_cast<std::size_t>(e)] +=
              run.episode_length[static_cast<std::size_t>(e)] == 2;
      Table law;
      law.id = "reward-law";
      law.title = "Q-learning's % left from A by the law of B's rewards (" + std::to_string(runs) +
                  " runs each)";
      law.columns = {"B's rewards", "e=5", "e=10", "e=20", "e=50", "e=300"};
      auto row = [&](const std::string& name, const std::vector<std::int64_t>& c) {
        std::vector<Cell> r{text_cell(name)};
        for (int e : {5, 10, 20, 50, 300}) {
          const Summary p = proportion_estimate(c[static_cast<std::size_t>(e - 1)], runs);
          r.push_back(Cell{
              format_fixed(100 * p.mean, 1) + " ± " + format_fixed(100 * p.standard_error(), 1),
              100 * p.mean});
        }
        law.rows.push_back(std::move(r));
      };
      row("N(−0.1, 1) drawn (the runs above)", left[0]);
      row("7-point Gauss–Hermite law", count);
      res.tables.push_back(std::move(law));
    }
  }
  res.notes.push_back(
      "The book's B has \"many\" actions without a number; mdplab (like Zhang's replication) uses "
      "10. The peak depends on it (see the table above).");
  res.notes.push_back(
      "An explicit finite MDP cannot hold a continuous reward: the learner's environment draws "
      "B's rewards from N(−0.1, 1) (problems::MaxBiasNormalEnvironment) while the exact model "
      "keeps their expectation; the explicit 7-point Gauss–Hermite law, with thinner tails, "
      "gives a smaller bias (the reward-law table).");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
