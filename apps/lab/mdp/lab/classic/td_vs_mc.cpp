#include "mdp/lab/classic/td_vs_mc.hpp"

#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/reference.hpp"
#include "mdp/lab/classic/prediction_curves.hpp"
#include "mdp/model/policy.hpp"
#include "mdp/problems/random_walk.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kBookRuns = 100;
constexpr int kEpisodes = 100;
constexpr double kInitialValue = 0.5;
// The book's published values: the true values i/6 (closed form), the RMS error of
// V = kInitialValue against them before learning, and Exercise 6.3's first episode, which
// changes one estimate by 0.05 (the book's run: V(A) → 0.45).
constexpr const char* kTrueValues = "1/6 … 5/6";
constexpr const char* kInitialRmsFormula = "√(1/18)";
const double kInitialRms = std::sqrt(1.0 / 18.0);
constexpr double kFirstChange = 0.05;
constexpr const char* kFirstChangeSource = "Exercise 6.3";
// The statements of the text the claims test, and where they are.
constexpr const char* kTdBetter = "TD consistently better";
constexpr const char* kTdBetterSource = "Example 6.2";
constexpr const char* kRises = "goes down, then up";
constexpr const char* kRisesSource = "Exercise 6.5";
constexpr const char* kCloseToTrue = "close to the true values";
const std::vector<double> kTdAlphas{0.05, 0.1, 0.15};
const std::vector<double> kMcAlphas{0.01, 0.02, 0.03, 0.04};
// The episodes at which "TD was consistently better" is tested, and tabulated.
const std::vector<std::size_t> kClaimEpisodes{10, 25, 50, 100};
const std::vector<std::size_t> kTableEpisodes{0, 1, 10, 25, 50, 75, 100};
// The left graph's snapshots (TD(0), α = 0.1).
const std::vector<std::int64_t> kSnapshots{0, 1, 10, 100};
const char* const kSource = "Sutton & Barto (2nd ed.), Example 6.2";

std::string pm(double mean, double se) {
  return format_number(mean, 3) + " ± " + format_number(se, 2);
}

// "V = 0.5 `versus` 1/6 … 5/6".
std::string initial_against_true(const std::string& versus) {
  return "V = " + format_number(kInitialValue) + " " + versus + " " + kTrueValues;
}

// Exercise 6.3's first episode: "one, by 0.05 (`run`V(A) → 0.45)".
std::string first_change_text(const std::string& run) {
  return "one, by " + format_number(kFirstChange) + " (" + run + "V(A) → " +
         format_number(kInitialValue - kFirstChange) + ")";
}

}  // namespace

ExperimentInfo td_vs_mc_info() {
  ExperimentInfo i;
  i.name = "td-vs-mc";
  i.title = "TD(0) versus constant-α Monte Carlo on the random walk";
  i.source = "Example 6.2 (its two graphs)";
  i.description =
      "The 5-state random walk A–E (start C, +1 on the right end, γ = 1). TD(0) with α = 0.05, "
      "0.1, 0.15 and constant-α every-visit Monte Carlo (eq. 6.1) with α = 0.01 … 0.04 learn "
      "V from V = " +
      format_number(kInitialValue) +
      " for 100 episodes; the RMS error over the five states, averaged over runs, "
      "after every episode (right graph), and one TD(0) run's estimates after 0, 1, 10 and 100 "
      "episodes against the true values " +
      std::string(kTrueValues) + " (left graph).";
  i.default_runs = kBookRuns;
  i.typical_time = "under 0.1 s";
  i.published = {
      {"RMS error before learning",
       std::string(kInitialRmsFormula) + " = " + format_number(kInitialRms), PublishedKind::exact,
       initial_against_true("vs")},
      {"estimates changed by the first episode", first_change_text(""), PublishedKind::exact,
       kFirstChangeSource},
      {"TD vs MC", kTdBetter, PublishedKind::text, kTdBetterSource},
      {"TD α = 0.15", "error " + std::string(kRises) + " again", PublishedKind::text, kRisesSource},
      {"estimates after 100 episodes", std::string(kCloseToTrue) + " " + kTrueValues,
       PublishedKind::text, "left graph"}};
  i.run = [](const RunOptions& o) { return td_vs_mc(o); };
  return i;
}

Result td_vs_mc(const RunOptions& options) {
  const int runs = resolve_runs(options, kBookRuns, "td-vs-mc");
  const Stopwatch clock;
  Result res = start_result(td_vs_mc_info(), kSource, runs, options.seed);

  // The task: A … E between two terminal ends, start in C, +1 on entering the right end.
  const problems::Problem walk = problems::random_walk({5, 0.0, 1.0, 1.0});
  const Mdp& m = walk.mdp;
  const MdpEnvironment env(m);
  std::vector<double> truth(static_cast<std::size_t>(m.num_states()), 0.0);
  for (StateIndex s = 1; s <= 5; ++s) truth[s] = s / 6.0;  // the book's closed form
  const StochasticPolicy walk_policy = uniform_policy(m);  // the one action, "walk"
  const ExactReference ref =
      prediction_reference(m, walk_policy, env.sampler()->start_distribution());

  res.settings = {{"task", "random walk A–E, start C, reward +1 on the right end, γ = 1"},
                  {"TD(0) step sizes α", "0.05, 0.1, 0.15"},
                  {"constant-α MC (every-visit, eq. 6.1) α", "0.01, 0.02, 0.03, 0.04"},
                  {"initial values", "V(s) = " + format_number(kInitialValue)},
                  {"episodes per run", std::to_string(kEpisodes)},
                  {"runs", std::to_string(runs) + " (the book: " + std::to_string(kBookRuns) + ")"},
                  {"measure", "RMS error over the 5 states after each episode, mean over runs"}};

  double true_dev = 0.0;
  for (StateIndex s = 1; s <= 5; ++s) true_dev = std::max(true_dev, std::abs(ref.v[s] - truth[s]));
  res.checks.push_back(exact_check("true-values", "true values: policy evaluation vs i/6 (max |Δ|)",
                                   0.0, true_dev, 1e-12 + ref.error_bound,
                                   "closed form " + std::string(kTrueValues) + " (Example 6.2)"));

  struct Method {
    std::string label, algorithm;
    double alpha;
  };
  std::vector<Method> methods;
  for (double a : kTdAlphas) methods.push_back({"TD α=" + format_number(a), "td0", a});
  for (double a : kMcAlphas)
    methods.push_back({"MC α=" + format_number(a), "mc-constant-alpha", a});

  StageProgress progress(options, std::vector<double>(methods.size(), 1.0));
  std::vector<ErrorCurves> curves;
  std::vector<std::vector<std::vector<double>>> snapshot(static_cast<std::size_t>(runs));
  for (std::size_t k = 0; k < methods.size(); ++k) {
    LearnerConfig config;
    config.algorithm = methods[k].algorithm;
    config.alpha = StepSize::constant(methods[k].alpha);
    config.policy = walk_policy;
    config.initial_value = kInitialValue;
    ExperimentOptions o;
    o.runs = runs;
    o.seed = options.seed;
    o.threads = options.threads;
    o.episodes = kEpisodes;
    o.on_progress = progress.callback(k);
    if (!progress.begin(k)) {
      res.partial = true;
      break;
    }
    if (methods[k].algorithm == "td0" && methods[k].alpha == 0.1) {
      o.checkpoints = kSnapshots;
      o.on_checkpoint = [&](const CheckpointEvent& e, const Learner& l) {
        snapshot[e.run].push_back(l.state_values());
      };
    }
    ErrorCurves c = prediction_error_curves(env, config, truth, o);
    res.threads = c.threads;
    if (!c.complete) {
      res.partial = true;
      break;
    }
    curves.push_back(std::move(c));
  }

  // The right graph: the mean error curves.
  std::vector<MeanCurve> means;
  for (const auto& c : curves) means.push_back(mean_curve(c));
  Plot right;
  right.id = "rms-vs-episodes";
  right.title = "Example 6.2 (right): RMS error averaged over states and runs";
  right.x_label = "walks / episodes";
  right.y_label = "RMS error, averaged over states";
  for (std::size_t k = 0; k < means.size(); ++k) {
    Curve c;
    c.name = methods[k].label;
    for (std::size_t e = 0; e < means[k].mean.size(); ++e) {
      c.x.push_back(static_cast<double>(e));
      c.y.push_back(means[k].mean[e]);
      c.lo.push_back(means[k].mean[e] - 2 * means[k].standard_error[e]);
      c.hi.push_back(means[k].mean[e] + 2 * means[k].standard_error[e]);
    }
    right.curves.push_back(std::move(c));
  }
  res.plots.push_back(std::move(right));

  Table table;
  table.id = "rms";
  table.title = "RMS error (mean ± standard error over runs) after e episodes";
  table.columns = {"method"};
  for (std::size_t e : kTableEpisodes) table.columns.push_back("e=" + std::to_string(e));
  for (std::size_t k = 0; k < means.size(); ++k) {
    std::vector<Cell> row{text_cell(methods[k].label)};
    for (std::size_t e : kTableEpisodes)
      row.push_back(Cell{pm(means[k].mean[e], means[k].standard_error[e]), means[k].mean[e]});
    table.rows.push_back(std::move(row));
  }
  res.tables.push_back(std::move(table));

  if (!curves.empty()) {
    res.checks.push_back(exact_check("rms-episode-0", "RMS error before learning (every method)",
                                     kInitialRms, means[0].mean[0], 1e-12,
                                     initial_against_true("against")));
  }

  // The left graph and Exercise 6.3 (TD(0), α = 0.1 is the second method).
  const bool have_td01 = curves.size() >= 2;
  if (have_td01) {
    int one_change = 0;
    std::string run0;
    for (int i = 0; i < runs; ++i) {
      const auto& before = snapshot[static_cast<std::size_t>(i)][0];
      const auto& after = snapshot[static_cast<std::size_t>(i)][1];
      int changed = 0;
      bool by_005 = true;
      for (StateIndex s = 1; s <= 5; ++s) {
        const double d = after[s] - before[s];
        if (d != 0.0) {
          ++changed;
          by_005 &= std::abs(std::abs(d) - kFirstChange) < 1e-12;
          if (i == 0) run0 = "run 0: V(" + m.state_name(s) + ") → " + format_number(after[s], 3);
        }
      }
      one_change += changed == 1 && by_005;
    }
    res.checks.push_back(claim_check(
        "first-episode", "estimates changed by the first episode (TD(0) α = 0.1)",
        first_change_text("the book's run: "),
        "one, by " + format_number(kFirstChange) + ", in " + std::to_string(one_change) + " of " +
            std::to_string(runs) + " runs (" + run0 + ")",
        one_change == runs, kFirstChangeSource,
        "every TD error is 0 until the walk ends (V = " + format_number(kInitialValue) +
            " everywhere, reward 0), then α·(r − " + format_number(kInitialValue) + ") = ±" +
            format_number(kFirstChange) + " at A or E"));

    Table left;
    left.id = "estimates";
    left.title = "Example 6.2 (left): TD(0) α = 0.1, run 0, estimated value after n episodes";
    left.columns = {"state", "true", "n=0", "n=1", "n=10", "n=100", "mean of runs, n=100"};
    Plot lp;
    lp.id = "estimates";
    lp.title = "Example 6.2 (left): values learned by TD(0), α = 0.1, one run";
    lp.x_label = "state (A = 1 … E = 5)";
    lp.y_label = "estimated value";
    for (std::size_t j = 0; j < kSnapshots.size(); ++j) {
      Curve c;
      c.name = std::to_string(kSnapshots[j]) + (kSnapshots[j] == 1 ? " episode" : " episodes");
      for (StateIndex s = 1; s <= 5; ++s) {
        c.x.push_back(s);
        c.y.push_back(snapshot[0][j][s]);
      }
      lp.curves.push_back(std::move(c));
    }
    Curve tc;
    tc.name = "true values";
    std::vector<double> mean100(6, 0.0);
    double mean_dev = 0.0, run0_dev = 0.0;
    for (StateIndex s = 1; s <= 5; ++s) {
      tc.x.push_back(s);
      tc.y.push_back(truth[s]);
      for (int i = 0; i < runs; ++i)
        mean100[s] += snapshot[static_cast<std::size_t>(i)][3][s] / runs;
      mean_dev += (mean100[s] - truth[s]) * (mean100[s] - truth[s]) / 5;
      run0_dev += (snapshot[0][3][s] - truth[s]) * (snapshot[0][3][s] - truth[s]) / 5;
      std::vector<Cell> row{text_cell(m.state_name(s)), number_cell(truth[s], 3)};
      for (std::size_t j = 0; j < kSnapshots.size(); ++j)
        row.push_back(number_cell(snapshot[0][j][s], 3));
      row.push_back(number_cell(mean100[s], 3));
      left.rows.push_back(std::move(row));
    }
    lp.curves.push_back(std::move(tc));
    res.plots.push_back(std::move(lp));
    res.tables.push_back(std::move(left));
    res.checks.push_back(
        info_row("estimates-100",
                 "estimates after 100 episodes vs the true values (RMS over states)", kCloseToTrue,
                 "run 0: " + format_number(std::sqrt(run0_dev), 2) +
                     "; mean of the runs' estimates: " + format_number(std::sqrt(mean_dev), 2),
                 "left graph",
                 "the mean's error is the bias left from V = " + format_number(kInitialValue) +
                     "; one run adds its noise"));
  }

  // "The TD method was consistently better than the MC method": at each tested episode the
  // best TD curve lies below the best MC curve, judged on the paired per-run differences (run i
  // of every method shares its random numbers' seed).
  if (curves.size() == methods.size()) {
    for (std::size_t e : kClaimEpisodes) {
      std::size_t td = 0, mc = kTdAlphas.size();
      for (std::size_t k = 0; k < kTdAlphas.size(); ++k)
        if (means[k].mean[e] < means[td].mean[e]) td = k;
      for (std::size_t k = kTdAlphas.size(); k < methods.size(); ++k)
        if (means[k].mean[e] < means[mc].mean[e]) mc = k;
      std::vector<double> d;
      for (int i = 0; i < runs; ++i)
        d.push_back(curves[mc].rms[static_cast<std::size_t>(i)][e] -
                    curves[td].rms[static_cast<std::size_t>(i)][e]);
      const Summary est = summarize(d);
      const double z = est.standard_error() > 0 ? est.mean / est.standard_error() : 0.0;
      res.checks.push_back(significance_claim(
          "td-better-" + std::to_string(e), "best TD below best MC at episode " + std::to_string(e),
          kTdBetter,
          methods[td].label + " " + format_number(means[td].mean[e], 3) + " < " +
              methods[mc].label + " " + format_number(means[mc].mean[e], 3),
          z, kTdBetterSource, "paired difference " + format_number(est.mean, 2)));
    }
    // Exercise 6.5: TD at α = 0.15 goes down, then up again.
    const std::size_t k = 2;
    std::size_t low = 0;
    for (std::size_t e = 1; e < means[k].mean.size(); ++e)
      if (means[k].mean[e] < means[k].mean[low]) low = e;
    std::vector<double> d;
    for (int i = 0; i < runs; ++i)
      d.push_back(curves[k].rms[static_cast<std::size_t>(i)][kEpisodes] -
                  curves[k].rms[static_cast<std::size_t>(i)][low]);
    const Summary est = summarize(d);
    const double z = est.standard_error() > 0 ? est.mean / est.standard_error() : 0.0;
    res.checks.push_back(significance_claim(
        "td-0.15-rises", "TD α = 0.15: lowest error before the end, then up again", kRises,
        "lowest " + format_number(means[k].mean[low], 3) + " at episode " + std::to_string(low) +
            ", " + format_number(means[k].mean[kEpisodes], 3) + " at episode 100",
        z, kRisesSource,
        "rise from the lowest point to episode 100 " + format_number(est.mean, 2) +
            " (the lowest point is picked on the same runs: a small bias towards holding)",
        low < static_cast<std::size_t>(kEpisodes)));
  }
  res.notes.push_back(
      "Run i of every method draws from Rng(seed, i); the per-run differences behind the claims "
      "are paired.");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
