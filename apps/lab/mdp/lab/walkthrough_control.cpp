// The sarsa-vs-q walkthrough: one episode of Sarsa and one of Q-learning on the cliff walk,
// step by step with both targets, then the greedy paths each learns (S&B Example 6.6,
// Figure 6.4). The steps are the real learners' (mdp/learn/control_trace.hpp).

#include "mdp/lab/walkthrough_control.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/run.hpp"
#include "mdp/lab/format.hpp"
#include "mdp/lab/model_source.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/learn/control_trace.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/solver.hpp"

namespace mdp::lab {

namespace {

// Episodes end at the goal; this only guards a walk that never finds it.
constexpr std::int64_t kEpisodeLimit = 10'000;

mdp::LearnerConfig config_for(const std::string& algo, const SarsaVsQWalkthroughOptions& a) {
  mdp::LearnerConfig c;
  c.algorithm = algo;
  c.alpha = mdp::StepSize::constant(a.alpha);
  c.exploration = mdp::Exploration::epsilon_greedy(mdp::Schedule::constant(a.epsilon));
  return c;
}

std::string q_text(const mdp::Mdp& m, mdp::StateIndex s, const std::vector<double>& q) {
  std::string out;
  for (std::size_t i = 0; i < q.size(); ++i)
    out += fmt::format("{}{} {}", i ? ", " : "",
                       m.row_action_name(m.row_begin(s) + static_cast<mdp::RowIndex>(i)),
                       wnum(q[i], 4));
  return out;
}

nlohmann::json q_json(const mdp::Mdp& m, mdp::StateIndex s, const std::vector<double>& q) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < q.size(); ++i)
    j[m.row_action_name(m.row_begin(s) + static_cast<mdp::RowIndex>(i))] = q[i];
  return j;
}

std::string action_name(const mdp::Mdp& m, mdp::StateIndex s, int a) {
  return m.row_action_name(m.row_begin(s) + a);
}

// "(Sarsa's target would be 89.67 lower)": what the other learner would have aimed at.
std::string other_target_note(bool sarsa, const mdp::ControlStep& s) {
  const double d =
      sarsa ? s.q_learning_target - s.sarsa_target : s.sarsa_target - s.q_learning_target;
  return fmt::format("   ({}'s target would be {} {})", sarsa ? "Q-learning" : "Sarsa",
                     wnum(std::abs(d), 4), d < 0 ? "lower" : "higher");
}

// `cliff_reward` marks the steps off the cliff (1 for tasks without one).
// Sarsa's box (Sutton & Barto §6.4).
const std::vector<std::string> kSarsaCode{
    "Parameters: step size α ∈ (0, 1], small ε > 0",
    "Q(s, a) ← 0 for every state s and action a (0 at the terminal state)",
    "loop for each episode:",
    "  initialise S; choose A from S ε-greedily from Q",
    "  loop for each step of the episode:",
    "    take action A, observe R, S'",
    "    choose A' from S' ε-greedily from Q",
    "    Q(S,A) ← Q(S,A) + α·[R + γ·Q(S',A') − Q(S,A)]",
    "    S ← S';  A ← A'",
    "  until S is terminal",
};

// Q-learning's box (Sutton & Barto §6.5).
const std::vector<std::string> kQLearningCode{
    "Parameters: step size α ∈ (0, 1], small ε > 0",
    "Q(s, a) ← 0 for every state s and action a (0 at the terminal state)",
    "loop for each episode:",
    "  initialise S",
    "  loop for each step of the episode:",
    "    choose A from S ε-greedily from Q; take action A, observe R, S'",
    "    Q(S,A) ← Q(S,A) + α·[R + γ·max_a Q(S',a) − Q(S,A)]",
    "    S ← S'",
    "  until S is terminal",
};

// The page's columns of the control walkthrough: V = max Q, then Q for each action name.
std::vector<std::string> q_columns(const mdp::Mdp& m) {
  std::vector<std::string> names;
  for (mdp::RowIndex k = 0; k < m.num_rows(); ++k)
    if (std::find(names.begin(), names.end(), m.row_action_name(k)) == names.end())
      names.push_back(m.row_action_name(k));
  std::vector<std::string> out{"V = max Q"};
  for (const auto& a : names) out.push_back("Q(·," + a + ")");
  return out;
}

// The page's view of Q (one slot per row): V = max Q and Q per action column, and the greedy
// action names (first maximiser, as the learner breaks ties).
void q_view(const mdp::Mdp& m, const std::vector<std::string>& columns,
            const std::vector<double>& q, StepView& v) {
  const auto S = static_cast<std::size_t>(m.num_states());
  v.values.assign(columns.size(), std::vector<double>(S, std::nan("")));
  v.arrows.assign(S, "");
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const auto i = static_cast<std::size_t>(s);
    if (m.is_terminal(s) || m.row_begin(s) == m.row_end(s)) {
      v.values[0][i] = 0.0;
      continue;
    }
    mdp::RowIndex best = m.row_begin(s);
    for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
      const double x = q[static_cast<std::size_t>(k)];
      if (x > q[static_cast<std::size_t>(best)]) best = k;
      const auto c = std::find(columns.begin(), columns.end(), "Q(·," + m.row_action_name(k) + ")");
      v.values[static_cast<std::size_t>(c - columns.begin())][i] = x;
    }
    v.values[0][i] = q[static_cast<std::size_t>(best)];
    v.arrows[i] = m.row_action_name(best);
  }
}

NarrationSection narrate_episode(const mdp::Mdp& m, const std::string& algo,
                                 const std::string& title, const mdp::ControlEpisodeTrace& t,
                                 std::int64_t episode, double cliff_reward, std::vector<double> q) {
  const std::vector<std::string> columns = q_columns(m);
  const bool sarsa = algo == "sarsa";
  const double gamma = m.discount();
  NarrationSection sec;
  sec.key = sarsa ? "sarsa" : "q_learning";
  sec.noun = "steps";
  sec.heading = fmt::format("{}, episode {} ({} steps, return {}):\n\n", title, episode,
                            t.stats.length, wnum(t.stats.total_reward));
  int differ = 0;
  for (const mdp::ControlStep& s : t.steps) {
    const std::string S = m.state_name(s.state), A = action_name(m, s.state, s.action);
    const std::string Sn =
        s.terminated ? m.state_name(s.next) + " (terminal)" : m.state_name(s.next);
    std::string text = fmt::format(
        "t = {}: {} --{}--> {}, R = {}{}   ({})\n", s.t, S, A, Sn, signed_num(s.reward),
        s.reward == cliff_reward ? " (off the cliff: back to the start)" : "",
        s.greedy ? "greedy"
                 : "exploring: not greedy for Q(S,·) = " + q_text(m, s.state, s.q_at_choice));
    std::string sarsa_t, q_t;
    if (s.terminated) {
      sarsa_t = q_t = fmt::format("{} (terminal: nothing to bootstrap)", wnum(s.reward));
    } else {
      double mx = s.q_next[0];
      std::size_t arg = 0;
      for (std::size_t i = 1; i < s.q_next.size(); ++i)
        if (s.q_next[i] > mx) mx = s.q_next[i], arg = i;
      const std::string an =
          s.next_action >= 0 ? action_name(m, s.next, s.next_action) : std::string("?");
      sarsa_t =
          s.next_action >= 0
              ? fmt::format("R + γ·Q(S',{}) = {} + {}·{} = {}", an, wnum(s.reward), wnum(gamma),
                            factor(s.q_next[static_cast<std::size_t>(s.next_action)], 4),
                            wnum(s.sarsa_target, 4))
              : fmt::format("{} (A' chosen but not taken: the episode was cut)",
                            wnum(s.sarsa_target, 4));
      q_t = fmt::format("R + γ·max Q(S',·) = {} + {}·{} = {}", wnum(s.reward), wnum(gamma),
                        factor(mx, 4), wnum(s.q_learning_target, 4));
      text +=
          fmt::format("  Q(S',·) = {};  next action A' = {}{}\n", q_text(m, s.next, s.q_next), an,
                      s.next_action >= 0 && s.q_next[static_cast<std::size_t>(s.next_action)] < mx
                          ? fmt::format(" (exploratory; the max is {})",
                                        action_name(m, s.next, static_cast<int>(arg)))
                          : "");
    }
    const bool different = s.sarsa_target != s.q_learning_target;
    differ += different;
    text += fmt::format("  Sarsa target       {}{}\n", sarsa_t, sarsa ? "   ← used" : "");
    text += fmt::format("  Q-learning target  {}{}\n", q_t, sarsa ? "" : "   ← used");
    const auto& u = s.update;
    text += fmt::format("  Q({}, {}) ← {} + {}·({} − {}) = {}{}\n\n", S, A, wnum(u.old_value, 4),
                        wnum(u.step_size), wnum(u.target, 4), factor(u.old_value, 4),
                        wnum(u.new_value, 4), different ? other_target_note(sarsa, s) : "");
    nlohmann::json j{{"t", s.t},
                     {"state", S},
                     {"action", A},
                     {"greedy", s.greedy},
                     {"q_at_choice", q_json(m, s.state, s.q_at_choice)},
                     {"reward", s.reward},
                     {"next", m.state_name(s.next)},
                     {"terminated", s.terminated},
                     {"sarsa_target", s.sarsa_target},
                     {"q_learning_target", s.q_learning_target},
                     {"target", u.target},
                     {"alpha", u.step_size},
                     {"old", u.old_value},
                     {"new", u.new_value}};
    if (!s.terminated) {
      j["q_next"] = q_json(m, s.next, s.q_next);
      j["next_action"] = s.next_action >= 0 ? nlohmann::json(action_name(m, s.next, s.next_action))
                                            : nlohmann::json();
    }
    // The page's view: Q after this update, the transition S → S' and the update line.
    const auto slot = static_cast<std::size_t>(m.row_begin(s.state) + s.action);
    if (slot >= q.size() || q[slot] != u.old_value)
      throw std::logic_error("sarsa-vs-q: the traced Q differs from the learner's before a step");
    q[slot] = u.new_value;
    StepView view;
    view.title = fmt::format("t = {}: {} --{}--> {}, R = {}", s.t, S, A, Sn, signed_num(s.reward));
    q_view(m, columns, q, view);
    view.highlight = {s.state};
    view.transition = std::make_pair(s.state, s.next);
    view.computation = computation_lines(text);
    view.line = sarsa ? 7 : 6;
    sec.steps.push_back({text, j, std::move(view)});
  }
  sec.pseudocode = sarsa ? kSarsaCode : kQLearningCode;
  int explored = 0;
  for (const auto& s : t.steps) explored += !s.greedy;
  sec.footer = fmt::format(
      "In this episode {} of {} moves were exploratory, and at {} {} the two targets "
      "differed.\n\n",
      explored, t.steps.size(), differ, differ == 1 ? "step" : "steps");
  sec.summary = {{"episode", episode},
                 {"length", t.stats.length},
                 {"return", t.stats.total_reward},
                 {"exploratory_moves", explored},
                 {"steps_where_targets_differ", differ}};
  return sec;
}

std::string path_text(const mdp::Mdp& m, const mdp::GreedyPath& p) {
  std::string out;
  for (mdp::RowIndex k : p.rows) out += (out.empty() ? "" : " ") + m.row_action_name(k);
  return out;
}

nlohmann::json path_json(const mdp::Mdp& m, const mdp::GreedyPath& p) {
  nlohmann::json actions = nlohmann::json::array(), states = nlohmann::json::array();
  for (mdp::RowIndex k : p.rows) actions.push_back(m.row_action_name(k));
  for (mdp::StateIndex s : p.states) states.push_back(m.state_name(s));
  return {{"actions", actions},
          {"states", states},
          {"steps", p.rows.size()},
          {"return", p.total_reward},
          {"reaches_terminal", p.reaches_terminal},
          {"loops", p.loops}};
}

std::string path_summary(const mdp::Mdp& m, const mdp::GreedyPath& p) {
  if (p.reaches_terminal)
    return fmt::format("{} steps to {}, return {}: {}", p.rows.size(),
                       m.state_name(p.states.back()), wnum(p.total_reward), path_text(m, p));
  return fmt::format("the greedy policy {} after {} steps and never reaches the goal: {}",
                     p.loops ? "loops" : "stops", p.rows.size(), path_text(m, p));
}

// The learned values, with arrows only along the greedy path from the start.
std::string path_drawing(const mdp::Mdp& m, const mdp::problems::GridLayout& g,
                         const std::vector<double>& v, const mdp::GreedyPath& p,
                         const std::string& title, const RenderStyle& style) {
  std::vector<std::vector<mdp::RowIndex>> arrows(static_cast<std::size_t>(m.num_states()));
  for (std::size_t i = 0; i < p.rows.size(); ++i)
    arrows[static_cast<std::size_t>(p.states[i])].push_back(p.rows[i]);
  return render_grid(m, g, v, arrows, style, title);
}

// The default episode to narrate: once both learners follow their learned paths (from episode
// 100 on), the first in which Q-learning's run 1 gets the task's worst reward — on the cliff,
// the exploratory step off the edge that its optimal path risks and Sarsa's avoids. The last
// training episode if that never happens.
std::int64_t auto_episode(const mdp::MdpEnvironment& proto, const mdp::LearnerConfig& c,
                          const SarsaVsQWalkthroughOptions& a, double worst) {
  constexpr std::int64_t kSettled = 100;
  auto env = proto.clone();
  auto learner = mdp::make_learner(c, *env);
  mdp::Rng rng(a.seed, 0);
  while (learner->episodes() < a.episodes) {
    const std::int64_t e = learner->episodes() + 1;
    if (e < kSettled) {
      mdp::run_episode(*learner, *env, rng);
      continue;
    }
    const mdp::ControlEpisodeTrace t = mdp::trace_control_episode(*learner, *env, rng);
    for (const auto& s : t.steps)
      if (s.reward == worst && worst < 0.0) return e;
  }
  return a.episodes;
}

}  // namespace

std::int64_t parse_narrated_episode(const std::string& text) {
  if (text == "auto") return 0;
  std::int64_t episode = 0;
  std::size_t used = 0;
  try {
    episode = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || episode < 1)
    throw mdp::InvalidArgument("--narrate: expected auto or an episode number ≥ 1, got '" + text +
                               "'");
  return episode;
}

Narration narrate_sarsa_vs_q(const SarsaVsQWalkthroughOptions& a) {
  if (!(a.alpha > 0.0 && a.alpha <= 1.0))
    throw mdp::InvalidArgument("--alpha must be in (0, 1], got " + wnum(a.alpha));
  if (!(a.epsilon >= 0.0 && a.epsilon <= 1.0))
    throw mdp::InvalidArgument("--epsilon must be in [0, 1], got " + wnum(a.epsilon));
  ModelSource source;
  source.problem = a.problem;
  const LoadedModel lm = load_model(source);
  const mdp::Mdp& m = lm.mdp;
  const bool cliff = a.problem.rfind("cliff-walk", 0) == 0;
  const mdp::MdpEnvironment proto(m, kEpisodeLimit);
  const mdp::Solution exact = mdp::solve(m, mdp::SolveMethod::policy_iteration);
  // The most likely start state (the cliff's S): the sampler's start distribution.
  const auto& start_states = proto.sampler()->start_distribution();
  mdp::StateIndex start = 0;
  for (std::size_t s = 0; s < start_states.size(); ++s)
    if (start_states[s] > start_states[static_cast<std::size_t>(start)])
      start = static_cast<mdp::StateIndex>(s);

  double worst = 0.0;  // the worst reward of the task (the cliff's −100)
  for (double r : m.rewards()) worst = std::min(worst, r);
  if (a.episodes < 1)
    throw mdp::InvalidArgument(fmt::format("--episodes must be positive, got {}", a.episodes));
  if (a.runs < 1)
    throw mdp::InvalidArgument(fmt::format("--runs must be positive, got {}", a.runs));
  if (a.narrate_episode < 0)
    throw mdp::InvalidArgument(fmt::format(
        "--narrate: expected auto or an episode number ≥ 1, got {}", a.narrate_episode));
  std::int64_t narrate = a.narrate_episode;
  if (narrate > 0) {
    if (narrate > a.episodes)
      throw mdp::InvalidArgument(fmt::format(
          "--narrate {} is beyond the {} training episodes (--episodes)", narrate, a.episodes));
  } else {
    narrate = auto_episode(proto, config_for("q-learning", a), a, worst);
  }

  Narration n;
  n.name = "sarsa-vs-q";
  n.intro = fmt::format(
      "Sarsa vs Q-learning on {} (Sutton & Barto 2nd ed. Example 6.6), α = {}, ε-greedy with\n"
      "ε = {}, γ = {}, seed {}. Both learn Q(S,A) ← Q(S,A) + α·(target − Q(S,A)) after every\n"
      "step, with different targets:\n"
      "  Sarsa (§6.4, on-policy):      R + γ·Q(S',A'), A' the action it actually takes next\n"
      "  Q-learning (§6.5, off-policy): R + γ·max_a Q(S',a), whatever it does next\n"
      "Below: episode {} of each learner (run 1 of {}), then the greedy paths after {}\n"
      "episodes. Each step shows both targets; the one the learner uses is marked.\n\n",
      lm.source, wnum(a.alpha), wnum(a.epsilon), wnum(m.discount()), a.seed, narrate, a.runs,
      a.episodes);
  n.page = {m.state_names(), q_columns(m), lm.grid};
  n.setup = {{"problem", lm.source},   {"alpha", a.alpha}, {"epsilon", a.epsilon},
             {"gamma", m.discount()},  {"seed", a.seed},   {"narrated_episode", narrate},
             {"episodes", a.episodes}, {"runs", a.runs}};

  struct Learned {
    std::string algo, title;
    std::vector<double> v;
    mdp::GreedyPath path, majority;
    double online = 0.0;
    std::vector<double> online_runs;
  };
  std::vector<Learned> learned;
  const std::int64_t window = std::min<std::int64_t>(100, a.episodes);
  for (const auto& [algo, title] :
       {std::pair<std::string, std::string>{"sarsa", "Sarsa"},
        std::pair<std::string, std::string>{"q-learning", "Q-learning"}}) {
    const mdp::LearnerConfig c = config_for(algo, a);
    // Run 1 by hand, exactly as run_experiment runs it (Rng(seed, 0), its own clone), so that
    // one of its episodes can be traced.
    auto env = proto.clone();
    auto learner = mdp::make_learner(c, *env);
    mdp::Rng rng(a.seed, 0);
    while (learner->episodes() + 1 < narrate) mdp::run_episode(*learner, *env, rng);
    const std::vector<double> q_before = learner->action_values();
    const mdp::ControlEpisodeTrace trace = mdp::trace_control_episode(*learner, *env, rng);
    n.sections.push_back(
        narrate_episode(m, algo, title, trace, narrate, cliff ? worst : 1.0, q_before));
    while (learner->episodes() < a.episodes) mdp::run_episode(*learner, *env, rng);

    mdp::ExperimentOptions o;
    o.runs = a.runs;
    o.seed = a.seed;
    o.episodes = a.episodes;
    const mdp::ExperimentResult r = mdp::run_experiment(proto, c, o);
    if (r.runs[0].q != learner->action_values())
      throw std::logic_error("sarsa-vs-q: the traced run differs from the experiment's run 1");
    Learned l{algo,
              title,
              learner->state_values(),
              mdp::greedy_path(m, learner->greedy_actions(), start),
              mdp::greedy_path(m, mdp::majority_greedy(r), start),
              0.0,
              {}};
    const auto mean = r.mean_episode_return();
    for (std::size_t e = mean.size() - static_cast<std::size_t>(window); e < mean.size(); ++e)
      l.online += mean[e] / static_cast<double>(window);
    learned.push_back(std::move(l));
  }

  std::string c = fmt::format(
      "After {} episodes ({} runs, seed {}):\n"
      "  mean return per episode over the last {} episodes, while learning (Figure 6.4):\n"
      "    Sarsa {}, Q-learning {}\n"
      "  the exact optimum from {} is V* = {} (policy iteration)\n\n",
      a.episodes, a.runs, a.seed, window, wnum(learned[0].online, 4), wnum(learned[1].online, 4),
      m.state_name(start), wnum(exact.value[static_cast<std::size_t>(start)]));
  for (const Learned& l : learned) {
    c += fmt::format("{} — greedy path of run 1: {}\n", l.title, path_summary(m, l.path));
    c += fmt::format("{} — majority greedy path of the {} runs: {}\n", l.title, a.runs,
                     path_summary(m, l.majority));
    if (lm.grid)
      c += "\n" +
           path_drawing(m, *lm.grid, l.v, l.path, fmt::format("{}'s greedy path (run 1)", l.title),
                        a.style) +
           "\n";
  }
  if (cliff)
    c += "Why Sarsa learns the safe path: its target uses the action it actually takes next, and\n"
         "that action is ε-greedy. Beside the cliff a random next move steps off the edge with\n"
         "probability ε/4, and that −100 enters Sarsa's targets for the edge cells (see the\n"
         "steps above where A' is exploratory), so it learns the value of walking there with\n"
         "its own exploration and prefers the rows further up. Q-learning's target takes the\n"
         "max over the next actions — the value of acting greedily afterwards — so it learns\n"
         "the optimal path along the edge, and falls off more often while it explores: the\n"
         "lower return per episode above (S&B Figure 6.4). With ε → 0 both reach the optimum.\n";
  n.conclusion = c;
  nlohmann::json res = nlohmann::json::object();
  for (const Learned& l : learned)
    res[l.algo == "sarsa" ? "sarsa" : "q_learning"] = {
        {"mean_return_last_episodes", l.online},
        {"window", window},
        {"greedy_path", path_json(m, l.path)},
        {"majority_greedy_path", path_json(m, l.majority)}};
  res["optimal_value_from_start"] = exact.value[static_cast<std::size_t>(start)];
  res["start"] = m.state_name(start);
  n.result = res;
  return n;
}

namespace {

std::vector<WalkthroughOption> declare_sarsa_vs_q(SarsaVsQWalkthroughOptions& o) {
  return {
      {"--problem,-p",
       "The task (an episodic problem of the library; the explanation is the cliff's)", &o.problem},
      {"--alpha", "Step size α", &o.alpha},
      {"--epsilon", "ε of the ε-greedy behaviour", &o.epsilon},
      {"--narrate",
       "Which episode of run 1 to narrate: a number (1 = the first, from zero values), or auto "
       "— from episode 100 on, the first in which Q-learning steps off the cliff (the task's "
       "worst reward)",
       ParsedField{
           [&o](const std::string& text) { o.narrate_episode = parse_narrated_episode(text); },
           "auto"}},
      {"--episodes", "Training episodes per run", &o.episodes, true, OptionBound::positive},
      {"--runs,-r", "Independent runs for the majority path and the mean return", &o.runs, true,
       OptionBound::positive},
      {"--seed,-s", "The seed: run i draws from Rng(seed, i)", &o.seed},
      {"", "", &o.style},
  };
}

}  // namespace

WalkthroughInfo sarsa_vs_q_walkthrough() {
  return make_walkthrough(
      "sarsa-vs-q",
      "One Sarsa and one Q-learning episode on the cliff walk with both targets at every step, "
      "then the greedy paths each learns",
      "Defaults are the book's: α 0.5, ε 0.1, 500 episodes. Run 1 is narrated and then trained "
      "on; it is the same run as run 1 of the experiment (checked). --steps K shows the first K "
      "steps of each narrated episode.",
      &declare_sarsa_vs_q, &narrate_sarsa_vs_q);
}

}  // namespace mdp::lab
