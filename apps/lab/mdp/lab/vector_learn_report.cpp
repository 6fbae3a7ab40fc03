#include "mdp/lab/vector_learn_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/lab/format.hpp"
#include "mdp/lab/json_number.hpp"

namespace mdp::lab {

FinalGreedy final_greedy(const VectorRunResult& result) {
  std::vector<double> ret, len, term, succ;
  for (const auto& r : result.runs)
    if (r.started && !r.evaluations.empty()) {
      ret.push_back(r.evaluations.back().mean_return);
      len.push_back(r.evaluations.back().mean_length);
      term.push_back(r.evaluations.back().terminated_rate);
      if (std::isfinite(r.evaluations.back().success_rate))
        succ.push_back(r.evaluations.back().success_rate);
    }
  FinalGreedy f;
  f.runs = static_cast<int>(ret.size());
  f.mean_return = mdp::summarize(ret);
  f.mean_length = mdp::summarize(len);
  f.terminated_rate = mdp::summarize(term);
  f.success_rate = mdp::summarize(succ);
  if (succ.empty()) f.success_rate.mean = std::numeric_limits<double>::quiet_NaN();
  return f;
}

namespace {

// What a success is on the task, for the text report; empty for a neutral task.
std::string success_meaning(const VectorEnvironment& env) {
  switch (env.termination_meaning()) {
    case TerminationMeaning::goal:
      return "reached the goal";
    case TerminationMeaning::failure:
      return "lasted to the step limit without failing";
    case TerminationMeaning::neutral:
      break;
  }
  return "";
}

std::string vlr_settings_text(const VectorLearnReport& r) {
  std::string s;
  for (const auto& p : r.info->parameters) {
    const auto it = r.settings.find(p.name);
    s += (s.empty() ? "" : ", ") + p.name + "=" +
         (it != r.settings.end() ? it->second : p.default_value);
  }
  return s;
}

}  // namespace

std::string vector_learn_text(const VectorLearnReport& r) {
  const VectorRunResult& res = *r.result;
  std::string out;
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  out +=
      r.info->name + " (" + r.info->title + ", " + r.info->source + ") on " + r.env->name() + "\n";
  out += "settings: " + vlr_settings_text(r) + "\n";
  if (!r.features.empty()) out += "features: " + r.features + "\n";
  out += "runs: " + std::to_string(res.runs.size()) + " (seed " + std::to_string(r.seed) + "), " +
         thousands(r.budget) + (r.step_mode ? " steps" : " episodes") + " each, " +
         std::to_string(res.threads) + " thread" + (res.threads == 1 ? "" : "s") + ", " +
         num(res.seconds, 3) + " s" + (res.partial ? "  [PARTIAL: interrupted]" : "") + "\n\n";

  // Training curve: mean return of episodes in ten blocks.
  const std::vector<double> ret = res.mean_episode_return(), len = res.mean_episode_length();
  if (!ret.empty()) {
    std::vector<std::vector<std::string>> rows{{"episodes", "mean return", "mean length"}};
    const std::size_t blocks = std::min<std::size_t>(10, ret.size());
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t lo = ret.size() * b / blocks, hi = ret.size() * (b + 1) / blocks;
      double sr = 0, sl = 0;
      for (std::size_t e = lo; e < hi; ++e) sr += ret[e], sl += len[e];
      rows.push_back({std::to_string(lo + 1) + "-" + std::to_string(hi),
                      num(sr / static_cast<double>(hi - lo), 4),
                      num(sl / static_cast<double>(hi - lo), 4)});
    }
    out += "training (mean over runs of each episode, averaged in blocks):\n" + table(rows) + "\n";
  }

  // Evaluations of run 0 and the final one over runs.
  std::int64_t steps = 0, eval_steps = 0, updates = 0;
  for (const auto& run : res.runs)
    steps += run.steps, eval_steps += run.evaluation_steps, updates += run.updates;
  if (!res.runs.empty() && res.runs[0].evaluations.size() > 1) {
    const bool has_success = !success_meaning(*r.env).empty();
    std::vector<std::vector<std::string>> rows{
        {"after episode", "steps", "greedy return", "±95%", "length", "terminated"}};
    if (has_success) rows[0].push_back("success");
    for (const auto& g : res.runs[0].evaluations) {
      rows.push_back({std::to_string(g.episode), thousands(g.steps), num(g.mean_return, 5),
                      num(g.ci95, 3), num(g.mean_length, 5), pct(g.terminated_rate)});
      if (has_success) rows.back().push_back(pct(g.success_rate));
    }
    out += "greedy evaluations of run 0 (" + std::to_string(r.eval_episodes) +
           " episodes each, true dynamics):\n" + table(rows) + "\n";
  }
  const FinalGreedy f = final_greedy(res);
  if (f.runs > 0) {
    out += "final greedy policy over " + std::to_string(f.runs) + " run" +
           (f.runs == 1 ? "" : "s") + " (" + std::to_string(r.eval_episodes) +
           " evaluation episodes each):\n";
    out +=
        "  mean return  " + num(f.mean_return.mean, 6) + " ± " + num(f.mean_return.ci95, 3) + "\n";
    out +=
        "  mean length  " + num(f.mean_length.mean, 6) + " ± " + num(f.mean_length.ci95, 3) + "\n";
    out += "  terminated   " + pct(f.terminated_rate.mean) + " of evaluation episodes\n";
    if (const std::string what = success_meaning(*r.env); !what.empty())
      out += "  success      " + pct(f.success_rate.mean) + " (" + what + ")\n";
  }
  // The learner's own report (a fit error, its data), mean over the runs that have one.
  if (!res.runs.empty() && !res.runs[0].diagnostics.empty()) {
    std::vector<std::vector<std::string>> rows{{"learner reports", "mean over runs", "what"}};
    for (std::size_t k = 0; k < res.runs[0].diagnostics.size(); ++k) {
      double sum = 0.0;
      int count = 0;
      for (const auto& run : res.runs)
        if (k < run.diagnostics.size()) sum += run.diagnostics[k].value, ++count;
      rows.push_back({res.runs[0].diagnostics[k].name, num(sum / std::max(count, 1), 5),
                      res.runs[0].diagnostics[k].description});
    }
    out += table(rows) + "\n";
  }
  out += "environment steps: " + thousands(steps) + " training, " + thousands(eval_steps) +
         " evaluation; updates: " + thousands(updates) + "\n";
  return out;
}

nlohmann::json vector_learn_json(const VectorLearnReport& r) {
  using nlohmann::json;
  const VectorRunResult& res = *r.result;
  json settings = json::object();
  for (const auto& p : r.info->parameters) {
    const auto it = r.settings.find(p.name);
    settings[p.name] = it != r.settings.end() ? it->second : p.default_value;
  }
  json runs = json::array();
  for (std::size_t i = 0; i < res.runs.size(); ++i) {
    const auto& run = res.runs[i];
    json evals = json::array();
    for (const auto& g : run.evaluations)
      evals.push_back({{"episode", g.episode},
                       {"steps", g.steps},
                       {"episodes", g.episodes},
                       {"mean_return", finite_or_null(g.mean_return)},
                       {"ci95", finite_or_null(g.ci95)},
                       {"mean_length", finite_or_null(g.mean_length)},
                       {"terminated_rate", finite_or_null(g.terminated_rate)},
                       {"success_rate", finite_or_null(g.success_rate)}});
    json diagnostics = json::object();
    for (const auto& d : run.diagnostics) diagnostics[d.name] = finite_or_null(d.value);
    runs.push_back({{"run", i},
                    {"started", run.started},
                    {"complete", run.complete},
                    {"episode_return", run.episode_return},
                    {"episode_length", run.episode_length},
                    {"truncated_episodes", run.truncated_episodes},
                    {"env_steps", run.steps},
                    {"evaluation_steps", run.evaluation_steps},
                    {"updates", run.updates},
                    {"seconds", run.seconds},
                    {"evaluations", evals},
                    {"diagnostics", diagnostics}});
  }
  const FinalGreedy f = final_greedy(res);
  auto summary = [](const Summary& s) {
    return json{{"mean", finite_or_null(s.mean)}, {"ci95", finite_or_null(s.ci95)}, {"n", s.n}};
  };
  json doc{{"command", "learn"},
           {"algorithm", r.info->name},
           {"title", r.info->title},
           {"source", r.info->source},
           {"problem", r.problem},
           {"task", r.env->name()},
           {"termination", mdp::to_string(r.env->termination_meaning())},
           {"settings", settings},
           {"features", r.features},
           {"seed", r.seed},
           {"runs", res.runs.size()},
           {"threads", res.threads},
           {"budget", {{r.step_mode ? "steps" : "episodes", r.budget}}},
           {"eval_every", r.eval_every},
           {"eval_episodes", r.eval_episodes},
           {"partial", res.partial},
           {"seconds", res.seconds},
           {"mean_episode_return", res.mean_episode_return()},
           {"mean_episode_length", res.mean_episode_length()},
           {"final_greedy",
            {{"runs", f.runs},
             {"mean_return", summary(f.mean_return)},
             {"mean_length", summary(f.mean_length)},
             {"terminated_rate", summary(f.terminated_rate)},
             {"success_rate", summary(f.success_rate)}}},
           {"per_run", runs},
           {"notes", r.notes}};
  return doc;
}

}  // namespace mdp::lab
