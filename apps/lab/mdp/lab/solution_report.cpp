#include "mdp/lab/solution_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mdp/lab/format.hpp"
#include "mdp/lab/json_number.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/q_values.hpp"

namespace mdp::lab {

namespace {}  // namespace

nlohmann::json trace_json(const std::vector<mdp::IterationRecord>& trace) {
  nlohmann::json t = nlohmann::json::array();
  for (const auto& r : trace)
    t.push_back({{"iteration", r.iteration},
                 {"max_change", finite_or_null(r.max_change)},
                 {"span", finite_or_null(r.span)},
                 {"policy_changes", r.policy_changes},
                 {"bound", finite_or_null(r.bound)},
                 {"seconds", r.seconds}});
  return t;
}

std::string trace_text(const std::vector<mdp::IterationRecord>& trace) {
  std::vector<std::vector<std::string>> rows{
      {"iteration", "max change", "span", "policy changes", "bound", "seconds"}};
  for (const auto& r : trace)
    rows.push_back({std::to_string(r.iteration), num(r.max_change, 4), num(r.span, 4),
                    std::to_string(r.policy_changes),
                    std::isfinite(r.bound) ? num(r.bound, 4) : "-", num(r.seconds, 3)});
  return table(rows);
}

std::string action_or_terminal(const mdp::Mdp& m, mdp::RowIndex k) {
  return k == mdp::kNoRow ? "(terminal)" : m.row_action_name(k);
}

std::string model_header_text(const LoadedModel& lm) {
  const mdp::Mdp& m = lm.mdp;
  std::string o =
      fmt::format("model   {}{}\n", lm.source,
                  lm.is_pomdp ? " (a POMDP: solving its fully observable underlying MDP)" : "");
  o += fmt::format(
      "        {} states, {} actions, {} state-action rows, {} nonzeros, discount {}, {}\n",
      m.num_states(), m.num_actions(), m.num_rows(), m.num_nonzeros(), num(m.discount(), 10),
      m.sense() == mdp::Sense::cost ? "costs (minimised)" : "rewards");
  return o;
}

void add_model_json(nlohmann::json& j, const LoadedModel& lm) {
  const mdp::Mdp& m = lm.mdp;
  j["model"] = lm.source;
  j["states"] = m.state_names();
  j["actions"] = m.action_names();
  j["discount"] = m.discount();
  j["sense"] = m.sense() == mdp::Sense::cost ? "cost" : "reward";
  j["pomdp"] = lm.is_pomdp;
  j["notes"] = notes_json(lm);
}

// ---- one method ----------------------------------------------------------------------------

nlohmann::json solution_json(const LoadedModel& lm, const mdp::Solution& sol, bool with_trace,
                             double tie_tolerance) {
  const mdp::Mdp& m = lm.mdp;
  nlohmann::json j;
  add_model_json(j, lm);
  j["method"] = mdp::to_string(sol.method);
  nlohmann::json value = nlohmann::json::array(), lower = nlohmann::json::array(),
                 upper = nlohmann::json::array(), policy = nlohmann::json::array(),
                 best = nlohmann::json::array();
  const bool cost = m.sense() == mdp::Sense::cost;
  const auto optimal = mdp::optimal_actions(m, sol.value, tie_tolerance);
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    value.push_back(m.to_user_value(sol.value[s]));
    // For a cost model the reward interval [l, u] becomes the cost interval [-u, -l].
    lower.push_back(finite_or_null(cost ? -sol.upper[s] : sol.lower[s]));
    upper.push_back(finite_or_null(cost ? -sol.lower[s] : sol.upper[s]));
    if (sol.policy[s] == mdp::kNoRow)
      policy.push_back(nullptr);
    else
      policy.push_back(m.row_action_name(sol.policy[s]));
    nlohmann::json names = nlohmann::json::array();
    for (mdp::RowIndex k : optimal[s]) names.push_back(m.row_action_name(k));
    best.push_back(names);
  }
  j["value"] = value;
  j["lower"] = lower;
  j["upper"] = upper;
  j["policy"] = policy;
  j["optimal_actions"] = best;
  j["optimal_actions_tolerance"] = tie_tolerance;
  j["iterations"] = sol.iterations;
  j["polish_steps"] = sol.polish_steps;
  j["seconds"] = sol.seconds;
  j["error_bound"] = finite_or_null(sol.error_bound);
  j["partial"] = sol.partial;
  if (sol.evaluation_method) j["evaluation_method"] = mdp::to_string(*sol.evaluation_method);
  if (sol.sweep_threads) {
    const mdp::SweepThreadsReport& t = *sol.sweep_threads;
    j["sweep_threads"] = {{"requested", mdp::to_string(t.requested)},
                          {"threads", t.threads},
                          {"measured", t.measured},
                          {"parallel", t.parallel},
                          {"parallel_sweeps", t.parallel_sweeps},
                          {"serial_sweeps", t.serial_sweeps},
                          {"measurements", t.measurements},
                          {"switches", t.switches},
                          {"best_serial_seconds", t.best_serial_seconds},
                          {"best_parallel_seconds", t.best_parallel_seconds},
                          {"summary", mdp::describe(t)}};
  }
  if (!sol.q.empty()) {
    nlohmann::json q = nlohmann::json::array();
    for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
      nlohmann::json row = nlohmann::json::object();
      for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
        row[m.row_action_name(k)] = m.to_user_value(sol.q[k]);
      q.push_back(row);
    }
    j["q"] = q;
  }
  if (sol.lp) {
    const mdp::LpReport& lp = *sol.lp;
    nlohmann::json occ = nlohmann::json::array();
    if (!lp.occupancy.empty())
      for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
        nlohmann::json row = nlohmann::json::object();
        for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
          row[m.row_action_name(k)] = lp.occupancy[k];
        occ.push_back(row);
      }
    // In the user's terms: a cost model's LP minimises Σ α (−V), so both objectives negate.
    j["lp"] = {{"primal_objective", m.to_user_value(lp.primal_objective)},
               {"dual_objective", m.to_user_value(lp.dual_objective)},
               {"relative_duality_gap", lp.relative_duality_gap},
               {"flow_residual", lp.flow_residual},
               {"lp_value_deviation", lp.lp_value_deviation},
               {"simplex_iterations", lp.simplex_iterations},
               {"warm_start", lp.warm_start},
               {"warm_start_sweeps", lp.warm_start_sweeps},
               {"weights", lp.weights},
               {"occupancy", occ}};
  }
  if (sol.total_reward) {
    nlohmann::json comps = nlohmann::json::array();
    for (const auto& c : sol.total_reward->zero_reward_components) {
      nlohmann::json names = nlohmann::json::array();
      for (mdp::StateIndex s : c) names.push_back(m.state_name(s));
      comps.push_back(names);
    }
    j["total_reward"] = {
        {"zero_reward_components", comps},
        {"max_expected_steps", finite_or_null(sol.total_reward->max_expected_steps)}};
  }
  if (with_trace) j["trace"] = trace_json(sol.trace);
  return j;
}

std::string solution_text(const LoadedModel& lm, const mdp::Solution& sol, bool with_trace,
                          double tie_tolerance, const std::string& method_note) {
  std::ostringstream out;
  const mdp::Mdp& m = lm.mdp;
  const bool cost = m.sense() == mdp::Sense::cost;
  out << model_header_text(lm);
  if (!method_note.empty()) out << method_note << '\n';
  std::string how =
      fmt::format("method  {}: {} iterations", mdp::to_string(sol.method), sol.iterations);
  if (sol.polish_steps > 0)
    how += fmt::format(" (of which {} policy-iteration steps to certify)", sol.polish_steps);
  how += fmt::format(" in {:.3g} s; ", sol.seconds);
  if (std::isfinite(sol.error_bound))
    how += "every value is within " + num(sol.error_bound, 3) + " of the optimum";
  else
    how += "no bound is certified yet";
  out << how << (sol.partial ? " (PARTIAL: stopped before the bound reached epsilon)" : "") << '\n';
  // The serial-or-parallel choice, where one was made (small models are always serial; JSON has
  // the report either way).
  if (sol.sweep_threads &&
      (sol.sweep_threads->measured || sol.sweep_threads->requested != mdp::SweepThreads::automatic))
    out << fmt::format("        sweeps: {} ({} serial, {} parallel)\n",
                       mdp::describe(*sol.sweep_threads), sol.sweep_threads->serial_sweeps,
                       sol.sweep_threads->parallel_sweeps);
  if (sol.total_reward) {
    const auto& t = *sol.total_reward;
    out << fmt::format(
        "        discount 1: {} zero-reward end component{} collapsed; at most {} expected steps "
        "to termination\n",
        t.zero_reward_components.size(), t.zero_reward_components.size() == 1 ? "" : "s",
        num(t.max_expected_steps, 4));
  }
  if (sol.lp) {
    const auto& lp = *sol.lp;
    out << fmt::format(
        "        LP: primal objective {}, dual objective {} (relative gap {}), flow residual {}, "
        "{} simplex iterations; Clp's own values were within {} of the certified ones\n",
        num(m.to_user_value(lp.primal_objective), 10), num(m.to_user_value(lp.dual_objective), 10),
        num(lp.relative_duality_gap, 2), num(lp.flow_residual, 2), lp.simplex_iterations,
        num(lp.lp_value_deviation, 2));
    if (lp.warm_start)
      out << fmt::format(
          "        the simplex started from the basis of the policy greedy after {} value-"
          "iteration sweep{}\n",
          lp.warm_start_sweeps, lp.warm_start_sweeps == 1 ? "" : "s");
  }
  out << '\n';
  if (with_trace) out << trace_text(sol.trace) << '\n';
  const auto optimal = mdp::optimal_actions(m, sol.value, tie_tolerance);
  bool ties = false;
  for (const auto& o : optimal) ties = ties || o.size() > 1;
  std::vector<std::string> header{"state", cost ? "cost" : "value", "action"};
  if (ties) header.push_back("also optimal");
  if (!sol.q.empty())
    for (const auto& a : m.action_names()) header.push_back("Q(" + a + ")");
  std::vector<std::vector<std::string>> rows{header};
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    std::vector<std::string> row{m.state_name(s), num(m.to_user_value(sol.value[s]), 8),
                                 action_or_terminal(m, sol.policy[s])};
    if (ties) {
      std::string also;
      for (mdp::RowIndex k : optimal[s])
        if (k != sol.policy[s]) also += (also.empty() ? "" : ", ") + m.row_action_name(k);
      row.push_back(also);
    }
    if (!sol.q.empty())
      for (mdp::ActionIndex a = 0; a < m.num_actions(); ++a) {
        const auto k = m.find_row(s, a);
        row.push_back(k ? num(m.to_user_value(sol.q[*k]), 8) : "");
      }
    rows.push_back(std::move(row));
  }
  out << table(rows);
  if (ties)
    out << fmt::format(
        "\n\"also optimal\": actions whose Q value is within {} of the best (twice the error "
        "bound plus rounding), so every optimal action is listed.\n",
        num(tie_tolerance, 3));
  return out.str();
}

// A method's policy agrees with the reference in a state when it takes the same action, or an
// action that is optimal within the tolerance the two bounds allow: an ε-optimal policy's action
// satisfies Q*(s, π(s)) ≥ V*(s) − ε with ε twice the method's bound.
PolicyAgreement compare_policies(const mdp::Mdp& m, const mdp::Solution& ref,
                                 const mdp::Solution& s) {
  const double tol =
      2.0 * s.error_bound + mdp::optimal_action_tolerance(ref.value, ref.error_bound);
  const auto optimal = mdp::optimal_actions(m, ref.value, tol);
  PolicyAgreement a;
  for (mdp::StateIndex x = 0; x < m.num_states(); ++x) {
    if (m.is_terminal(x)) continue;
    if (s.policy[x] == ref.policy[x])
      ++a.same;
    else if (std::find(optimal[x].begin(), optimal[x].end(), s.policy[x]) != optimal[x].end())
      ++a.ties;
    else
      ++a.differ;
  }
  return a;
}

SolverComparison compare_solvers(const mdp::Mdp& m, std::vector<mdp::Solution> solutions) {
  SolverComparison c;
  c.solutions = std::move(solutions);
  const auto ref_it = std::find_if(
      c.solutions.begin(), c.solutions.end(),
      [](const mdp::Solution& s) { return s.method == mdp::SolveMethod::policy_iteration; });
  if (ref_it == c.solutions.end())
    throw InvalidArgument("comparing solvers needs policy iteration's solution as the reference");
  c.reference = static_cast<std::size_t>(ref_it - c.solutions.begin());
  const mdp::Solution& ref = *ref_it;
  for (const auto& s : c.solutions) {
    double d = 0.0;
    for (mdp::StateIndex x = 0; x < m.num_states(); ++x)
      d = std::max(d, std::abs(s.value[x] - ref.value[x]));
    c.rows.push_back({d, d <= s.error_bound + ref.error_bound, compare_policies(m, ref, s)});
  }
  return c;
}

nlohmann::json solver_comparison_json(const LoadedModel& lm, const SolverComparison& c,
                                      double epsilon, bool with_trace, bool partial) {
  const mdp::Mdp& m = lm.mdp;
  nlohmann::json j;
  add_model_json(j, lm);
  j["reference"] = "pi";
  j["epsilon"] = epsilon;
  j["value"] = nlohmann::json::array();
  for (double v : c.solutions[c.reference].value) j["value"].push_back(m.to_user_value(v));
  nlohmann::json methods = nlohmann::json::array();
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const auto& r = c.rows[i];
    const mdp::Solution* sol = &c.solutions[i];
    nlohmann::json e = {{"method", mdp::to_string(sol->method)},
                        {"iterations", sol->iterations},
                        {"polish_steps", sol->polish_steps},
                        {"seconds", sol->seconds},
                        {"error_bound", finite_or_null(sol->error_bound)},
                        {"max_abs_diff", r.max_abs_diff},
                        {"within_bounds", r.within_bounds},
                        {"policy_same_states", r.agreement.same},
                        {"policy_tie_states", r.agreement.ties},
                        {"policy_differs_states", r.agreement.differ},
                        {"partial", sol->partial}};
    if (with_trace) e["trace"] = trace_json(sol->trace);
    methods.push_back(e);
  }
  j["methods"] = methods;
  j["partial"] = partial;
  return j;
}

std::string solver_comparison_text(const LoadedModel& lm, const SolverComparison& c, double epsilon,
                                   bool partial) {
  std::string o = model_header_text(lm);
  o += fmt::format("        every method at epsilon {}; the reference is pi\n\n", num(epsilon, 3));
  std::vector<std::vector<std::string>> t{{"method", "iterations", "seconds", "error bound",
                                           "max |V - V_pi|", "within bounds", "policy"}};
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const auto& r = c.rows[i];
    const mdp::Solution* sol = &c.solutions[i];
    std::string policy;
    if (r.agreement.differ > 0)
      policy = fmt::format("differs in {} states", r.agreement.differ);
    else if (r.agreement.ties > 0)
      policy = fmt::format("agrees ({} ties)", r.agreement.ties);
    else
      policy = "same";
    std::string iters = std::to_string(sol->iterations);
    if (sol->polish_steps > 0) iters += fmt::format(" ({} pi)", sol->polish_steps);
    t.push_back({mdp::to_string(sol->method), iters, num(sol->seconds, 3), num(sol->error_bound, 3),
                 num(r.max_abs_diff, 3), r.within_bounds ? "yes" : "NO", policy});
  }
  o += table(t);
  o += "\n\"within bounds\": max |V - V_pi| <= the method's bound + pi's bound. "
       "\"ties\": states where the method takes another action that is also optimal.\n";
  if (partial) o += "(PARTIAL: interrupted)\n";
  return o;
}

nlohmann::json horizon_json(const LoadedModel& lm, const mdp::FiniteHorizonSolution& fh,
                            int horizon) {
  const mdp::Mdp& m = lm.mdp;
  nlohmann::json j;
  add_model_json(j, lm);
  j["method"] = "backward-induction";
  j["horizon"] = horizon;
  j["error_bound"] = fh.error_bound;
  j["seconds"] = fh.seconds;
  nlohmann::json stages = nlohmann::json::array();
  for (int t = 0; t <= horizon; ++t) {
    nlohmann::json v = nlohmann::json::array(), p = nlohmann::json::array();
    for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
      v.push_back(m.to_user_value(fh.value[t][s]));
      if (t == horizon || fh.policy[t][s] == mdp::kNoRow)
        p.push_back(nullptr);
      else
        p.push_back(m.row_action_name(fh.policy[t][s]));
    }
    stages.push_back({{"stage", t}, {"steps_to_go", horizon - t}, {"value", v}, {"policy", p}});
  }
  j["stages"] = stages;
  j["value"] = stages[0]["value"];
  j["policy"] = horizon > 0 ? stages[0]["policy"] : nlohmann::json::array();
  return j;
}

std::string horizon_text(const LoadedModel& lm, const mdp::FiniteHorizonSolution& fh, int horizon) {
  const mdp::Mdp& m = lm.mdp;
  auto action = [&](int t, mdp::StateIndex s) { return action_or_terminal(m, fh.policy[t][s]); };
  std::string o = model_header_text(lm);
  o += fmt::format(
      "method  backward induction over {} stages in {:.3g} s; values are exact up to rounding "
      "({})\n\n",
      horizon, fh.seconds, num(fh.error_bound, 3));
  // Stages as columns when they fit, else the first and last decisions.
  std::vector<int> shown;
  if (horizon <= 6)
    for (int t = 0; t < horizon; ++t) shown.push_back(t);
  else
    shown = {0, 1, horizon - 1};
  std::vector<std::string> header{"state"};
  for (int t : shown) {
    header.push_back(fmt::format("V t={} ({} to go)", t, horizon - t));
    header.push_back(fmt::format("action t={}", t));
  }
  std::vector<std::vector<std::string>> rows{header};
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    std::vector<std::string> row{m.state_name(s)};
    for (int t : shown) {
      row.push_back(num(m.to_user_value(fh.value[t][s]), 8));
      row.push_back(action(t, s));
    }
    rows.push_back(std::move(row));
  }
  o += table(rows);
  if (horizon > 6) o += fmt::format("\n(stages 2..{} are in --format json)\n", horizon - 2);
  return o;
}

}  // namespace mdp::lab
