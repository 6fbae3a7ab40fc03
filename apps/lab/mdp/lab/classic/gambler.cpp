#include "mdp/lab/classic/gambler.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/problems/gamblers.hpp"
#include "mdp/solve/gauss_seidel.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kGoal = 100;
constexpr double kHeads = 0.4;
constexpr double kTheta = 1e-12;  // value iteration stops when a sweep changes nothing by more
const std::vector<int> kSweeps{1, 2, 3, 32};
const std::vector<int> kCapitals{1, 10, 20, 25, 30, 40, 50, 60, 70, 75, 80, 90, 99};
// Bold play's values (Dubins & Savage), the published V* at three capitals.
constexpr double kV25 = kHeads * kHeads, kV50 = kHeads, kV75 = kHeads + (1 - kHeads) * kHeads;

// The peaks of Figure 4.3's lower graph: the smallest optimal stake at three capitals.
struct Peak {
  int capital, stake;
};
constexpr Peak kPeaks[] = {{25, 25}, {50, 50}, {75, 25}};

// "stake 25 at 25, 50 at 50, 25 at 75" (the published list) or "stakes 25, 50, 25" (a check).
std::string peaks_text(bool with_capitals) {
  std::string text;
  for (const Peak& p : kPeaks) {
    text += text.empty() ? (with_capitals ? "stake " : "stakes ") : ", ";
    text += std::to_string(p.stake) + (with_capitals ? " at " + std::to_string(p.capital) : "");
  }
  return text;
}

}  // namespace

ExperimentInfo gambler_info() {
  ExperimentInfo i;
  i.name = "gambler";
  i.title = "Value iteration on the gambler's problem";
  i.source = "Example 4.3, Figure 4.3";
  i.description =
      "A gambler stakes on coin flips (heads with p_h = 0.4) to reach 100 from capital "
      "1 … 99; V*(s) is the probability of reaching the goal. In-place value iteration from "
      "V = 0: the estimates after sweeps 1, 2, 3 and 32, the final values and the final "
      "policy (the smallest optimal stake, as the figure plots it).";
  i.default_runs = 0;
  i.typical_time = "instant";
  i.published = {
      {"V*(25), V*(50), V*(75)",
       format_number(kV25) + ", " + format_number(kV50) + ", " + format_number(kV75),
       PublishedKind::exact, "bold play: V(50) = p_h, V(25) = p_h², V(75) = p_h + (1 − p_h)p_h"},
      {"final policy", "optimal; bold play among the optimal stakes", PublishedKind::text,
       "Example 4.3 (Dubins & Savage)"},
      {"final policy's peaks", peaks_text(true), PublishedKind::reading,
       "Figure 4.3 (lower graph)"}};
  i.run = [](const RunOptions& o) { return gambler(o); };
  return i;
}

Result gambler(const RunOptions& options) {
  resolve_runs(options, 0, "gambler");
  const Stopwatch clock;
  Result res = start_result(gambler_info(), "Sutton & Barto (2nd ed.), Example 4.3, Figure 4.3", 0,
                            options.seed);
  res.settings = {{"task", "gambler's problem, goal 100, p_h = 0.4, γ = 1, reward +1 at the goal"},
                  {"sweeps", "in place, capital 1 → 99 (the value-iteration box of §4.4)"},
                  {"stopping", "when no estimate changes by more than θ = 1e-12"},
                  {"final policy", "the smallest optimal stake (ties as the figure draws them)"},
                  {"exact solution", "policy iteration (solver suite, certified)"}};

  const Mdp m = problems::gamblers({kGoal, kHeads, 1.0});
  auto capital = [&](int s) { return *m.find_state("capital" + std::to_string(s)); };

  // Value iteration, in place (Gauss–Seidel in state order = capital order).
  std::vector<double> v(static_cast<std::size_t>(m.num_states()), 0.0);
  Policy greedy(v.size(), kNoRow);
  std::vector<std::vector<double>> snapshots;
  int sweeps = 0, converged = 0;  // converged: the first sweep that changed nothing by > θ
  for (;;) {
    double lo = 0.0, hi = 0.0;
    gauss_seidel_sweep(m, v, greedy, lo, hi);
    ++sweeps;
    if (std::find(kSweeps.begin(), kSweeps.end(), sweeps) != kSweeps.end()) snapshots.push_back(v);
    const double change = std::max(std::abs(lo), std::abs(hi));
    if (change <= kTheta && converged == 0) converged = sweeps;
    if ((converged > 0 && sweeps >= kSweeps.back()) || sweeps >= 100000) break;
  }

  // The exact solution, its optimal stakes, and bold play.
  SolveOptions so;
  so.epsilon = 1e-12;
  const Solution exact = solve(m, SolveMethod::policy_iteration, so);
  const auto optimal =
      optimal_actions(m, exact.value, optimal_action_tolerance(exact.value, exact.error_bound));
  auto stake_of = [&](RowIndex k) { return std::stoi(m.row_action_name(k).substr(5)); };
  Policy bold(v.size(), kNoRow);
  for (int s = 1; s < kGoal; ++s)
    bold[capital(s)] =
        *m.find_row(capital(s), *m.find_action("stake" + std::to_string(std::min(s, kGoal - s))));
  const Evaluation bold_value = evaluate_policy(m, bold);

  double vi_dev = 0.0, bold_dev = 0.0;
  int bold_optimal = 0;
  for (int s = 1; s < kGoal; ++s) {
    const StateIndex st = capital(s);
    vi_dev = std::max(vi_dev, std::abs(v[st] - exact.value[st]));
    bold_dev = std::max(bold_dev, std::abs(bold_value.value[st] - exact.value[st]));
    bold_optimal +=
        std::find(optimal[st].begin(), optimal[st].end(), bold[st]) != optimal[st].end();
  }
  const double tol = 1e-9;
  res.checks.push_back(exact_check("v-25", "V*(25) after value iteration", kV25, v[capital(25)],
                                   tol, "bold play: p_h²"));
  res.checks.push_back(exact_check("v-50", "V*(50) after value iteration", kV50, v[capital(50)],
                                   tol, "bold play: p_h"));
  res.checks.push_back(exact_check("v-75", "V*(75) after value iteration", kV75, v[capital(75)],
                                   tol, "bold play: p_h + (1 − p_h)p_h"));
  res.checks.push_back(exact_check("vi-vs-exact", "value iteration vs policy iteration (max |Δ|)",
                                   0.0, vi_dev, tol + exact.error_bound, "solver suite (certified)",
                                   2));
  res.checks.push_back(exact_check("bold-value", "value of bold play vs V* (max |Δ|)", 0.0,
                                   bold_dev, tol + exact.error_bound + bold_value.error_bound,
                                   "Dubins & Savage: bold play is optimal for p_h < 1/2", 2));
  res.checks.push_back(
      claim_check("bold-optimal", "bold play among the optimal stakes", "every capital",
                  std::to_string(bold_optimal) + " of 99 capitals", bold_optimal == 99,
                  "Example 4.3", "optimal stakes: Q within the certified tolerance of V*"));
  auto smallest = [&](int s) {
    int best = kGoal;
    for (RowIndex k : optimal[capital(s)]) best = std::min(best, stake_of(k));
    return best;
  };
  bool peaks = true;
  std::string capitals, measured;
  for (const Peak& p : kPeaks) {
    peaks = peaks && smallest(p.capital) == p.stake;
    capitals += (capitals.empty() ? "" : ", ") + std::to_string(p.capital);
    measured += (measured.empty() ? "stakes " : ", ") + std::to_string(smallest(p.capital));
  }
  res.checks.push_back(claim_check("policy-peaks", "final policy at capitals " + capitals,
                                   peaks_text(false), measured, peaks, "Figure 4.3 (lower graph)",
                                   "the smallest optimal stake"));
  res.checks.push_back(info_row("sweeps", "in-place sweeps until no change exceeds 1e-12", "",
                                std::to_string(converged), "",
                                "the book shows sweep 32 as nearly final"));
  {
    double d32 = 0.0;
    for (int s = 1; s < kGoal; ++s)
      d32 = std::max(d32, std::abs(snapshots[3][capital(s)] - exact.value[capital(s)]));
    res.checks.push_back(
        info_row("sweep-32", "sweep 32 vs V* (max |Δ|)", "", format_number(d32, 3), ""));
  }

  Plot values;
  values.id = "values";
  values.title = "Figure 4.3 (upper): value estimates by sweep";
  values.x_label = "capital";
  values.y_label = "value estimates";
  for (std::size_t j = 0; j <= kSweeps.size(); ++j) {
    Curve c;
    c.name = j < kSweeps.size() ? "sweep " + std::to_string(kSweeps[j]) : "final";
    for (int s = 1; s < kGoal; ++s) {
      c.x.push_back(s);
      c.y.push_back(j < kSweeps.size() ? snapshots[j][capital(s)] : v[capital(s)]);
    }
    values.curves.push_back(std::move(c));
  }
  res.plots.push_back(std::move(values));
  Plot policy;
  policy.id = "policy";
  policy.title = "Figure 4.3 (lower): final policy (smallest optimal stake)";
  policy.x_label = "capital";
  policy.y_label = "final policy (stake)";
  Curve pc;
  pc.name = "smallest optimal stake";
  for (int s = 1; s < kGoal; ++s) {
    pc.x.push_back(s);
    pc.y.push_back(smallest(s));
  }
  policy.curves.push_back(std::move(pc));
  res.plots.push_back(std::move(policy));

  Table t;
  t.id = "values";
  t.title = "Value estimates at selected capitals";
  t.columns = {"capital"};
  for (int k : kSweeps) t.columns.push_back("sweep " + std::to_string(k));
  t.columns.push_back("final");
  t.columns.push_back("V* (exact)");
  t.columns.push_back("optimal stakes");
  for (int s : kCapitals) {
    std::vector<Cell> row{number_cell(s)};
    for (const auto& snap : snapshots) row.push_back(number_cell(snap[capital(s)], 4));
    row.push_back(number_cell(v[capital(s)], 6));
    row.push_back(number_cell(exact.value[capital(s)], 6));
    std::vector<int> stakes;
    for (RowIndex k : optimal[capital(s)]) stakes.push_back(stake_of(k));
    std::sort(stakes.begin(), stakes.end());
    std::string list;
    for (int a : stakes) list += (list.empty() ? "" : " ") + std::to_string(a);
    row.push_back(text_cell(list));
    t.rows.push_back(std::move(row));
  }
  res.tables.push_back(std::move(t));
  Table pt;
  pt.id = "policy";
  pt.title = "Final policy: the smallest optimal stake at capital 10·row + column";
  pt.columns = {"capital"};
  for (int c = 0; c < 10; ++c) pt.columns.push_back("+" + std::to_string(c));
  for (int r = 0; r < 10; ++r) {
    std::vector<Cell> row{number_cell(10 * r)};
    for (int c = 0; c < 10; ++c) {
      const int s = 10 * r + c;
      row.push_back(s >= 1 && s < kGoal ? number_cell(smallest(s)) : text_cell(""));
    }
    pt.rows.push_back(std::move(row));
  }
  res.tables.push_back(std::move(pt));
  res.notes.push_back(
      "Many stakes tie for optimal; the figure's jagged policy is one choice among them (the "
      "smallest stake is plotted here). The book's stake of 0 is left out of the model (it never "
      "helps; problems/gamblers.hpp).");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
