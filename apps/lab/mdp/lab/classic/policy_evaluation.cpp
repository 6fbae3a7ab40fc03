#include "mdp/lab/classic/policy_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/reference.hpp"
#include "mdp/model/policy.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

// Figure 4.1's value tables, row by row (the printed numbers; ∞ is the converged v_π).
struct BookTable {
  int k;  // sweeps; -1 for ∞
  double v[16];
};
const std::vector<BookTable> kBook{{1,
                                    {0.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0,
                                     -1.0, -1.0, -1.0, -1.0, -1.0, 0.0}},
                                   {2,
                                    {0.0, -1.7, -2.0, -2.0, -1.7, -2.0, -2.0, -2.0, -2.0, -2.0,
                                     -2.0, -1.7, -2.0, -2.0, -1.7, 0.0}},
                                   {3,
                                    {0.0, -2.4, -2.9, -3.0, -2.4, -2.9, -3.0, -2.9, -2.9, -3.0,
                                     -2.9, -2.4, -3.0, -2.9, -2.4, 0.0}},
                                   {10,
                                    {0.0, -6.1, -8.4, -9.0, -6.1, -7.7, -8.4, -8.4, -8.4, -8.4,
                                     -7.7, -6.1, -9.0, -8.4, -6.1, 0.0}},
                                   {-1,
                                    {0.0, -14.0, -20.0, -22.0, -14.0, -18.0, -20.0, -20.0, -20.0,
                                     -20.0, -18.0, -14.0, -22.0, -20.0, -14.0, 0.0}}};
constexpr double kPrinted = 0.05;  // printed to one decimal: |true − printed| ≤ 0.05
// Example 4.1: the greedy policy is optimal from this sweep on.
constexpr int kGreedyOptimalFrom = 3;

// The book's typography: a true minus sign.
std::string book_number(double x) {
  std::string text = format_number(x);
  if (text.front() == '-') text.replace(0, 1, "−");
  return text;
}

// The printed table for k sweeps (-1: ∞).
const BookTable& book_table(int k) {
  return *std::find_if(kBook.begin(), kBook.end(), [&](const BookTable& b) { return b.k == k; });
}

// The distinct values of the converged table other than the terminal 0, in the table's order
// ("−14, −20, −22, −18") or, `sorted`, from the largest down ("−14, −18, −20, −22").
std::string converged_values_text(bool sorted) {
  std::vector<double> values;
  for (double x : book_table(-1).v)
    if (x != 0.0 && std::find(values.begin(), values.end(), x) == values.end()) values.push_back(x);
  if (sorted) std::sort(values.begin(), values.end(), std::greater<>());
  std::string text;
  for (double x : values) text += (text.empty() ? "" : ", ") + book_number(x);
  return text;
}

// "optimal from the third sweep on".
std::string greedy_claim_text() {
  static const char* const kOrdinals[] = {"zeroth", "first", "second", "third", "fourth"};
  return std::string("optimal from the ") + kOrdinals[kGreedyOptimalFrom] + " sweep on";
}

std::string arrow(const std::string& action) {
  if (action == "left") return "←";
  if (action == "down") return "↓";
  if (action == "right") return "→";
  if (action == "up") return "↑";
  return "?";
}

std::string label(int k) {
  return k < 0 ? "∞" : std::to_string(k);
}

}  // namespace

ExperimentInfo policy_evaluation_info() {
  ExperimentInfo i;
  i.name = "policy-evaluation";
  i.title = "Iterative policy evaluation on the 4×4 gridworld";
  i.source = "Example 4.1, Figure 4.1";
  i.description =
      "The 4×4 gridworld (−1 a move, terminal corners, γ = 1). Two-array sweeps of iterative "
      "policy evaluation of the equiprobable random policy from v = 0: the values after k = 0, "
      "1, 2, 3, 10 sweeps and at convergence, and the greedy policy with respect to each.";
  i.default_runs = 0;
  i.typical_time = "instant";
  std::string sweeps;
  for (const BookTable& b : kBook)
    if (b.k >= 0) sweeps += (sweeps.empty() ? "" : ", ") + std::to_string(b.k);
  i.published = {
      {"values after k = " + sweeps + " sweeps and at convergence", "Figure 4.1's tables",
       PublishedKind::exact, "printed to one decimal (±" + format_number(kPrinted) + ")"},
      {"converged values", converged_values_text(false), PublishedKind::exact, "Figure 4.1, k = ∞"},
      {"greedy policies", greedy_claim_text(), PublishedKind::text, "Example 4.1"}};
  i.run = [](const RunOptions& o) { return policy_evaluation(o); };
  return i;
}

Result policy_evaluation(const RunOptions& options) {
  resolve_runs(options, 0, "policy-evaluation");
  const Stopwatch clock;
  Result res = start_result(policy_evaluation_info(),
                            "Sutton & Barto (2nd ed.), Example 4.1, Figure 4.1", 0, options.seed);
  res.settings = {{"task", "gridworld 4×4 (map sb-4.1), −1 per move, terminal corners, γ = 1"},
                  {"policy", "equiprobable random (each move 1/4)"},
                  {"sweeps", "two arrays (synchronous): v_{k+1} from v_k, eq. 4.5"},
                  {"k = ∞", "exact policy evaluation (solver suite, LU)"}};

  const problems::Problem grid = problems::make_problem("gridworld:map=sb-4.1");
  const Mdp& m = grid.mdp;
  const auto& layout = *grid.grid;
  const StochasticPolicy pi = uniform_policy(m);

  // v_k for k = 0 … 10 by sweeps; Q from the library's Bellman backup (q_values), then the
  // expectation over π (eq. 4.5).
  auto sweep = [&](const std::vector<double>& v) {
    const std::vector<double> q = q_values(m, v);
    std::vector<double> next(v.size(), 0.0);
    for (StateIndex s = 0; s < m.num_states(); ++s)
      for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) next[s] += pi[k] * q[k];
    return next;
  };
  std::vector<std::vector<double>> v{
      std::vector<double>(static_cast<std::size_t>(m.num_states()), 0.0)};
  for (int k = 1; k <= 10; ++k) v.push_back(sweep(v.back()));
  const Evaluation exact = evaluate_policy(m, pi);
  // The sweeps converge: how many until the largest change is below 1e-4 (the book's θ is
  // "a small threshold")?
  int sweeps_to_converge = 0;
  {
    std::vector<double> x = v[0];
    for (;;) {
      std::vector<double> y = sweep(x);
      ++sweeps_to_converge;
      double change = 0.0;
      for (std::size_t s = 0; s < x.size(); ++s) change = std::max(change, std::abs(y[s] - x[s]));
      x = std::move(y);
      if (change < 1e-4 || sweeps_to_converge > 100000) break;
    }
  }
  const ExactReference optimum = control_reference(m, MdpSampler(m).start_distribution());

  auto values_of = [&](int k) -> const std::vector<double>& {
    return k < 0 ? exact.value : v[static_cast<std::size_t>(k)];
  };
  auto cell_state = [&](int cell) { return layout.cell_state[static_cast<std::size_t>(cell)]; };

  const std::vector<int> shown{0, 1, 2, 3, 10, -1};
  for (int k : shown) {
    const std::vector<double>& vk = values_of(k);
    // The greedy actions with respect to v_k (all ties, as the figure draws them).
    const std::vector<double> q = q_values(m, vk);
    Table t;
    t.id = "k-" + (k < 0 ? std::string("inf") : std::to_string(k));
    t.title = "k = " + label(k) + ": v_k (left) and the greedy policy w.r.t. v_k (right)";
    t.columns = {"v", "", "", "", "greedy", "", "", ""};
    int not_optimal = 0;  // states with a greedy action that is not optimal
    for (int r = 0; r < layout.rows; ++r) {
      std::vector<Cell> row;
      for (int c = 0; c < layout.cols; ++c)
        row.push_back(number_cell(vk[cell_state(r * layout.cols + c)], 3, 1));
      for (int c = 0; c < layout.cols; ++c) {
        const StateIndex s = cell_state(r * layout.cols + c);
        if (m.is_terminal(s)) {
          row.push_back(text_cell("■"));
          continue;
        }
        double best = -std::numeric_limits<double>::infinity();
        for (RowIndex j = m.row_begin(s); j < m.row_end(s); ++j) best = std::max(best, q[j]);
        std::string arrows;
        std::vector<RowIndex> greedy;
        for (RowIndex j = m.row_begin(s); j < m.row_end(s); ++j)
          if (q[j] >= best - 1e-9 * (1.0 + std::abs(best))) {
            greedy.push_back(j);
            arrows += arrow(m.row_action_name(j));
          }
        const auto& opt = optimum.optimal_rows[s];
        bool ok = true;
        for (RowIndex j : greedy) ok &= std::find(opt.begin(), opt.end(), j) != opt.end();
        not_optimal += !ok;
        row.push_back(text_cell(arrows));
      }
      t.rows.push_back(std::move(row));
    }
    res.tables.push_back(std::move(t));
    if (k >= 1 || k < 0) {
      const BookTable& book = book_table(k);
      double dev = 0.0;
      for (int cell = 0; cell < 16; ++cell)
        dev = std::max(dev, std::abs(vk[cell_state(cell)] - book.v[cell]));
      Check c = exact_check("values-k-" + (k < 0 ? std::string("inf") : std::to_string(k)),
                            "v_k after k = " + label(k) + " sweeps: max |Δ| over the 16 cells", 0.0,
                            dev, kPrinted + 1e-9,
                            "Figure 4.1's table for k = " + label(k) + " (printed to one decimal)");
      c.published = k < 0 ? converged_values_text(true) + " (table)" : "table (1 decimal)";
      res.checks.push_back(std::move(c));
    }
    const bool claimed = k >= kGreedyOptimalFrom || k < 0;
    Check g = claim_check(
        "greedy-k-" + (k < 0 ? std::string("inf") : std::to_string(k)),
        "greedy policy w.r.t. v_" + label(k), claimed ? "optimal" : "(not claimed)",
        not_optimal == 0 ? std::string("optimal")
                         : "not optimal in " + std::to_string(not_optimal) + " states",
        not_optimal == 0, "Example 4.1: " + greedy_claim_text(),
        "every greedy action (ties included) is an optimal action of the exact solution");
    if (!claimed) g.kind = CheckKind::info, g.pass.reset();
    res.checks.push_back(std::move(g));
  }

  // Convergence of a few cells, sweep by sweep, towards v_π.
  Plot p;
  p.id = "sweeps";
  p.title = "Figure 4.1: v_k of the top row's cells, sweep by sweep";
  p.x_label = "sweep k";
  p.y_label = "v_k(s)";
  std::vector<std::vector<double>> more = v;
  while (more.size() <= 60) more.push_back(sweep(more.back()));
  for (int cell : {1, 2, 3, 5}) {
    Curve c;
    c.name = m.state_name(cell_state(cell)) +
             " (v_π = " + format_number(exact.value[cell_state(cell)], 3) + ")";
    for (std::size_t k = 0; k < more.size(); ++k) {
      c.x.push_back(static_cast<double>(k));
      c.y.push_back(more[k][cell_state(cell)]);
    }
    p.curves.push_back(std::move(c));
  }
  res.plots.push_back(std::move(p));
  res.checks.push_back(
      info_row("sweeps-to-converge", "two-array sweeps until every change < 1e-4", "",
               std::to_string(sweeps_to_converge), "",
               "exact evaluation error bound " + format_number(exact.error_bound, 2)));
  res.notes.push_back(
      "Greedy ties are exact up to rounding (1e-9 relative); the figure draws every tied action. "
      "Some optimal actions are not greedy with respect to v_π (several moves are equally "
      "short); the claim is that every greedy action is optimal.");
  {
    // Cell 1 after two sweeps: a tie the book rounds one way and mdplab the other.
    const double v21 = v[2][cell_state(1)];
    std::string here = format_fixed(v21, 1);
    if (here.front() == '-') here.replace(0, 1, "−");
    res.notes.push_back("k = 2: the value " + book_number(v21) + " is printed " +
                        book_number(book_table(2).v[1]) + " in the book and " + here +
                        " here; both are within the printed precision.");
  }
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic
