#include "mdp/lab/classic/blackjack.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/reference.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/problems/blackjack.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kDefaultRuns = 10;
constexpr std::int64_t kEpisodes = 5'000'000;
const std::vector<std::int64_t> kCheckpoints{1'000,   3'000,     10'000,    30'000,   100'000,
                                             300'000, 1'000'000, 2'000'000, 5'000'000};

std::string card(int d) {
  return d == 1 ? "A" : std::to_string(d);
}

// Figure 5.2's decision states: usable ace or not × player sum 12 … 21 × dealer card A … 10.
constexpr int kStates = 2 * 10 * 10;
const std::string kStatesText = std::to_string(kStates);

// Figure 5.2's π*: the player sums and dealer cards (1 = ace) on which the book sticks; it
// hits on every other decision (sums 12 … 21).
struct StickRegion {
  bool usable;
  int sum_from, sum_to, dealer_from, dealer_to;
};
constexpr StickRegion kBookSticks[] = {{true, 19, 21, 1, 10},
                                       {true, 18, 18, 2, 8},
                                       {false, 17, 21, 1, 10},
                                       {false, 13, 16, 2, 6},
                                       {false, 12, 12, 4, 6}};

// Whether the book sticks on `sum` against dealer card `d`.
bool book_sticks(int sum, int d, bool usable) {
  for (const StickRegion& r : kBookSticks)
    if (r.usable == usable && sum >= r.sum_from && sum <= r.sum_to && d >= r.dealer_from &&
        d <= r.dealer_to)
      return true;
  return false;
}

// "usable ace: stick on 19+, and 18 vs 2–8; no usable ace: stick on 17+, 13–16 vs 2–6, 12 vs
// 4–6": each hand's regions, the one against every dealer card first.
std::string book_policy_text() {
  std::string text;
  for (bool usable : {true, false}) {
    std::vector<std::string> parts;
    for (const StickRegion& r : kBookSticks) {
      if (r.usable != usable) continue;
      if (r.dealer_from == 1 && r.dealer_to == 10) {
        parts.push_back("stick on " + std::to_string(r.sum_from) + "+");
        continue;
      }
      std::string sums = std::to_string(r.sum_from);
      if (r.sum_to != r.sum_from) sums += "–" + std::to_string(r.sum_to);
      parts.push_back(sums + " vs " + card(r.dealer_from) + "–" + card(r.dealer_to));
    }
    text += std::string(text.empty() ? "" : "; ") + (usable ? "usable ace: " : "no usable ace: ");
    for (std::size_t j = 0; j < parts.size(); ++j)
      text += (j == 0 ? "" : parts.size() == 2 ? ", and " : ", ") + parts[j];
  }
  return text;
}

}  // namespace

ExperimentInfo blackjack_info() {
  ExperimentInfo i;
  i.name = "blackjack";
  i.title = "Monte Carlo ES on blackjack";
  i.source = "Example 5.3, Figure 5.2";
  i.description =
      "Blackjack with an infinite deck (the dealer sticks on 17). Monte Carlo with exploring "
      "starts learns Q from sampled games; its greedy policy and V = max_a Q are compared with "
      "the exact optimum of the blackjack MDP (policy iteration), which is checked against the "
      "book's π* first.";
  i.default_runs = kDefaultRuns;
  i.typical_time = "about 3 s";
  i.published = {{"π* (Figure 5.2)", book_policy_text(), PublishedKind::exact,
                  "Figure 5.2, checked against the exact optimum"},
                 {"Monte Carlo ES", "finds π*", PublishedKind::text, "Example 5.3"}};
  i.run = [](const RunOptions& o) { return blackjack(o); };
  return i;
}

Result blackjack(const RunOptions& options) {
  const int runs = resolve_runs(options, kDefaultRuns, "blackjack");
  const Stopwatch clock;
  Result res = start_result(blackjack_info(), "Sutton & Barto (2nd ed.), Example 5.3, Figure 5.2",
                            runs, options.seed);
  res.settings = {
      {"task", "blackjack, infinite deck, dealer sticks on 17, γ = 1 (problems/blackjack)"},
      {"method", "Monte Carlo ES (§5.3): exploring starts, greedy, first-visit averages"},
      {"initial values", "Q = 0"},
      {"episodes per run", std::to_string(kEpisodes)},
      {"runs", std::to_string(runs) + " (the book: one, episodes not stated)"},
      {"reference", "exact optimum by policy iteration (solver suite)"}};

  const problems::Problem bj = problems::blackjack(1.0);
  const Mdp& m = bj.mdp;
  const MdpEnvironment env(m);
  const ExactReference ref = control_reference(m, env.sampler()->start_distribution());
  const ActionIndex hit = *m.find_action("hit"), stick = *m.find_action("stick");
  auto state = [&](int sum, int d, bool usable) {
    return *m.find_state("p" + std::to_string(sum) + "_d" + card(d) + (usable ? "_soft" : "_hard"));
  };
  std::vector<StateIndex> decisions;
  for (int u = 1; u >= 0; --u)
    for (int sum = 12; sum <= 21; ++sum)
      for (int d = 1; d <= 10; ++d) decisions.push_back(state(sum, d, u == 1));

  // The book's π* against the exact optimum.
  int book_agree = 0;
  for (int u = 1; u >= 0; --u)
    for (int sum = 12; sum <= 21; ++sum)
      for (int d = 1; d <= 10; ++d) {
        const StateIndex s = state(sum, d, u == 1);
        const RowIndex row = *m.find_row(s, book_sticks(sum, d, u == 1) ? stick : hit);
        book_agree += ref.optimal_rows[s] == std::vector<RowIndex>{row};
      }
  res.checks.push_back(exact_check("book-policy", "Figure 5.2's π* vs the exact optimum (states)",
                                   kStates, book_agree, 0.0, "Figure 5.2, transcribed", 3));

  // Monte Carlo ES, with each run's visit counts (for the standard errors of its Q).
  std::vector<std::vector<std::int64_t>> visits(static_cast<std::size_t>(runs));
  std::vector<std::vector<double>> agreement(static_cast<std::size_t>(runs));
  std::vector<std::vector<double>> value_rms(static_cast<std::size_t>(runs));
  const ActionLayout layout(env);
  auto agree_and_error = [&](const Learner& l, double& agree, double& rms) {
    const std::vector<int> g = l.greedy_actions();
    const std::vector<double> q = l.action_values();
    int same = 0;
    double ss = 0.0;
    for (StateIndex s : decisions) {
      const RowIndex row = m.row_begin(s) + g[s];
      const auto& opt = ref.optimal_rows[s];
      same += std::find(opt.begin(), opt.end(), row) != opt.end();
      const double v = std::max(q[layout.begin(s)], q[layout.begin(s) + 1]);
      ss += (v - ref.v[s]) * (v - ref.v[s]);
    }
    agree = same / static_cast<double>(kStates);
    rms = std::sqrt(ss / kStates);
  };
  LearnerConfig config;
  config.algorithm = "mc-es";
  ExperimentOptions o;
  o.runs = runs;
  o.seed = options.seed;
  o.threads = options.threads;
  o.episodes = kEpisodes;
  o.checkpoints = kCheckpoints;
  StageProgress progress(options, {1.0});
  o.on_progress = progress.callback(0);
  if (!progress.begin(0)) {
    res.partial = true;
    res.seconds = clock.seconds();
    return res;
  }
  o.on_learner = [&](std::size_t run, Learner& l) {
    visits[run].assign(static_cast<std::size_t>(layout.num_slots()), 0);
    l.set_update_observer([&v = visits[run], &layout](const UpdateRecord& u) {
      ++v[static_cast<std::size_t>(layout.begin(u.state) + u.action)];
    });
  };
  o.on_checkpoint = [&](const CheckpointEvent& e, const Learner& l) {
    double a = 0.0, r = 0.0;
    agree_and_error(l, a, r);
    agreement[e.run].push_back(a);
    value_rms[e.run].push_back(r);
  };
  const ExperimentResult result = run_experiment(env, config, o);
  res.threads = result.threads;
  res.partial = result.partial;

  // The curves over the checkpoints every run reached.
  std::size_t reached = kCheckpoints.size();
  for (const auto& a : agreement) reached = std::min(reached, a.size());
  Plot pa;
  pa.id = "agreement";
  pa.title = "Monte Carlo ES: greedy policy agreeing with π* (" + kStatesText + " decision states)";
  pa.x_label = "episodes";
  pa.y_label = "% of states where the greedy action is optimal";
  pa.log_x = true;
  pa.y_min = 0.0;
  pa.y_max = 100.0;
  Plot pv;
  pv.id = "value-error";
  pv.title = "Monte Carlo ES: RMS error of V = max_a Q against V*";
  pv.x_label = "episodes";
  pv.y_label = "RMS error over the " + kStatesText + " decision states";
  pv.log_x = pv.log_y = true;
  Curve ca{"mean over runs", {}, {}, {}, {}}, cv{"mean over runs", {}, {}, {}, {}};
  Table ct;
  ct.id = "convergence";
  ct.title = "Agreement with π* and value error by episodes (mean ± SE over runs)";
  ct.columns = {"episodes", "states agreeing", "RMS error of V"};
  for (std::size_t j = 0; j < reached; ++j) {
    std::vector<double> a, r;
    for (int i = 0; i < runs; ++i) {
      a.push_back(100 * agreement[static_cast<std::size_t>(i)][j]);
      r.push_back(value_rms[static_cast<std::size_t>(i)][j]);
    }
    const Summary ea = summarize(a), er = summarize(r);
    ca.x.push_back(static_cast<double>(kCheckpoints[j]));
    ca.y.push_back(ea.mean);
    cv.x.push_back(static_cast<double>(kCheckpoints[j]));
    cv.y.push_back(er.mean);
    ct.rows.push_back(
        {number_cell(static_cast<double>(kCheckpoints[j]), 7),
         Cell{format_fixed(ea.mean, 1) + "% ± " + format_fixed(ea.standard_error(), 1), ea.mean},
         Cell{format_number(er.mean, 3) + " ± " + format_number(er.standard_error(), 2), er.mean}});
  }
  pa.curves.push_back(std::move(ca));
  pv.curves.push_back(std::move(cv));
  res.plots.push_back(std::move(pa));
  res.plots.push_back(std::move(pv));
  res.tables.push_back(std::move(ct));
  if (res.partial) {
    res.seconds = clock.seconds();
    return res;
  }

  // Final policies: agreement, and whether each disagreement is a near tie — the exact gap
  // |Q*(hit) − Q*(stick)| within 3 standard errors of the learned difference, each return being
  // in [−1, 1] (variance ≤ 1), so SE ≤ √(1/N_hit + 1/N_stick).
  std::vector<double> agree_final, rms_final, max_final;
  int disagreements = 0, near_ties = 0;
  double widest = 0.0;
  std::string widest_at;
  for (int i = 0; i < runs; ++i) {
    const RunRecord& run = result.runs[static_cast<std::size_t>(i)];
    int same = 0;
    double ss = 0.0, mx = 0.0;
    for (StateIndex s : decisions) {
      const RowIndex row = m.row_begin(s) + run.greedy[s];
      const auto& opt = ref.optimal_rows[s];
      const std::int64_t b = layout.begin(s);
      const double v = std::max(run.q[b], run.q[b + 1]);
      ss += (v - ref.v[s]) * (v - ref.v[s]);
      mx = std::max(mx, std::abs(v - ref.v[s]));
      if (std::find(opt.begin(), opt.end(), row) != opt.end()) {
        ++same;
        continue;
      }
      ++disagreements;
      const double gap = std::abs(ref.q[m.row_begin(s)] - ref.q[m.row_begin(s) + 1]);
      const auto n0 = static_cast<double>(visits[static_cast<std::size_t>(i)][b]);
      const auto n1 = static_cast<double>(visits[static_cast<std::size_t>(i)][b + 1]);
      const double se = std::sqrt(1.0 / std::max(1.0, n0) + 1.0 / std::max(1.0, n1));
      near_ties += gap <= 3.0 * se;
      if (gap / se > widest) widest = gap / se, widest_at = m.state_name(s);
    }
    agree_final.push_back(same);
    rms_final.push_back(std::sqrt(ss / kStates));
    max_final.push_back(mx);
  }
  const Summary ea = summarize(agree_final), er = summarize(rms_final), em = summarize(max_final);
  res.checks.push_back(claim_check(
      "mc-es-policy", "Monte Carlo ES's greedy policy vs π*",
      "π* (" + kStatesText + " of " + kStatesText + " states)",
      format_number(ea.mean, 4) + " ± " + format_number(ea.standard_error(), 2) + " of " +
          kStatesText + " (mean over runs)",
      near_ties == disagreements, "Example 5.3",
      std::to_string(disagreements) + " disagreements over " + std::to_string(runs) + " runs, " +
          std::to_string(near_ties) +
          " of them near ties (|Q*(hit) − Q*(stick)| ≤ 3 SE); holds "
          "if all are" +
          (widest_at.empty() ? ""
                             : "; widest " + format_number(widest, 3) + " SE at " + widest_at)));
  res.checks.push_back(info_row(
      "value-rms", "V = max_a Q vs V*: RMS over the " + kStatesText + " states", "0 (V*)",
      format_number(er.mean, 3) + " ± " + format_number(er.standard_error(), 2), "exact optimum",
      "first-visit averages also include the returns of early, "
      "worse policies, which biases Q low"));
  res.checks.push_back(info_row(
      "value-max", "V = max_a Q vs V*: largest error", "0 (V*)",
      format_number(em.mean, 3) + " ± " + format_number(em.standard_error(), 2), "exact optimum"));

  // The policies in the figure's layout: player sum 21 … 12 down, dealer A … 10 across.
  const RunRecord& run0 = result.runs[0];
  for (int u = 1; u >= 0; --u) {
    Table t;
    t.id = std::string(u ? "usable" : "no-usable") + "-ace";
    t.title = std::string(u ? "Usable ace" : "No usable ace") +
              ": π* (exact) | run 0's greedy policy (lower case where it differs) | V* (exact)";
    t.columns = {"sum"};
    for (int d = 1; d <= 10; ++d) t.columns.push_back(card(d));
    t.columns.push_back("|");
    for (int d = 1; d <= 10; ++d) t.columns.push_back(card(d));
    t.columns.push_back("|");
    for (int d = 1; d <= 10; ++d) t.columns.push_back(card(d));
    for (int sum = 21; sum >= 12; --sum) {
      std::vector<Cell> row{number_cell(sum)};
      for (int d = 1; d <= 10; ++d) {
        const StateIndex s = state(sum, d, u == 1);
        row.push_back(text_cell(m.row_action(ref.optimal_rows[s].front()) == stick ? "S" : "H"));
      }
      row.push_back(text_cell("|"));
      for (int d = 1; d <= 10; ++d) {
        const StateIndex s = state(sum, d, u == 1);
        const RowIndex learned = m.row_begin(s) + run0.greedy[s];
        const bool ok = std::find(ref.optimal_rows[s].begin(), ref.optimal_rows[s].end(),
                                  learned) != ref.optimal_rows[s].end();
        const std::string a = m.row_action(learned) == stick ? "S" : "H";
        row.push_back(text_cell(ok ? a : std::string(1, static_cast<char>(a[0] - 'A' + 'a'))));
      }
      row.push_back(text_cell("|"));
      for (int d = 1; d <= 10; ++d) row.push_back(number_cell(ref.v[state(sum, d, u == 1)], 2, 2));
      t.rows.push_back(std::move(row));
    }
    res.tables.push_back(std::move(t));
  }
  res.notes.push_back(
      "Sums below 12 are not decision states (hitting is always right there); the model folds "
      "those hits into its start distribution, so exploring starts cover the book's " +
      kStatesText + " states (and the 10 natural hands, which have one action).");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
