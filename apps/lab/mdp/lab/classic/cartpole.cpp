#include "mdp/lab/classic/cartpole.hpp"

#include "mdp/lab/cartpole_experiment.hpp"

namespace mdp::classic {

namespace {

constexpr int kDefaultRuns = 20;
constexpr double kSolved = 195.0;   // CartPole-v0's reward threshold (100-episode average)
constexpr int kSolvedWindow = 100;  // the consecutive episodes it averages over
const std::string kSolvedText = format_number(kSolved);

}  // namespace

ExperimentInfo cartpole_info() {
  ExperimentInfo i;
  i.name = "cartpole";
  i.title = "Q-learning on the tabular cart-pole: constant ε vs GLIE, zero vs optimistic Q0";
  i.source = "mdplab's cart-pole (docs/pendulum.md), not a figure of the book";
  i.description =
      "Gymnasium's cart-pole cut into 6 cells per variable; tabular Q-learning (α 0.1, γ 0.99, "
      "200-step episodes) with constant ε = 0.1 or GLIE ε_k = 100/(100+k), from Q0 = 0 "
      "(pessimistic: every true value is positive) or from the optimistic Q0 = 1/(1−γ): the "
      "moving-average return over 1000 episodes. `mdplab experiment cartpole --help` lists its "
      "own options (bins, episodes, ε, …).";
  i.default_runs = kDefaultRuns;
  i.typical_time = "about 1 s";
  i.published = {{"CartPole-v0 solved",
                  "average return ≥ " + kSolvedText + " over " + std::to_string(kSolvedWindow) +
                      " consecutive episodes",
                  PublishedKind::text, "Gymnasium's CartPole-v0 reward threshold"}};
  i.run = [](const RunOptions& o) { return cartpole(o); };
  return i;
}

Result cartpole(const RunOptions& options) {
  const int runs = resolve_runs(options, kDefaultRuns, "cartpole");
  lab::CartPoleExperimentOptions o;
  o.runs = runs;
  o.seed = options.seed;
  o.threads = options.threads;
  if (options.on_progress)
    o.progress = [&](std::int64_t done, std::int64_t total) {
      return options.on_progress(total > 0 ? static_cast<double>(done) / static_cast<double>(total)
                                           : 0.0);
    };
  const lab::CartPoleExperimentResult r = lab::run_cartpole_experiment(o);
  const auto& used = r.options;

  Result res = start_result(cartpole_info(), cartpole_info().source, runs, options.seed);
  res.threads = r.threads;
  res.seconds = r.seconds;
  res.partial = r.partial;
  res.settings = {
      {"task", "cart-pole (Gymnasium constants), " + std::to_string(used.discretisation.bins) +
                   " cells per variable, " + std::to_string(used.max_steps) +
                   "-step episodes, +1 per step"},
      {"method",
       "Q-learning, α = " + format_number(used.alpha) + ", γ = " + format_number(used.gamma)},
      {"configurations",
       "ε = " + format_number(used.epsilon) + " or ε_k = " + format_number(used.glie_b) + "/(" +
           format_number(used.glie_b) + "+k); Q0 = 0 or " + format_number(used.optimistic_value)},
      {"episodes per run", std::to_string(used.episodes)},
      {"runs", std::to_string(runs) + " per configuration"},
      {"measure", "return per episode, mean over runs, moving average over " +
                      std::to_string(used.window) + " episodes"}};

  Plot plot;
  plot.id = "moving-average";
  plot.title = "Cart-pole: moving-average return (" + std::to_string(used.window) +
               " episodes, mean over runs)";
  plot.x_label = "episodes";
  plot.y_label = "return";
  plot.reference = kSolved;
  plot.reference_label = "CartPole-v0 solved (" + kSolvedText + ")";
  Table summary;
  summary.id = "summary";
  summary.title = "Last-window return, threshold, greedy test";
  summary.columns = {"configuration", "last-window return (95% CI)",
                     "first episode at " + kSolvedText, "greedy length",
                     "greedy solves every test"};
  for (const auto& c : r.configs) {
    Curve curve;
    curve.name = c.label;
    for (std::size_t e = 0; e < c.moving_average.size(); ++e) {
      curve.x.push_back(static_cast<double>(e + 1));
      curve.y.push_back(c.moving_average[e]);
    }
    plot.curves.push_back(std::move(curve));
    summary.rows.push_back(
        {text_cell(c.label),
         Cell{format_number(c.final_return, 4) + " ± " + format_number(c.final_return_ci, 2),
              c.final_return},
         c.episodes_to_195 >= 0 ? number_cell(static_cast<double>(c.episodes_to_195))
                                : text_cell("never"),
         number_cell(c.greedy_length, 4),
         text_cell(std::to_string(c.greedy_solved_runs) + " / " + std::to_string(runs))});
    Check row =
        info_row("final-" + c.label, c.label + ": last-window return", kSolvedText + " (solved)",
                 format_number(c.final_return, 4) + " ± " + format_number(c.final_return_ci, 2) +
                     " (95% CI)",
                 "Gymnasium's CartPole-v0 threshold",
                 c.episodes_to_195 >= 0
                     ? "reaches " + kSolvedText + " at episode " + std::to_string(c.episodes_to_195)
                     : "does not reach " + kSolvedText + " within the episodes run");
    row.measured_value = c.final_return;
    row.published_value = kSolved;
    res.checks.push_back(std::move(row));
  }
  res.plots.push_back(std::move(plot));
  res.tables.push_back(std::move(summary));
  res.notes.push_back(
      "The cart-pole is an environment, not an explicit MDP (the cell does not determine the next "
      "cell's distribution), so there is no exact reference: see docs/pendulum.md.");
  return res;
}

}  // namespace mdp::classic
