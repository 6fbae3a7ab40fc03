// mdplab solve: exact solution of a model with a certified error bound, by any method (or all
// of them, compared), or by backward induction over a finite horizon.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "cli.hpp"
#include "commands.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/finite_horizon.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"

namespace mdplab {

namespace {

struct SolveArgs {
  ModelOptions model;
  std::string method = "vi";
  double epsilon = 1e-6;
  std::int64_t max_iterations = 1'000'000;
  int mpi_sweeps = 10;
  std::string evaluation = "automatic";
  int horizon = -1;
  bool trace = false;
  bool q = false;
  bool render = false;
  Format format = Format::text;
};

// JSON has no infinity; an unbounded side of an interval is written as null.
nlohmann::json number(double x) {
  if (std::isfinite(x)) return x;
  return nullptr;
}

nlohmann::json trace_json(const std::vector<mdp::IterationRecord>& trace) {
  nlohmann::json t = nlohmann::json::array();
  for (const auto& r : trace)
    t.push_back({{"iteration", r.iteration},
                 {"max_change", number(r.max_change)},
                 {"span", number(r.span)},
                 {"policy_changes", r.policy_changes},
                 {"bound", number(r.bound)},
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

mdp::SolveOptions solve_options(const SolveArgs& a) {
  mdp::SolveOptions so;
  so.epsilon = a.epsilon;
  so.max_iterations = a.max_iterations;
  so.record_trace = a.trace;
  so.mpi_sweeps = a.mpi_sweeps;
  so.evaluation = mdp::parse_evaluation_method(a.evaluation);
  so.compute_q = a.q;
  return so;
}

void model_header(const LoadedModel& lm) {
  const mdp::Mdp& m = lm.mdp;
  std::cout << fmt::format(
      "model   {}{}\n", lm.source,
      lm.is_pomdp ? " (a POMDP: solving its fully observable underlying MDP)" : "");
  std::cout << fmt::format(
      "        {} states, {} actions, {} state-action rows, {} nonzeros, discount {}, {}\n",
      m.num_states(), m.num_actions(), m.num_rows(), m.num_nonzeros(), num(m.discount(), 10),
      m.sense() == mdp::Sense::cost ? "costs (minimised)" : "rewards");
}

void add_common_json(nlohmann::json& j, const LoadedModel& lm) {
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
  add_common_json(j, lm);
  j["method"] = sol.method;
  nlohmann::json value = nlohmann::json::array(), lower = nlohmann::json::array(),
                 upper = nlohmann::json::array(), policy = nlohmann::json::array(),
                 best = nlohmann::json::array();
  const bool cost = m.sense() == mdp::Sense::cost;
  const auto optimal = mdp::optimal_actions(m, sol.value, tie_tolerance);
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    value.push_back(m.to_user_value(sol.value[s]));
    // For a cost model the reward interval [l, u] becomes the cost interval [-u, -l].
    lower.push_back(number(cost ? -sol.upper[s] : sol.lower[s]));
    upper.push_back(number(cost ? -sol.lower[s] : sol.upper[s]));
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
  j["error_bound"] = number(sol.error_bound);
  j["partial"] = sol.partial;
  if (!sol.evaluation_method.empty()) j["evaluation_method"] = sol.evaluation_method;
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
    j["total_reward"] = {{"zero_reward_components", comps},
                         {"max_expected_steps", number(sol.total_reward->max_expected_steps)}};
  }
  if (with_trace) j["trace"] = trace_json(sol.trace);
  return j;
}

void print_solution(const LoadedModel& lm, const mdp::Solution& sol, bool with_trace,
                    double tie_tolerance) {
  const mdp::Mdp& m = lm.mdp;
  const bool cost = m.sense() == mdp::Sense::cost;
  model_header(lm);
  std::string how = fmt::format("method  {}: {} iterations", sol.method, sol.iterations);
  if (sol.polish_steps > 0)
    how += fmt::format(" (of which {} policy-iteration steps to certify)", sol.polish_steps);
  how += fmt::format(" in {:.3g} s; ", sol.seconds);
  if (std::isfinite(sol.error_bound))
    how += "every value is within " + num(sol.error_bound, 3) + " of the optimum";
  else
    how += "no bound is certified yet";
  std::cout << how << (sol.partial ? " (PARTIAL: interrupted)" : "") << '\n';
  if (sol.total_reward) {
    const auto& t = *sol.total_reward;
    std::cout << fmt::format(
        "        discount 1: {} zero-reward end component{} collapsed; at most {} expected steps "
        "to termination\n",
        t.zero_reward_components.size(), t.zero_reward_components.size() == 1 ? "" : "s",
        num(t.max_expected_steps, 4));
  }
  if (sol.lp) {
    const auto& lp = *sol.lp;
    std::cout << fmt::format(
        "        LP: primal objective {}, dual objective {} (relative gap {}), flow residual {}, "
        "{} simplex iterations; Clp's own values were within {} of the certified ones\n",
        num(m.to_user_value(lp.primal_objective), 10), num(m.to_user_value(lp.dual_objective), 10),
        num(lp.relative_duality_gap, 2), num(lp.flow_residual, 2), lp.simplex_iterations,
        num(lp.lp_value_deviation, 2));
  }
  std::cout << '\n';
  if (with_trace) std::cout << trace_text(sol.trace) << '\n';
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
  std::cout << table(rows);
  if (ties)
    std::cout << fmt::format(
        "\n\"also optimal\": actions whose Q value is within {} of the best (twice the error "
        "bound plus rounding), so every optimal action is listed.\n",
        num(tie_tolerance, 3));
}

mdp::IterationObserver progress_observer(Progress& progress, const std::string& method) {
  return [&progress, method](const mdp::IterationRecord& r) {
    progress.update(fmt::format("{}: iteration {}  span {:.3g}  bound {:.3g}", method, r.iteration,
                                r.span, r.bound));
    return !interrupted();
  };
}

// ---- every method, compared -----------------------------------------------------------------

struct Agreement {
  std::int64_t same = 0, ties = 0, differ = 0;
};

// A method's policy agrees with the reference in a state when it takes the same action, or an
// action that is optimal within the tolerance the two bounds allow: an ε-optimal policy's action
// satisfies Q*(s, π(s)) ≥ V*(s) − ε with ε twice the method's bound.
Agreement compare_policies(const mdp::Mdp& m, const mdp::Solution& ref, const mdp::Solution& s) {
  const double tol =
      2.0 * s.error_bound + mdp::optimal_action_tolerance(ref.value, ref.error_bound);
  const auto optimal = mdp::optimal_actions(m, ref.value, tol);
  Agreement a;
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

void run_all(const SolveArgs& a, const LoadedModel& lm) {
  const mdp::Mdp& m = lm.mdp;
  mdp::SolveOptions so = solve_options(a);
  Progress progress("solving");
  std::vector<mdp::Solution> sols;
  for (const auto& method : mdp::solver_methods()) {
    so.observer = progress_observer(progress, method);
    sols.push_back(mdp::solve(m, method, so));
    if (sols.back().partial) break;
  }
  progress.clear();
  const bool partial = sols.back().partial;
  // The reference is exact policy iteration.
  const auto ref_it = std::find_if(sols.begin(), sols.end(),
                                   [](const mdp::Solution& s) { return s.method == "pi"; });
  if (ref_it == sols.end()) {
    std::cerr << "mdplab: interrupted before the reference (pi) finished\n";
    exit_code() = kExitInterrupted;
    return;
  }
  const mdp::Solution& ref = *ref_it;
  struct Row {
    const mdp::Solution* sol;
    double diff;
    Agreement agree;
  };
  std::vector<Row> rows;
  for (const auto& s : sols) {
    double d = 0.0;
    for (mdp::StateIndex x = 0; x < m.num_states(); ++x)
      d = std::max(d, std::abs(s.value[x] - ref.value[x]));
    rows.push_back({&s, d, compare_policies(m, ref, s)});
  }
  if (a.format == Format::json) {
    nlohmann::json j;
    add_common_json(j, lm);
    j["reference"] = "pi";
    j["epsilon"] = a.epsilon;
    j["value"] = nlohmann::json::array();
    for (double v : ref.value) j["value"].push_back(m.to_user_value(v));
    nlohmann::json methods = nlohmann::json::array();
    for (const auto& r : rows) {
      nlohmann::json e = {{"method", r.sol->method},
                          {"iterations", r.sol->iterations},
                          {"polish_steps", r.sol->polish_steps},
                          {"seconds", r.sol->seconds},
                          {"error_bound", number(r.sol->error_bound)},
                          {"max_abs_diff", r.diff},
                          {"within_bounds", r.diff <= r.sol->error_bound + ref.error_bound},
                          {"policy_same_states", r.agree.same},
                          {"policy_tie_states", r.agree.ties},
                          {"policy_differs_states", r.agree.differ},
                          {"partial", r.sol->partial}};
      if (a.trace) e["trace"] = trace_json(r.sol->trace);
      methods.push_back(e);
    }
    j["methods"] = methods;
    j["partial"] = partial;
    std::cout << j.dump(2) << '\n';
  } else {
    model_header(lm);
    std::cout << fmt::format("        every method at epsilon {}; the reference is pi\n\n",
                             num(a.epsilon, 3));
    std::vector<std::vector<std::string>> t{{"method", "iterations", "seconds", "error bound",
                                             "max |V - V_pi|", "within bounds", "policy"}};
    for (const auto& r : rows) {
      std::string policy;
      if (r.agree.differ > 0)
        policy = fmt::format("differs in {} states", r.agree.differ);
      else if (r.agree.ties > 0)
        policy = fmt::format("agrees ({} ties)", r.agree.ties);
      else
        policy = "same";
      std::string iters = std::to_string(r.sol->iterations);
      if (r.sol->polish_steps > 0) iters += fmt::format(" ({} pi)", r.sol->polish_steps);
      t.push_back({r.sol->method, iters, num(r.sol->seconds, 3), num(r.sol->error_bound, 3),
                   num(r.diff, 3), r.diff <= r.sol->error_bound + ref.error_bound ? "yes" : "NO",
                   policy});
    }
    std::cout << table(t);
    std::cout << "\n\"within bounds\": max |V - V_pi| <= the method's bound + pi's bound. "
                 "\"ties\": states where the method takes another action that is also optimal.\n";
    if (partial) std::cout << "(PARTIAL: interrupted)\n";
  }
  if (partial) exit_code() = kExitInterrupted;
}

// ---- finite horizon -------------------------------------------------------------------------

void run_horizon(const SolveArgs& a, const LoadedModel& lm) {
  const mdp::Mdp& m = lm.mdp;
  const mdp::FiniteHorizonSolution fh = mdp::finite_horizon(m, a.horizon);
  auto action = [&](int t, mdp::StateIndex s) { return action_or_terminal(m, fh.policy[t][s]); };
  if (a.format == Format::json) {
    nlohmann::json j;
    add_common_json(j, lm);
    j["method"] = "backward-induction";
    j["horizon"] = a.horizon;
    j["error_bound"] = fh.error_bound;
    j["seconds"] = fh.seconds;
    nlohmann::json stages = nlohmann::json::array();
    for (int t = 0; t <= a.horizon; ++t) {
      nlohmann::json v = nlohmann::json::array(), p = nlohmann::json::array();
      for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
        v.push_back(m.to_user_value(fh.value[t][s]));
        if (t == a.horizon || fh.policy[t][s] == mdp::kNoRow)
          p.push_back(nullptr);
        else
          p.push_back(m.row_action_name(fh.policy[t][s]));
      }
      stages.push_back({{"stage", t}, {"steps_to_go", a.horizon - t}, {"value", v}, {"policy", p}});
    }
    j["stages"] = stages;
    j["value"] = stages[0]["value"];
    j["policy"] = a.horizon > 0 ? stages[0]["policy"] : nlohmann::json::array();
    std::cout << j.dump(2) << '\n';
    return;
  }
  model_header(lm);
  std::cout << fmt::format(
      "method  backward induction over {} stages in {:.3g} s; values are exact up to rounding "
      "({})\n\n",
      a.horizon, fh.seconds, num(fh.error_bound, 3));
  // Stages as columns when they fit, else the first and last decisions.
  std::vector<int> shown;
  if (a.horizon <= 6)
    for (int t = 0; t < a.horizon; ++t) shown.push_back(t);
  else
    shown = {0, 1, a.horizon - 1};
  std::vector<std::string> header{"state"};
  for (int t : shown) {
    header.push_back(fmt::format("V t={} ({} to go)", t, a.horizon - t));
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
  std::cout << table(rows);
  if (a.horizon > 6) std::cout << "\n(stages 2.." << a.horizon - 2 << " are in --format json)\n";
}

void run_solve(const SolveArgs& a) {
  LoadedModel lm = load_model(a.model);
  if (a.format == Format::text) print_notes(lm);
  if (a.horizon >= 0) {
    run_horizon(a, lm);
    return;
  }
  if (a.method == "all") {
    run_all(a, lm);
    return;
  }
  mdp::SolveOptions so = solve_options(a);
  Progress progress("solving");
  so.observer = progress_observer(progress, a.method);
  mdp::Solution sol = mdp::solve(lm.mdp, a.method, so);
  progress.clear();
  const double tol = mdp::optimal_action_tolerance(sol.value, sol.error_bound);
  if (a.format == Format::json)
    std::cout << solution_json(lm, sol, a.trace, tol).dump(2) << '\n';
  else
    print_solution(lm, sol, a.trace, tol);
  if (a.render && a.format == Format::text)
    render_solution(std::cout, lm, sol, detect_render_style());
  if (sol.partial) exit_code() = kExitInterrupted;
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  auto* cmd = app.add_subcommand(
      "solve",
      "Solve a model exactly, with a certified error bound (discount 1 allowed for models that "
      "terminate)");
  add_model_options(cmd, args->model);
  std::string methods = "Solver:";
  std::vector<std::string> choices;
  for (const auto& m : mdp::solver_methods()) {
    methods += " " + m + " (" + mdp::describe_method(m) + "),";
    choices.push_back(m);
  }
  methods += " or all (run every method and compare them with pi)";
  choices.push_back("all");
  auto* method = cmd->add_option("--method", args->method, methods)
                     ->default_str("vi")
                     ->check(CLI::IsMember(choices));
  cmd->add_option("--epsilon,-e", args->epsilon,
                  "Guaranteed bound on max |V - V*| of the returned values")
      ->default_val(1e-6)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-iterations", args->max_iterations,
                  "Stop with an error (reporting the bound reached) after this many iterations")
      ->default_val(1'000'000)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mpi-sweeps", args->mpi_sweeps,
                  "Modified policy iteration: partial-evaluation sweeps per improvement")
      ->default_val(10)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--evaluation", args->evaluation,
                  "Linear solver of policy evaluation: automatic, direct (UMFPACK) or iterative "
                  "(BiCGSTAB)")
      ->default_str("automatic")
      ->check(CLI::IsMember({"automatic", "direct", "iterative"}));
  auto* q = cmd->add_flag("--q", args->q, "Also print Q(s, a) for every state and action");
  auto* trace =
      cmd->add_flag("--trace", args->trace, "Print (and include in JSON) the per-iteration trace");
  cmd->add_option("--horizon", args->horizon,
                  "Finite horizon H: backward induction, value and policy per stage")
      ->check(CLI::NonNegativeNumber)
      ->excludes(method)
      ->excludes(q)
      ->excludes(trace);
  cmd->add_flag("--render", args->render,
                "Grid problems: also draw the value as a heat table and every optimal action "
                "as arrows (text output)");
  add_format_option(cmd, args->format);
  cmd->callback([args] { run_solve(*args); });
}

}  // namespace mdplab
