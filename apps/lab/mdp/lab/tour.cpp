#include "mdp/lab/tour.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <set>

#include "mdp/experiment/metrics.hpp"
#include "mdp/lab/compare_report.hpp"
#include "mdp/lab/format.hpp"
#include "mdp/lab/model_source.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/lab/tour_pendulum.hpp"
#include "mdp/lab/tour_text.hpp"
#include "mdp/model/error.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::lab {

namespace {

// One section of the tour: a problem, the learners compared on it, and how to tell the story.
struct Section {
  std::string id;            // a stable key for the JSON
  std::string title;         // "The recycling robot"
  std::string source;        // "Sutton & Barto, Example 3.3"
  std::string about;         // what the problem is, in two sentences
  std::string problem;       // the problem spec
  std::string learners;      // the learner specs, as `mdplab compare` takes them
  LearnerParams params;      // shared parameters
  std::string params_flags;  // the same as flags, for the "deeper" command
  bool steps = false;        // the budget counts steps (a continuing task)
  std::int64_t budget = 0, quick_budget = 0;
  int runs = 0, quick_runs = 0;
  std::vector<std::int64_t> checkpoints, quick_checkpoints;
  std::vector<Metric> metrics;    // the tables shown
  std::string report;             // the HTML file the "deeper" command writes
  std::vector<std::string> more;  // further commands (experiment, walkthrough)
  // The findings: sentences computed from the study's numbers.
  std::function<std::vector<std::string>(const Study&)> findings;
  // The pictures: grids, or a state table (text).
  std::function<std::string(const Study&, const LoadedModel&, const Style&)> pictures;
};

const mdp::LearnerComparison* learner(const Study& st, const std::string& label) {
  for (const auto& l : st.result.learners)
    if (l.label == label) return &l;
  return nullptr;
}

// The mean of a metric at the last checkpoint a learner reached (NaN if none).
double final_mean(const Study& st, const std::string& label, Metric metric) {
  const auto* l = learner(st, label);
  if (!l || l->checkpoints.empty() || l->checkpoints.back().runs == 0) return std::nan("");
  const auto& c = l->checkpoints.back();
  const mdp::Summary& s = metric == Metric::rms_error       ? c.rms_error
                          : metric == Metric::greedy_value  ? c.greedy_value
                          : metric == Metric::online_return ? c.online_return
                                                            : c.optimal_action_fraction;
  if (s.n == 0) return std::nan("");
  return metric == Metric::greedy_value || metric == Metric::online_return
             ? st.setup.m->to_user_value(s.mean)
             : s.mean;
}

std::string n3(double x) {
  return std::isfinite(x) ? num(x, 3) : "—";
}

// The policy half of render_grid's drawing (the values are shown elsewhere, or not at all).
std::string policy_part(const std::string& drawn) {
  const auto at = drawn.find("\nPolicy (");
  if (at == std::string::npos) return drawn;
  const auto eol = drawn.find('\n', at + 1);
  return drawn.substr(eol + 1);
}

std::string value_part(const std::string& drawn) {
  const auto at = drawn.find("\nPolicy (");
  return at == std::string::npos ? drawn : drawn.substr(0, at + 1);
}

// The majority greedy action of a learner's runs, as rows for render_grid.
std::vector<std::vector<mdp::RowIndex>> majority_rows(const mdp::Mdp& m,
                                                      const mdp::LearnerComparison& l) {
  std::vector<std::vector<mdp::RowIndex>> rows(static_cast<std::size_t>(m.num_states()));
  const auto majority = mdp::majority_greedy(l.result);
  for (mdp::StateIndex s = 0; s < m.num_states() && !majority.empty(); ++s)
    if (!m.is_terminal(s) && majority[s] >= 0) rows[s].push_back(m.row_begin(s) + majority[s]);
  return rows;
}

std::string exact_line(const Study& st) {
  const double ms = 1000.0 * st.ref_seconds;
  return fmt::format("Solved exactly by {}: certified error bound {}, in {} ms.", st.ref.method,
                     num(st.ref.error_bound, 2), ms < 0.1 ? "< 0.1" : num(ms, 2));
}

std::vector<Section> sections() {
  std::vector<Section> out;

  // 1. Control on a two-state continuing task: on-policy and off-policy targets.
  {
    Section s;
    s.id = "recycling-robot";
    s.title = "The recycling robot";
    s.source = "Sutton & Barto, Example 3.3";
    s.about =
        "A robot collects cans. With a high or a low battery it can search (and maybe run flat), "
        "wait, or — when low — recharge. Small enough to check by hand, and it "
        "never ends: a continuing task, learnt in steps rather than episodes.";
    s.problem = "recycling-robot";
    s.learners = "q-learning,sarsa,expected-sarsa";
    s.params.alpha = "1/n^0.6";
    s.params_flags = "--alpha 1/n^0.6";
    s.steps = true;
    s.budget = 100'000, s.quick_budget = 10'000;
    s.runs = 50, s.quick_runs = 4;
    s.checkpoints = {1000, 10'000, 100'000}, s.quick_checkpoints = {1000, 5000, 10'000};
    s.metrics = {Metric::rms_error};
    s.report = "robot.html";
    s.more = {"walkthrough value-iteration", "walkthrough policy-iteration"};
    s.findings = [](const Study& st) {
      std::vector<std::string> f;
      const auto& r = st.result;
      bool all_optimal = true;
      for (const auto& l : r.learners)
        for (const auto& c : l.checkpoints) all_optimal &= c.runs > 0 && c.optimal_runs == c.runs;
      if (all_optimal)
        f.push_back(
            "Every run of every learner has the optimal greedy policy at every checkpoint: with "
            "two states, finding π* is easy. The values are harder.");
      const double q = final_mean(st, "q-learning", Metric::rms_error),
                   sa = final_mean(st, "sarsa", Metric::rms_error),
                   e = final_mean(st, "expected-sarsa", Metric::rms_error);
      const std::string at = fmt::format("{} steps", r.checkpoints.back());
      if (q < sa && q < e)
        f.push_back(fmt::format(
            "Q-learning's error falls furthest ({} after {}): its target, R + γ max_a Q(S',a), "
            "makes it learn Q* itself whatever it does. Sarsa and Expected Sarsa end at {} and "
            "{}: they learn the values of the ε-greedy policy they follow (ε = 0.1), which are "
            "not Q* — on-policy against off-policy, in one table.",
            n3(q), at, n3(sa), n3(e)));
      else
        f.push_back(fmt::format("After {}: Q-learning {}, Sarsa {}, Expected Sarsa {}.", at, n3(q),
                                n3(sa), n3(e)));
      return f;
    };
    s.pictures = [](const Study& st, const LoadedModel&, const Style&) {
      const mdp::Mdp& m = *st.setup.m;
      std::vector<std::vector<std::string>> rows{{"state", "V*", "optimal action"}};
      for (mdp::StateIndex x = 0; x < m.num_states(); ++x) {
        std::string acts;
        for (mdp::RowIndex k : st.ref.optimal_rows[x])
          acts += (acts.empty() ? "" : ", ") + m.row_action_name(k);
        rows.push_back({m.state_name(x), num(m.to_user_value(st.ref.v[x]), 6), acts});
      }
      return table(rows);
    };
    out.push_back(std::move(s));
  }

  // 2. Prediction on the 4×4 gridworld: Monte Carlo against TD(0), measured against V^π.
  {
    Section s;
    s.id = "gridworld";
    s.title = "The 4×4 gridworld: evaluating a policy";
    s.source = "Sutton & Barto, Example 4.1";
    s.about =
        "Move on a 4×4 grid for −1 a step until you reach one of the two terminal corners (T). "
        "What is each cell "
        "worth when every move is chosen at random? That is V^π of the equiprobable random "
        "policy: the exact answer is one linear solve, (I − γP_π)v = r_π.";
    s.problem = "gridworld:map=sb-4.1";
    s.learners = "td0,mc-first-visit,mc-every-visit";
    s.params.alpha = "0.1";
    s.params_flags = "";
    s.budget = 1000, s.quick_budget = 100;
    s.runs = 100, s.quick_runs = 4;
    s.checkpoints = {10, 100, 1000}, s.quick_checkpoints = {10, 50, 100};
    s.metrics = {Metric::rms_error};
    s.report = "gridworld.html";
    s.more = {"experiment td-vs-mc", "walkthrough td0", "walkthrough monte-carlo"};
    s.findings = [](const Study& st) {
      std::vector<std::string> f;
      double lo = 0.0;
      for (double v : st.ref.v) lo = std::min(lo, st.setup.m->to_user_value(v));
      const double td = final_mean(st, "td0", Metric::rms_error),
                   fv = final_mean(st, "mc-first-visit", Metric::rms_error),
                   ev = final_mean(st, "mc-every-visit", Metric::rms_error);
      f.push_back(fmt::format(
          "Monte Carlo averages whole returns, so each of its estimates is unbiased from the "
          "first episode on. TD(0) bootstraps from its own estimates, which start at 0 while "
          "V^π goes down to {}: the information has to travel back from the corners one step "
          "per visit, and its constant α = 0.1 keeps a noise that never averages away.",
          num(lo, 3)));
      f.push_back(
          fmt::format("After {} episodes the RMS errors are {} (TD(0)), {} (first-visit "
                      "MC) and {} (every-visit MC).",
                      st.result.checkpoints.back(), n3(td), n3(fv), n3(ev)));
      return f;
    };
    s.pictures = [](const Study& st, const LoadedModel& lm, const Style& style) {
      const mdp::Mdp& m = *st.setup.m;
      RenderStyle rs;
      rs.utf8 = style.utf8;
      rs.color = style.color;
      const std::vector<std::vector<mdp::RowIndex>> none(static_cast<std::size_t>(m.num_states()));
      return "V^π of the random policy (Figure 4.1, k = ∞):\n" +
             indent_block(value_part(render_grid(m, *lm.grid, st.ref.v, none, rs)));
    };
    out.push_back(std::move(s));
  }

  // 3. Control on the cliff: what is learnt against what is earned while learning.
  {
    Section s;
    s.id = "cliff-walk";
    s.title = "The cliff walk: learning online";
    s.source = "Sutton & Barto, Example 6.6";
    s.about =
        "Walk from S to G along a cliff: −1 a step, −100 and back to S for stepping off. The "
        "shortest path runs along the edge. Learners explore with ε-greedy (ε = 0.1) and a "
        "step size α = 0.5, as in the book.";
    s.problem = "cliff-walk";
    s.learners = "q-learning,sarsa,expected-sarsa";
    s.params.alpha = "0.5";
    s.params_flags = "--alpha 0.5";
    s.budget = 500, s.quick_budget = 100;
    s.runs = 100, s.quick_runs = 4;
    s.checkpoints = {10, 100, 500}, s.quick_checkpoints = {10, 50, 100};
    s.metrics = {Metric::online_return, Metric::greedy_value};
    s.report = "cliff.html";
    s.more = {"experiment cliff", "walkthrough sarsa-vs-q"};
    s.findings = [](const Study& st) {
      std::vector<std::string> f;
      const double qo = final_mean(st, "q-learning", Metric::online_return),
                   so = final_mean(st, "sarsa", Metric::online_return),
                   eo = final_mean(st, "expected-sarsa", Metric::online_return),
                   qg = final_mean(st, "q-learning", Metric::greedy_value),
                   sg = final_mean(st, "sarsa", Metric::greedy_value);
      const std::string vstar = num(st.setup.m->to_user_value(st.ref.start_value), 6);
      if (so > qo && qg > sg)
        f.push_back(fmt::format(
            "The contrast of Figure 6.4. Q-learning learns the optimal path along the edge — "
            "its greedy policy is worth {} against V*(start) = {} — but it keeps exploring "
            "beside the cliff, falls off now and then, and earns only {} per episode while "
            "learning. Sarsa learns the value of the ε-greedy policy it actually follows, so "
            "it learns the safer path away from the edge: its greedy policy is worth {}, yet it "
            "earns more online ({}).",
            n3(qg), vstar, n3(qo), n3(sg), n3(so)));
      else
        f.push_back(
            fmt::format("Online return at the end: Q-learning {}, Sarsa {}; value of the "
                        "greedy policy: Q-learning {}, Sarsa {} (V*(start) = {}).",
                        n3(qo), n3(so), n3(qg), n3(sg), vstar));
      if (std::isfinite(eo))
        f.push_back(fmt::format(
            "Expected Sarsa averages over the next action instead of sampling it: less noise in "
            "its target, and {} per episode online.",
            n3(eo)));
      return f;
    };
    s.pictures = [](const Study& st, const LoadedModel& lm, const Style& style) {
      const mdp::Mdp& m = *st.setup.m;
      RenderStyle rs;
      rs.utf8 = style.utf8;
      rs.color = false;  // the policies only: no value heat map
      std::string o =
          "The optimal policy (every optimal action):\n" +
          indent_block(policy_part(render_grid(m, *lm.grid, st.ref.v, st.ref.optimal_rows, rs)));
      for (const char* name : {"q-learning", "sarsa"}) {
        const auto* l = learner(st, name);
        if (!l || !l->ran) continue;
        o += fmt::format("\n{}'s greedy policy (the action most of its {} runs chose):\n", name,
                         l->result.started_runs());
        o += indent_block(policy_part(
            render_grid(m, *lm.grid, mdp::mean_state_values(l->result), majority_rows(m, *l), rs)));
      }
      return o;
    };
    out.push_back(std::move(s));
  }

  // 4. The pendulum has no P to read, only a simulator: it is its own kind of section
  // (tour_pendulum.cpp), run after these.

  return out;
}

std::vector<std::string> deeper_commands(
    const Section& s, const Study& st, const std::function<bool(const std::string&)>& has_command) {
  std::vector<std::string> out;
  std::string c = "mdplab compare --problem " + s.problem + " --learners " + s.learners;
  if (!s.params_flags.empty()) c += " " + s.params_flags;
  c += fmt::format(" {} {} --runs {}", s.steps ? "--steps" : "--episodes", st.setup.training.budget,
                   st.setup.runs);
  if (st.setup.seed != 0) c += fmt::format(" --seed {}", st.setup.seed);
  c += " --report " + s.report;
  out.push_back(c);
  for (const auto& m : s.more)
    if (has_command(m.substr(0, m.find(' ')))) out.push_back("mdplab " + m);
  return out;
}

struct SectionResult {
  const Section* section;
  LoadedModel lm;
  Study study;
  std::vector<std::string> findings;
  std::vector<std::string> deeper;
};

std::string section_text(const SectionResult& r, std::size_t index, std::uint64_t seed,
                         const Style& style) {
  std::string o;
  const Section& s = *r.section;
  const Study& st = r.study;
  const std::string head = fmt::format("{} · {}", index + 1, s.title);
  o += "\n" + style.heading(head) + "  " + style.dim("(" + s.source + ")") + "\n";
  o += style.dim(style.rule(display_width(head) + 4 + display_width(s.source), false)) + "\n";
  o += wrap(s.about);
  const mdp::Mdp& m = *st.setup.m;
  o += wrap(fmt::format("{} states, {} actions, {} state–action rows, discount {}.", m.num_states(),
                        m.num_actions(), m.num_rows(), num(m.discount(), 6)));
  o += "\n" + wrap(exact_line(st)) + "\n";
  o += indent_block(s.pictures(st, r.lm, style));

  std::string names;
  for (std::size_t j = 0; j < st.setup.learners.size(); ++j)
    names += (j == 0                              ? ""
              : j + 1 == st.setup.learners.size() ? " and "
                                                  : ", ") +
             st.setup.learners[j].label;
  o += "\n" + wrap(fmt::format("{}: {} runs each of {} {}, seed {}; {}. Mean ± 95% confidence "
                               "interval over the runs:",
                               names, st.result.runs, st.setup.training.budget, checkpoint_unit(st),
                               seed, st.descriptions.front()));
  for (Metric metric : s.metrics) {
    o += "\n  " + style.bold(metric_title(st, metric)) + "\n";
    o += indent_block(metric_table(st, metric));
  }
  o += "\n";
  for (const auto& f : r.findings) o += wrap(f) + "\n";
  o += style.dim("Go deeper:") + "\n";
  for (const auto& c : r.deeper) o += "  " + c + "\n";
  return o;
}

}  // namespace

TourResult run_tour(const TourOptions& a, const TourProgress& progress,
                    const std::function<void(const std::string&)>& text_sink) {
  mdp::Stopwatch clock;
  const Style& style = a.style;
  const auto has_command = [&](const std::string& name) {
    return !a.has_command || a.has_command(name);
  };
  const auto emit = [&](const std::string& text) {
    if (text_sink) text_sink(text);
  };
  const std::vector<Section> all = sections();
  std::vector<SectionResult> done;
  bool partial = false;
  const std::size_t total = all.size() + 1;  // and the pendulum
  {
    const std::string title = "mdplab tour";
    emit(style.heading(title) + "  " +
         style.dim("exact solutions, and learners measured against them") + "\n");
    emit(style.dim(style.rule(66, true)) + "\n");
    emit(wrap(
        "mdplab solves finite Markov decision processes exactly, with a certified error bound, "
        "and runs the model-free learners of Sutton & Barto's Reinforcement Learning (2nd ed.) "
        "against those exact answers. Three classic problems follow. Each is solved exactly "
        "first; then learners that see only sampled transitions are trained many times from "
        "one seed, and measured against the exact answer. Last, the pendulum on a cart, where "
        "there is no model to solve until one is learned from a simulator."));
  }

  for (std::size_t i = 0; i < all.size() && !partial; ++i) {
    const Section& s = all[i];
    ModelSource mo;
    mo.problem = s.problem;
    SectionResult r{&s, load_model(mo), {}, {}, {}};
    StudySetup setup;
    setup.source = s.problem;
    setup.m = std::make_shared<const mdp::Mdp>(r.lm.mdp);
    setup.grid = r.lm.grid;
    setup.learners = parse_learner_specs(s.learners, s.params);
    setup.training.continuing = r.lm.mdp.num_terminal_states() == 0;
    setup.training.step_mode = s.steps;
    setup.training.budget = a.quick ? s.quick_budget : s.budget;
    setup.training.limit =
        setup.training.continuing ? kDefaultContinuingLimit : kDefaultEpisodicLimit;
    setup.runs = a.quick ? s.quick_runs : s.runs;
    setup.seed = a.seed;
    setup.threads = a.threads;
    setup.checkpoints = a.quick ? s.quick_checkpoints : s.checkpoints;
    const std::string part = fmt::format("tour {}/{} {}", i + 1, total, s.id);
    r.study = run_study(std::move(setup), [&](std::int64_t d, std::int64_t t) {
      return !progress || progress(part, "", d, t);
    });
    partial = r.study.result.partial;
    r.findings = s.findings(r.study);
    r.deeper = deeper_commands(s, r.study, has_command);
    emit(section_text(r, i, a.seed, style));
    done.push_back(std::move(r));
  }

  std::optional<TourPendulum> pendulum;
  if (!partial) {
    const std::string part = fmt::format("tour {}/{} pendulum", total, total);
    pendulum = run_tour_pendulum(
        {a.quick, a.seed},
        [&](const std::string& stage, std::int64_t d, std::int64_t t) {
          return !progress || progress(part, stage, d, t);
        },
        has_command);
    partial = pendulum->partial;
    emit(tour_pendulum_text(*pendulum, all.size(), style));
  }

  std::vector<std::string> next{"mdplab problems", "mdplab solve --problem car-rental --render",
                                "mdplab learn --problem windy-gridworld --algo sarsa --render"};
  for (const char* c : {"experiment", "walkthrough"})
    if (has_command(c)) next.push_back(fmt::format("mdplab {} --help", c));

  TourResult result;
  result.partial = partial;
  {
    nlohmann::json& j = result.json;
    j["tour"] = "mdplab tour";
    j["quick"] = a.quick;
    j["seed"] = a.seed;
    j["partial"] = partial;
    nlohmann::json secs = nlohmann::json::array();
    for (const auto& r : done) {
      nlohmann::json s;
      s["id"] = r.section->id;
      s["title"] = r.section->title;
      s["source"] = r.section->source;
      s["about"] = r.section->about;
      s["exact"] = exact_line(r.study);
      nlohmann::json shown = nlohmann::json::array();
      for (Metric metric : r.section->metrics) shown.push_back(metric_title(r.study, metric));
      s["tables"] = shown;
      s["findings"] = r.findings;
      s["deeper"] = r.deeper;
      s["comparison"] = study_json(r.study);
      secs.push_back(s);
    }
    if (pendulum) secs.push_back(tour_pendulum_json(*pendulum));
    j["sections"] = secs;
    j["next"] = next;
    j["seconds"] = clock.seconds();
  }
  {
    std::string o = "\n" + style.heading("Where next") + "\n";
    o += style.dim(style.rule(10, false)) + "\n";
    for (const auto& c : next) o += "  " + c + "\n";
    o += wrap(
        "The manual is in docs/ (docs/index.md); `mdplab COMMAND --help` lists a "
        "command's options.");
    o += "\n" +
         style.dim(fmt::format("Tour {} in {:.1f} s, seed {}; the same seed gives the "
                               "same numbers on any machine and thread count.",
                               partial ? "INTERRUPTED (partial)" : "done", clock.seconds(),
                               a.seed)) +
         "\n";
    emit(o);
  }
  return result;
}

}  // namespace mdp::lab
