// The value-iteration and policy-iteration walkthroughs: every Bellman backup written out
// with its numbers, sweep by sweep (or evaluation and improvement, step by step), to the
// certified end. The numbers are the solvers' own (mdp/solve/backup_trace.hpp).

#include "mdp/lab/walkthrough_dp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "mdp/lab/format.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/backup_trace.hpp"

namespace mdp::lab {

namespace {

// Walkthroughs write out every backup of every sweep: beyond this the text is no longer read.
constexpr mdp::StateIndex kMaxStates = 50;

LoadedModel load_small_model(const DpWalkthroughOptions& a) {
  if (!(a.epsilon > 0.0))
    throw mdp::InvalidArgument("--epsilon must be positive, got " + wnum(a.epsilon));
  ModelSource o = a.model;
  if (o.file.empty() && o.problem.empty()) o.problem = kDpDefaultProblem;
  LoadedModel lm = load_model(o);
  if (lm.mdp.num_states() > kMaxStates)
    throw mdp::InvalidArgument(fmt::format(
        "a walkthrough writes out every backup: '{}' has {} states, more than the {} that can "
        "be read (use `mdplab solve` for large models)",
        lm.source, lm.mdp.num_states(), kMaxStates));
  if (!(lm.mdp.discount() < 1.0))
    throw mdp::InvalidArgument(
        "the walkthroughs of value and policy iteration use discounted models (γ < 1); '" +
        lm.source + "' has discount 1 (`mdplab solve` handles it)");
  return lm;
}

const std::string& sname(const mdp::Mdp& m, mdp::StateIndex s) {
  return m.state_name(s);
}

// "0.9·(2 + 0.9·0) + 0.1·(2 + 0.9·1)": Σ p·(r + γV(s')) with the numbers.
std::string backup_expression(const mdp::ActionBackup& a, double gamma) {
  std::string e;
  for (const auto& t : a.terms) {
    if (!e.empty()) e += " + ";
    e += fmt::format("{}·({} + {}·{})", wnum(t.probability), wnum(t.reward), wnum(gamma),
                     factor(t.next_value));
  }
  return e;
}

nlohmann::json backup_json(const mdp::Mdp& m, const mdp::StateBackup& b) {
  nlohmann::json actions = nlohmann::json::array();
  for (const auto& a : b.actions) {
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& t : a.terms)
      terms.push_back({{"next", sname(m, t.next)},
                       {"p", t.probability},
                       {"r", t.reward},
                       {"v_next", t.next_value}});
    actions.push_back({{"action", m.row_action_name(a.row)},
                       {"expected_reward", a.expected_reward},
                       {"terms", terms},
                       {"q", a.q}});
  }
  nlohmann::json j{{"state", sname(m, b.state)}, {"actions", actions}, {"value", b.value}};
  j["best"] =
      b.best_row == mdp::kNoRow ? nlohmann::json() : nlohmann::json(m.row_action_name(b.best_row));
  return j;
}

nlohmann::json values_json(const mdp::Mdp& m, const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::object();
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    j[sname(m, s)] = v[static_cast<std::size_t>(s)];
  return j;
}

nlohmann::json policy_json(const mdp::Mdp& m, const mdp::Policy& p) {
  nlohmann::json j = nlohmann::json::object();
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const mdp::RowIndex k = p[static_cast<std::size_t>(s)];
    j[sname(m, s)] = k == mdp::kNoRow ? nlohmann::json() : nlohmann::json(m.row_action_name(k));
  }
  return j;
}

std::string values_text(const mdp::Mdp& m, const std::vector<double>& v, const std::string& label) {
  std::string out;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    out += fmt::format("{}{}({}) = {}", s ? ", " : "", label, sname(m, s),
                       wnum(v[static_cast<std::size_t>(s)]));
  return out;
}

std::string policy_text(const mdp::Mdp& m, const mdp::Policy& p) {
  std::string out;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const mdp::RowIndex k = p[static_cast<std::size_t>(s)];
    out += fmt::format("{}{} → {}", s ? ", " : "", sname(m, s),
                       k == mdp::kNoRow ? std::string("(terminal)") : m.row_action_name(k));
  }
  return out;
}

// The backups of every state, aligned: state, action, Σ p·(r + γV) = Q, and a mark.
// `mark(state backup, action backup)` returns the text after the Q value.
template <class Mark>
std::string backups_text(const mdp::Mdp& m, const std::vector<mdp::StateBackup>& backups,
                         const std::string& value_label, Mark mark) {
  const double gamma = m.discount();
  std::size_t sw = 0, aw = 0, ew = 0;
  for (const auto& b : backups) {
    sw = std::max(sw, display_width(sname(m, b.state)));
    for (const auto& a : b.actions) {
      aw = std::max(aw, display_width(m.row_action_name(a.row)));
      ew = std::max(ew, display_width(backup_expression(a, gamma)));
    }
  }
  std::string out;
  for (const auto& b : backups) {
    if (b.actions.empty()) {
      out += fmt::format("  {}  terminal: {}({}) = 0\n", pad_to(sname(m, b.state), sw), value_label,
                         sname(m, b.state));
      continue;
    }
    for (std::size_t i = 0; i < b.actions.size(); ++i) {
      const auto& a = b.actions[i];
      out += fmt::format("  {}  {}  {} = {}{}\n", pad_to(i == 0 ? sname(m, b.state) : "", sw),
                         pad_to(m.row_action_name(a.row), aw),
                         pad_to(backup_expression(a, gamma), ew), wnum(a.q), mark(b, a));
    }
    if (!value_label.empty())
      out += fmt::format("  {}  {}({}) = {}\n", std::string(sw, ' '), value_label,
                         sname(m, b.state), wnum(b.value));
  }
  return out;
}

std::string sense_note(const mdp::Mdp& m) {
  return m.sense() == mdp::Sense::cost
             ? "This model minimises costs: they are shown negated, as rewards to maximise.\n"
             : "";
}

// The page's layout of a DP walkthrough: the model's states, two columns, its grid if any.
PageLayout dp_layout(const LoadedModel& lm, std::vector<std::string> columns) {
  return {lm.mdp.state_names(), std::move(columns), lm.grid};
}

// The action names of `policy` per state ("" for a terminal state), for the page's arrows.
std::vector<std::string> policy_names(const mdp::Mdp& m, const mdp::Policy& p) {
  std::vector<std::string> out;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const mdp::RowIndex k = p[static_cast<std::size_t>(s)];
    out.push_back(k == mdp::kNoRow ? std::string() : m.row_action_name(k));
  }
  return out;
}

// Value iteration's box (Sutton & Barto §4.4, Puterman §6.3), with the span stopping rule.
const std::vector<std::string> kValueIterationCode{
    "Input: ε > 0; V(s) ← 0 for every state s",
    "repeat (one sweep):",
    "  for each state s:",
    "    V_new(s) ← max_a Σ_s' p(s'|s,a)·[r(s,a,s') + γ·V(s')]",
    "  Δ ← V_new − V;  V ← V_new",
    "until sp(Δ) = max Δ − min Δ < ε(1−γ)/γ",
    "output V with the bounds V + γ/(1−γ)·[min Δ, max Δ], and the greedy policy",
};

// Policy iteration's box (Sutton & Barto §4.3, Puterman §6.4).
const std::vector<std::string> kPolicyIterationCode{
    "π ← the policy greedy for V = 0",
    "repeat:",
    "  evaluation: solve v_π = r_π + γ·P_π·v_π, i.e. (I − γP_π)·v = r_π",
    "  improvement: for each state s:",
    "    π'(s) ← argmax_a Σ_s' p(s'|s,a)·[r(s,a,s') + γ·v_π(s')]",
    "  if π'(s) = π(s) in every state: stop, π is optimal",
    "  π ← π'",
};

nlohmann::json model_setup(const LoadedModel& lm) {
  const mdp::Mdp& m = lm.mdp;
  nlohmann::json states = nlohmann::json::array();
  for (const auto& s : m.state_names()) states.push_back(s);
  return {{"model", lm.source},
          {"states", states},
          {"discount", m.discount()},
          {"sense", m.sense() == mdp::Sense::cost ? "cost" : "reward"}};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// value-iteration

Narration narrate_value_iteration(const ValueIterationWalkthroughOptions& a) {
  const LoadedModel lm = load_small_model(a);
  const mdp::Mdp& m = lm.mdp;
  mdp::SolveOptions so;
  so.epsilon = a.epsilon;
  const mdp::ValueIterationTrace t = mdp::trace_value_iteration(m, so);
  const double gamma = m.discount();
  const double c = gamma / (1.0 - gamma);

  Narration n;
  n.name = "value-iteration";
  n.intro = fmt::format(
      "Value iteration on {} ({} states), γ = {}\n"
      "{}"
      "Each sweep applies the Bellman optimality backup to every state (Sutton & Barto 2nd ed.\n"
      "eq. 4.10; Puterman §6.3), starting from V_0 = 0:\n"
      "  V_n(s) = max_a Σ_s' p(s'|s,a)·(r(s,a,s') + γ·V_{{n-1}}(s'))\n"
      "Each term below is p·(r + γ·V_{{n-1}}(s')). Sweeping stops when the span of the change\n"
      "Δ = V_n − V_{{n-1}}, sp(Δ) = max Δ − min Δ, is below ε(1−γ)/γ = {} (ε = {}); the\n"
      "MacQueen bounds then certify V* (Puterman §6.6.3).\n\n",
      lm.source, m.num_states(), wnum(gamma), sense_note(m), wnum(t.threshold, 3), wnum(t.epsilon));
  n.setup = model_setup(lm);
  n.setup["epsilon"] = t.epsilon;
  n.setup["threshold"] = t.threshold;

  NarrationSection sec;
  sec.key = "sweeps";
  sec.noun = "sweeps";
  for (const auto& sw : t.sweeps) {
    const std::int64_t k = sw.record.iteration;
    std::string text = fmt::format("Sweep {}: from {}\n", k,
                                   values_text(m, sw.before, fmt::format("V_{}", k - 1)));
    text += backups_text(m, sw.backups, fmt::format("V_{}", k),
                         [](const mdp::StateBackup& b, const mdp::ActionBackup& ab) {
                           return b.best_row == ab.row && b.actions.size() > 1 ? "   ← max" : "";
                         });
    std::string deltas;
    for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
      const auto i = static_cast<std::size_t>(s);
      deltas += fmt::format("{}{} {}", s ? ", " : "", sname(m, s),
                            signed_num(sw.after[i] - sw.before[i]));
    }
    const double span = sw.delta_max - sw.delta_min;
    text +=
        fmt::format("  Δ: {}; sp(Δ) = {} {} {}: {}\n\n", deltas, wnum(span), sw.stops ? "<" : "≥",
                    wnum(t.threshold, 3), sw.stops ? "stop" : "sweep again");
    nlohmann::json backups = nlohmann::json::array();
    for (const auto& b : sw.backups) backups.push_back(backup_json(m, b));
    StepView view;
    view.title = fmt::format("Sweep {}: V_{} from V_{}", k, k, k - 1);
    std::vector<double> delta(sw.after.size());
    for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = sw.after[i] - sw.before[i];
    view.values = {sw.after, delta};
    for (const auto& b : sw.backups)
      view.arrows.push_back(b.best_row == mdp::kNoRow ? std::string()
                                                      : m.row_action_name(b.best_row));
    // Every state is backed up in a sweep: the one whose value moved most is marked.
    std::size_t most = 0;
    for (std::size_t i = 1; i < delta.size(); ++i)
      if (std::abs(delta[i]) > std::abs(delta[most])) most = i;
    view.highlight = {static_cast<mdp::StateIndex>(most)};
    view.mark = "largest change";
    view.computation = computation_lines(text);
    view.line = sw.stops ? 5 : 3;
    sec.steps.push_back({text,
                         {{"sweep", k},
                          {"before", values_json(m, sw.before)},
                          {"backups", backups},
                          {"after", values_json(m, sw.after)},
                          {"delta_min", sw.delta_min},
                          {"delta_max", sw.delta_max},
                          {"span", span},
                          {"max_change", sw.record.max_change},
                          {"policy_changes", sw.record.policy_changes},
                          {"stops", sw.stops}},
                         std::move(view)});
  }
  sec.pseudocode = kValueIterationCode;
  n.sections.push_back(std::move(sec));
  n.page = dp_layout(lm, {"V", "Δ"});

  const mdp::Solution& sol = t.solution;
  const auto& last = t.sweeps.back();
  std::vector<std::vector<std::string>> rows{
      {"state", "lower bound", "V (midpoint)", "upper bound"}};
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const auto i = static_cast<std::size_t>(s);
    rows.push_back(
        {sname(m, s), wnum(sol.lower[i], 12), wnum(sol.value[i], 12), wnum(sol.upper[i], 12)});
  }
  n.conclusion = fmt::format(
      "Stopped after sweep {}: sp(Δ) = {} < {}.\n"
      "Certified bounds (MacQueen 1966; Puterman Theorem 6.6.3), with γ/(1−γ) = {}:\n"
      "  V_N(s) + γ/(1−γ)·min Δ ≤ V*(s) ≤ V_N(s) + γ/(1−γ)·max Δ,\n"
      "  min Δ = {}, max Δ = {}, widened by {} for the rounding of the last backup:\n\n"
      "{}\n"
      "Every value is within {} of V* (ε = {}), and the policy greedy for V_{{N-1}} is ε-optimal:\n"
      "  {}\n",
      sol.iterations, wnum(last.delta_max - last.delta_min, 3), wnum(t.threshold, 3), wnum(c),
      wnum(last.delta_min, 6), wnum(last.delta_max, 6), wnum(t.rounding_allowance, 2), table(rows),
      num(sol.error_bound, 3), wnum(t.epsilon), policy_text(m, sol.policy));
  n.result = {{"sweeps", sol.iterations},
              {"span", last.delta_max - last.delta_min},
              {"factor", c},
              {"delta_min", last.delta_min},
              {"delta_max", last.delta_max},
              {"rounding_allowance", t.rounding_allowance},
              {"lower", values_json(m, sol.lower)},
              {"value", values_json(m, sol.value)},
              {"upper", values_json(m, sol.upper)},
              {"error_bound", sol.error_bound},
              {"policy", policy_json(m, sol.policy)}};
  return n;
}

// ---------------------------------------------------------------------------------------------
// policy-iteration

namespace {

// "0.19·v(high) − 0.09·v(low) = 2"
std::string equation_text(const mdp::Mdp& m, const mdp::LinearEquation& e) {
  std::string out;
  for (const auto& [col, coef] : e.coefficients) {
    const std::string term = fmt::format("{}·v({})", wnum(std::abs(coef)), sname(m, col));
    if (out.empty())
      out = (coef < 0 ? "-" : "") + term;
    else
      out += (coef < 0 ? " - " : " + ") + term;
  }
  return out + " = " + wnum(e.rhs);
}

// "v(high) = 2 + 0.9·(0.9·v(high) + 0.1·v(low))": the Bellman equation of π at s (eq. 4.4).
std::string bellman_equation_text(const mdp::Mdp& m, const mdp::LinearEquation& e) {
  if (e.row == mdp::kNoRow) return fmt::format("v({}) = 0 (terminal)", sname(m, e.state));
  std::string sum;
  for (mdp::NonzeroIndex j = m.nz_begin(e.row); j < m.nz_end(e.row); ++j)
    sum += fmt::format("{}{}·v({})", sum.empty() ? "" : " + ", wnum(m.probabilities()[j]),
                       sname(m, m.next_states()[j]));
  return fmt::format("v({}) = {} + {}·({})", sname(m, e.state), wnum(e.rhs), wnum(m.discount()),
                     sum);
}

}  // namespace

Narration narrate_policy_iteration(const PolicyIterationWalkthroughOptions& a) {
  const LoadedModel lm = load_small_model(a);
  const mdp::Mdp& m = lm.mdp;
  mdp::SolveOptions so;
  so.epsilon = a.epsilon;
  const mdp::PolicyIterationTrace t = mdp::trace_policy_iteration(m, so);
  const double gamma = m.discount();

  Narration n;
  n.name = "policy-iteration";
  n.intro = fmt::format(
      "Policy iteration on {} ({} states), γ = {}\n"
      "{}"
      "Howard's policy iteration (Sutton & Barto 2nd ed. §4.3; Puterman §6.4): evaluate the\n"
      "policy π exactly by solving its Bellman equations v = r_π + γ·P_π·v (eq. 4.4), a linear\n"
      "system (I − γP_π)·v = r_π; then improve it greedily with\n"
      "  Q(s,a) = Σ_s' p(s'|s,a)·(r(s,a,s') + γ·v_π(s'))\n"
      "and repeat until no state changes its action. It starts from the policy greedy for V = "
      "0.\n\n",
      lm.source, m.num_states(), wnum(gamma), sense_note(m));
  n.setup = model_setup(lm);
  n.setup["epsilon"] = a.epsilon;

  NarrationSection sec;
  sec.key = "iterations";
  sec.noun = "iterations";
  for (const auto& st : t.steps) {
    std::string text =
        fmt::format("Iteration {}: π = {}\n", st.iteration, policy_text(m, st.policy));
    text += "  Evaluation — the Bellman equations of π:\n";
    for (const auto& e : st.system) text += "    " + bellman_equation_text(m, e) + "\n";
    text += "  that is, (I − γP_π)·v = r_π:\n";
    for (const auto& e : st.system) text += "    " + equation_text(m, e) + "\n";
    const auto& ev = st.evaluation;
    text += fmt::format("  Solved ({}; error ≤ {}): {}\n",
                        ev.method == mdp::EvaluationMethod::direct ? "sparse LU, UMFPACK"
                                                                   : mdp::to_string(ev.method),
                        num(ev.error_bound, 2), values_text(m, ev.value, "v_π"));
    text += "  Improvement — Q(s,a) from v_π:\n";
    text +=
        backups_text(m, st.backups, "",
                     [&](const mdp::StateBackup& b, const mdp::ActionBackup& ab) -> std::string {
                       const auto s = static_cast<std::size_t>(b.state);
                       const bool current = st.policy[s] == ab.row;
                       const bool chosen = st.improved[s] == ab.row;
                       if (current && chosen) return b.actions.size() > 1 ? "   ← π keeps it" : "";
                       if (current) return "   (π's action)";
                       if (chosen) {
                         double cur = 0.0;
                         for (const auto& x : b.actions)
                           if (x.row == st.policy[s]) cur = x.q;
                         return fmt::format("   ← better by {}: switch", wnum(ab.q - cur));
                       }
                       return "";
                     });
    if (st.changed.empty()) {
      text += "  No state changes its action: π is optimal.\n\n";
    } else {
      std::string names;
      for (mdp::StateIndex s : st.changed) names += (names.empty() ? "" : ", ") + sname(m, s);
      text += fmt::format(
          "  {} changed ({}): evaluate the new policy.\n\n",
          st.changed.size() == 1 ? "1 state" : fmt::format("{} states", st.changed.size()), names);
    }
    nlohmann::json system = nlohmann::json::array();
    for (const auto& e : st.system) {
      nlohmann::json coef = nlohmann::json::object();
      for (const auto& [col, x] : e.coefficients) coef[sname(m, col)] = x;
      system.push_back({{"state", sname(m, e.state)},
                        {"action", e.row == mdp::kNoRow ? nlohmann::json()
                                                        : nlohmann::json(m.row_action_name(e.row))},
                        {"coefficients", coef},
                        {"rhs", e.rhs}});
    }
    nlohmann::json backups = nlohmann::json::array();
    for (const auto& b : st.backups) backups.push_back(backup_json(m, b));
    nlohmann::json changed = nlohmann::json::array();
    for (mdp::StateIndex s : st.changed) changed.push_back(sname(m, s));
    StepView view;
    view.title = fmt::format("Iteration {}: evaluate π, then improve it ({} changed)", st.iteration,
                             st.changed.size());
    view.values = {ev.value};
    view.arrows = policy_names(m, st.improved);
    view.highlight = st.changed;
    view.mark = "switches action";
    view.computation = computation_lines(text);
    view.line = st.changed.empty() ? 5 : 4;
    sec.steps.push_back({text,
                         {{"iteration", st.iteration},
                          {"policy", policy_json(m, st.policy)},
                          {"system", system},
                          {"value", values_json(m, ev.value)},
                          {"evaluation",
                           {{"method", mdp::to_string(ev.method)},
                            {"error_bound", ev.error_bound},
                            {"residual", ev.residual}}},
                          {"improvement", backups},
                          {"margin", st.margin},
                          {"improved", policy_json(m, st.improved)},
                          {"changed", changed}},
                         std::move(view)});
  }
  sec.pseudocode = kPolicyIterationCode;
  n.sections.push_back(std::move(sec));
  n.page = dp_layout(lm, {"v_π"});

  const mdp::Solution& sol = t.solution;
  std::vector<std::vector<std::string>> rows{{"state", "lower bound", "V", "upper bound"}};
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const auto i = static_cast<std::size_t>(s);
    rows.push_back(
        {sname(m, s), wnum(sol.lower[i], 12), wnum(sol.value[i], 12), wnum(sol.upper[i], 12)});
  }
  n.conclusion = fmt::format(
      "Policy iteration ends after {} iterations with π* = {}.\n"
      "Certified: V is π*'s exact value up to the solver's error; from below V* ≥ v_π ≥ V − δ\n"
      "(δ the evaluation's bound), from above the MacQueen bound of the last improvement\n"
      "backup (Puterman Theorem 6.6.3):\n\n"
      "{}\n"
      "Every value is within {} of V* (ε = {}).\n",
      sol.iterations, policy_text(m, sol.policy), table(rows), num(sol.error_bound, 3),
      wnum(a.epsilon));
  n.result = {{"iterations", sol.iterations},       {"lower", values_json(m, sol.lower)},
              {"value", values_json(m, sol.value)}, {"upper", values_json(m, sol.upper)},
              {"error_bound", sol.error_bound},     {"policy", policy_json(m, sol.policy)}};
  return n;
}

namespace {

std::vector<WalkthroughOption> declare_dp(DpWalkthroughOptions& o) {
  return {{"--model", "", ModelSourceField{&o.model, kDpDefaultProblem}},
          {"--epsilon", "The target: values within ε of V*, an ε-optimal policy", &o.epsilon, true,
           OptionBound::positive}};
}

std::vector<WalkthroughOption> declare_value_iteration(ValueIterationWalkthroughOptions& o) {
  return declare_dp(o);
}

std::vector<WalkthroughOption> declare_policy_iteration(PolicyIterationWalkthroughOptions& o) {
  return declare_dp(o);
}

}  // namespace

WalkthroughInfo value_iteration_walkthrough() {
  return make_walkthrough(
      "value-iteration",
      "Value iteration with every Bellman backup written out, sweep by sweep, to the certified "
      "bound (default: the recycling robot)",
      "The model is --problem NAME[:k=v,...] or --model FILE, discounted, with at most 50 "
      "states; the default is the recycling robot (Sutton & Barto Example 3.3) with its "
      "defaults α 0.9, β 0.6, r_search 2, r_wait 1, r_rescue −3, γ 0.9.",
      &declare_value_iteration, &narrate_value_iteration);
}

WalkthroughInfo policy_iteration_walkthrough() {
  return make_walkthrough(
      "policy-iteration",
      "Policy iteration with each evaluation's linear system and each improvement's backups "
      "written out (default: the recycling robot)",
      "The model is --problem NAME[:k=v,...] or --model FILE, discounted, with at most 50 "
      "states; the default is the recycling robot with its defaults.",
      &declare_policy_iteration, &narrate_policy_iteration);
}

}  // namespace mdp::lab
