// The JSON document and the text summary of `mdplab learn`.

#include "mdp/lab/learn_report.hpp"

#include <sstream>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <future>

#include "mdp/lab/duel_render.hpp"
#include "mdp/lab/render.hpp"

namespace mdp::lab {

namespace {

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace

// `optimistic`: the initial value exceeds every return the task allows (the largest reward
// over 1 − γ, or times the episode limit when γ = 1).
std::string learner_parameters_text(const mdp::LearnerConfig& c, const mdp::AlgorithmInfo& info,
                                    bool optimistic) {
  std::vector<std::string> parts;
  if (info.reads("alpha"))
    parts.push_back(c.alpha.describe(info.kind == mdp::LearnerKind::prediction ? "s" : "s,a"));
  if (info.reads("exploration")) parts.push_back(c.exploration.describe());
  if (info.needs_exploring_starts) parts.push_back("exploring starts, then greedy");
  if (info.reads("lambda")) parts.push_back("λ = " + num(c.lambda));
  if (info.reads("trace"))
    parts.push_back(c.trace == mdp::TraceKind::accumulating ? "accumulating traces"
                                                            : "replacing traces");
  if (info.reads("n")) parts.push_back("n = " + std::to_string(c.n));
  if (info.reads("features")) parts.push_back("features " + c.features);
  if (info.reads("planning"))
    parts.push_back(std::to_string(c.planning_steps) + " planning steps, " +
                    (c.dyna_model == mdp::DynaModel::last ? "last-outcome model"
                                                          : "sample model (observed frequencies)"));
  if (c.initial_value.value != 0.0) parts.push_back(c.initial_value.describe(optimistic));
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

nlohmann::json learn_json(const LearnReport& c) {
  const mdp::Mdp& m = *c.m;
  const auto& r = *c.result;
  const bool control = c.info->kind == mdp::LearnerKind::control;
  nlohmann::json j;
  j["model"] = c.lm->source;
  j["algorithm"] = c.info->name;
  j["title"] = c.info->title;
  j["section"] = "Sutton & Barto (2nd ed.) " + c.info->section;
  j["kind"] = control ? "control" : "prediction";
  j["runs"] = r.runs.size();
  j["runs_started"] = r.started_runs();
  j["episodes"] = r.common_episodes();
  if (c.step_mode) j["steps"] = c.budget;
  j["seed"] = c.seed;
  j["threads"] = r.threads;
  j["seconds"] = r.seconds;
  j["partial"] = r.partial;
  j["discount"] = c.config->gamma ? *c.config->gamma : m.discount();
  j["sense"] = m.sense() == mdp::Sense::cost ? "cost" : "reward";
  j["max_episode_steps"] = c.env->max_episode_steps();
  nlohmann::json params;
  params["description"] = learner_parameters_text(*c.config, *c.info, c.optimistic);
  if (c.info->reads("alpha")) params["alpha"] = c.config->alpha.spec();
  if (c.info->reads("exploration")) {
    params["exploration"] = c.config->exploration.kind() == mdp::Exploration::Kind::softmax
                                ? "softmax"
                                : "epsilon-greedy";
    params[c.config->exploration.kind() == mdp::Exploration::Kind::softmax ? "temperature"
                                                                           : "epsilon"] =
        c.config->exploration.schedule().spec();
  }
  if (c.info->reads("lambda")) params["lambda"] = c.config->lambda;
  if (c.info->reads("trace"))
    params["trace"] =
        c.config->trace == mdp::TraceKind::accumulating ? "accumulating" : "replacing";
  if (c.info->reads("n")) params["n"] = c.config->n;
  if (c.info->reads("features")) params["features"] = c.config->features;
  if (c.info->reads("planning")) {
    params["planning_steps"] = c.config->planning_steps;
    params["dyna_model"] = c.config->dyna_model == mdp::DynaModel::last ? "last" : "sample";
  }
  params["initial_value"] = c.m->to_user_value(c.config->initial_value.value);
  if (!control) params["policy"] = c.policy_name;
  j["parameters"] = params;

  nlohmann::json ret = nlohmann::json::array(), len = nlohmann::json::array();
  for (double x : r.mean_episode_return()) ret.push_back(m.to_user_value(x));
  for (double x : r.mean_episode_length()) len.push_back(x);
  j["episode_return_mean"] = ret;
  j["episode_length_mean"] = len;
  std::int64_t truncated = 0;
  for (const auto& run : r.runs) truncated += run.truncated_episodes;
  j["truncated_episodes"] = truncated;

  // The action values, their names and the majority policy are the largest part of the
  // document on a big model (three entries per row); with two or more threads they are built
  // beside the rest. The document is the same either way.
  auto action_block = [&] {
    nlohmann::json jq = nlohmann::json::array(), names = nlohmann::json::array(),
                   greedy = nlohmann::json::array();
    const auto q = mdp::mean_action_values(r);
    const auto majority = mdp::majority_greedy(r);
    for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
      nlohmann::json row = nlohmann::json::array(), an = nlohmann::json::array();
      for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
        row.push_back(q.empty() ? 0.0 : m.to_user_value(q[k]));
        an.push_back(m.row_action_name(k));
      }
      jq.push_back(std::move(row));
      names.push_back(std::move(an));
      if (m.is_terminal(s) || majority.empty())
        greedy.push_back(nullptr);
      else
        greedy.push_back(m.row_action_name(m.row_begin(s) + majority[s]));
    }
    return std::array<nlohmann::json, 3>{std::move(jq), std::move(names), std::move(greedy)};
  };
  std::future<std::array<nlohmann::json, 3>> actions;
  if (control && r.threads >= 2) actions = std::async(std::launch::async, action_block);

  j["states"] = m.state_names();
  const auto v = mdp::mean_state_values(r);
  nlohmann::json jv = nlohmann::json::array();
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    jv.push_back(v.empty() ? 0.0 : m.to_user_value(v[s]));
  j["v"] = jv;
  if (control) {
    auto [jq, names, greedy] = actions.valid() ? actions.get() : action_block();
    j["q"] = std::move(jq);
    j["q_actions"] = std::move(names);
    j["greedy_policy"] = std::move(greedy);
  }
  if (c.ref) {
    const auto& ref = *c.ref;
    const auto& a = *c.summary;
    nlohmann::json e;
    e["method"] = ref.method;
    e["error_bound"] = ref.error_bound;
    nlohmann::json ev = nlohmann::json::array();
    for (double x : ref.v) ev.push_back(m.to_user_value(x));
    e["v"] = ev;
    e["start_value"] = m.to_user_value(ref.start_value);
    j["exact"] = e;
    j["rms_error"] = a.rms_error.mean;
    j["rms_error_ci95"] = a.rms_error.ci95;
    j["max_error"] = a.max_error.mean;
    j["max_error_ci95"] = a.max_error.ci95;
    nlohmann::json rms_runs = nlohmann::json::array(), max_runs = nlohmann::json::array();
    for (const auto& x : a.per_run)
      rms_runs.push_back(x.rms_error), max_runs.push_back(x.max_error);
    j["rms_error_per_run"] = rms_runs;
    j["max_error_per_run"] = max_runs;
    if (control) {
      // The mean gap over runs whose greedy policy terminates; null when none does.
      j["greedy_value_gap"] = a.greedy_value_gap.n > 0 ? nlohmann::json(a.greedy_value_gap.mean)
                                                       : nlohmann::json(nullptr);
      j["greedy_value_gap_ci95"] = number_or_null(a.greedy_value_gap.ci95);
      j["improper_greedy_runs"] = a.improper_runs;
      j["optimal_policy_fraction"] =
          a.runs > 0 ? static_cast<double>(a.optimal_runs) / a.runs : 0.0;
      j["optimal_action_fraction"] = a.optimal_action_fraction.mean;
    }
  }
  nlohmann::json notes = notes_json(*c.lm);
  for (const auto& n : c.notes) notes.push_back(n);
  j["notes"] = notes;
  return j;
}

std::string learn_text(const LearnReport& c, const RenderStyle& style) {
  std::ostringstream out;
  const mdp::Mdp& m = *c.m;
  const auto& r = *c.result;
  const bool control = c.info->kind == mdp::LearnerKind::control;
  const double gamma = c.config->gamma ? *c.config->gamma : m.discount();
  out << fmt::format("model      {}: {} states, {} actions, {} rows, discount {}{}\n", c.lm->source,
                     m.num_states(), m.num_actions(), m.num_rows(), num(gamma, 10),
                     m.num_terminal_states() == 0 ? ", continuing (no terminal state)" : "");
  out << fmt::format("algorithm  {}: {}, Sutton & Barto (2nd ed.) {}\n", c.info->name,
                     c.info->title, c.info->section);
  const std::string params = learner_parameters_text(*c.config, *c.info, c.optimistic);
  if (!params.empty()) out << fmt::format("parameters {}\n", params);
  if (!control) out << fmt::format("policy     {} (evaluated)\n", c.policy_name);
  const std::string budget =
      c.step_mode ? fmt::format("{} steps ({} episodes of at most {} steps)", c.budget,
                                r.common_episodes(), c.env->max_episode_steps())
                  : fmt::format("{} episodes", r.common_episodes());
  out << fmt::format("runs       {} × {}, seed {}, {} thread{}, {:.3g} s{}\n", r.started_runs(),
                     budget, c.seed, r.threads, r.threads == 1 ? "" : "s", r.seconds,
                     r.partial ? "  — PARTIAL: interrupted" : "");
  if (c.ref)
    out << fmt::format("exact      {}, error bound {}\n", c.ref->method,
                       num(c.ref->error_bound, 3));
  for (const auto& n : c.notes) out << "note       " << n << '\n';
  out << '\n';

  // Learning curve in (at most) ten blocks of episodes.
  const auto ret = r.mean_episode_return();
  const auto len = r.mean_episode_length();
  if (!ret.empty()) {
    std::vector<std::vector<std::string>> rows{{"episodes", "mean return", "mean length"}};
    const std::size_t blocks = std::min<std::size_t>(10, ret.size());
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t lo = b * ret.size() / blocks, hi = (b + 1) * ret.size() / blocks;
      double sr = 0, sl = 0;
      for (std::size_t e = lo; e < hi; ++e) sr += ret[e], sl += len[e];
      const double n = static_cast<double>(hi - lo);
      rows.push_back(
          {fmt::format("{}-{}", lo + 1, hi), num(m.to_user_value(sr / n), 5), num(sl / n, 5)});
    }
    out << table(rows) << '\n';
  }

  if (c.ref) {
    const auto& a = *c.summary;
    const char* what = control ? "Q against Q*" : "V against V^π";
    out << fmt::format("error of {} (non-terminal states, mean over runs ± 95% CI):\n", what);
    out << fmt::format("  RMS {} ± {}   max {} ± {}\n", num(a.rms_error.mean, 4),
                       num(a.rms_error.ci95, 2), num(a.max_error.mean, 4),
                       num(a.max_error.ci95, 2));
    if (control) {
      out << fmt::format(
          "greedy policy: optimal in every state in {} of {} runs; {}% of states optimal on "
          "average\n",
          a.optimal_runs, a.runs, num(100.0 * a.optimal_action_fraction.mean, 3));
      if (a.greedy_value_gap.n > 0)
        out << fmt::format("  V*(start) − V^greedy(start) = {} ± {}{}\n",
                           num(a.greedy_value_gap.mean, 4), num(a.greedy_value_gap.ci95, 2),
                           a.improper_runs ? fmt::format(" (over the {} runs whose greedy policy "
                                                         "terminates)",
                                                         a.greedy_value_gap.n)
                                           : "");
      if (a.improper_runs)
        out << fmt::format("  in {} run{} the greedy policy never terminates from the start\n",
                           a.improper_runs, a.improper_runs == 1 ? "" : "s");
    }
    out << '\n';
  }

  // Per-state table.
  const auto v = mdp::mean_state_values(r);
  const auto majority = control ? mdp::majority_greedy(r) : std::vector<int>{};
  std::vector<std::string> header{"state", "V (learned)"};
  if (c.ref) header.push_back(control ? "V*" : "V^π");
  if (control) {
    header.push_back("greedy (majority)");
    if (c.ref) header.push_back("optimal");
  }
  std::vector<std::vector<std::string>> rows{header};
  for (mdp::StateIndex s = 0; s < m.num_states() && rows.size() <= 40; ++s) {
    std::vector<std::string> row{m.state_name(s), v.empty() ? "" : num(m.to_user_value(v[s]), 6)};
    if (c.ref) row.push_back(num(m.to_user_value(c.ref->v[s]), 6));
    if (control) {
      if (m.is_terminal(s) || majority.empty()) {
        row.push_back("(terminal)");
        if (c.ref) row.push_back("");
      } else {
        const mdp::RowIndex k = m.row_begin(s) + majority[s];
        row.push_back(m.row_action_name(k));
        if (c.ref) {
          const auto& best = c.ref->optimal_rows[s];
          row.push_back(std::find(best.begin(), best.end(), k) != best.end() ? "yes" : "NO");
        }
      }
    }
    rows.push_back(row);
  }
  out << table(rows);
  if (m.num_states() > 40)
    out << fmt::format("(the first 40 of {} states; --format json has them all)\n", m.num_states());
  if (c.render) {
    if (control && !majority.empty() && is_tank_duel(m)) {
      out << "\nOne episode of the learned greedy policy (by majority over runs; the opponent's "
             "moves drawn with seed 0; A the agent, O the opponent, ^ > v < their headings):\n\n"
          << render_duel_frames(tank_duel_episode(m, majority, 0, 40), tank_duel_size(m));
      return out.str();
    }
    if (!c.lm->grid) {
      out << "\n(--render: '" << c.lm->source << "' has no grid layout)\n";
      return out.str();
    }
    // The learned values, with the majority greedy action (control) as the policy.
    std::vector<std::vector<mdp::RowIndex>> learned(static_cast<std::size_t>(m.num_states()));
    for (mdp::StateIndex s = 0; s < m.num_states() && !majority.empty(); ++s)
      if (!m.is_terminal(s)) learned[s].push_back(m.row_begin(s) + majority[s]);
    std::string drawn = render_grid(m, *c.lm->grid, v, learned, style);
    // render_grid titles its arrows for an exact solution; these are the learner's.
    const std::string title = "Policy (every optimal action)";
    if (const auto at = drawn.find(title); at != std::string::npos)
      drawn.replace(at, title.size(), "Policy (greedy, by majority over runs)");
    out << "\nlearned: mean V over runs" << (control ? ", greedy action by majority over runs" : "")
        << "\n"
        << drawn;
    if (c.ref)
      out << "\nexact: " << (control ? "V* and every optimal action" : "V^π") << "\n"
          << render_grid(m, *c.lm->grid, c.ref->v,
                         control ? c.ref->optimal_rows
                                 : std::vector<std::vector<mdp::RowIndex>>(learned.size()),
                         style);
  }
  return out.str();
}

}  // namespace mdp::lab
