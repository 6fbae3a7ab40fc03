// The monte-carlo and td0 walkthroughs: prediction on given experience, update by update,
// narrated from the real learners' updates (mdp/learn/prediction_trace.hpp).

#include "mdp/lab/walkthrough_prediction.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "mdp/lab/format.hpp"
#include "mdp/lab/walkthrough_input.hpp"
#include "mdp/learn/prediction_trace.hpp"
#include "mdp/model/error.hpp"

namespace mdp::lab {

namespace {

// The default experience: an episode in the style of the book's examples, and a second one that
// never visits A (so the narration shows a state left out of an episode).
const std::vector<std::string> kDefaultEpisodes{"A,-2,B,+3,A,-2,B,+3,A,-2", "B,+1,C,+2"};
const std::vector<std::string> kDefaultTransitions{"A,+3,A", "A,-2,B", "B,+1,terminal"};

std::string list(const std::vector<double>& xs) {
  std::string out;
  for (double x : xs) out += (out.empty() ? "" : ", ") + wnum(x);
  return out;
}

std::string episode_text(const std::vector<std::string>& names, const mdp::RecordedEpisode& e) {
  std::string out;
  for (std::size_t t = 0; t < e.states.size(); ++t)
    out += fmt::format("{} ({}) ", names[static_cast<std::size_t>(e.states[t])],
                       signed_num(e.rewards[t]));
  return out + "terminal";
}

// First-visit MC prediction's box (Sutton & Barto §5.1), with the every-visit and constant-α
// variants on its update line.
const std::vector<std::string> kMonteCarloCode{
    "Input: a policy π to evaluate",
    "V(s) ← 0, Returns(s) ← an empty list, for every state s",
    "loop for each episode:",
    "  generate an episode following π: S0, A0, R1, S1, …, S(T−1), A(T−1), RT",
    "  G ← 0",
    "  for t = T−1, T−2, …, 0:",
    "    G ← γ·G + R(t+1)",
    "    if S_t is not in S0 … S(t−1) (first-visit only; every-visit always):",
    "      append G to Returns(S_t); V(S_t) ← average(Returns(S_t))  (constant-α: V ← V + α·(G − "
    "V))",
};

// Tabular TD(0) for estimating v_π (Sutton & Barto §6.1).
const std::vector<std::string> kTd0Code{
    "Input: the policy π to evaluate; step size α ∈ (0, 1]",
    "V(s) ← 0 for every state s (V(terminal) = 0)",
    "loop for each episode:",
    "  initialise S",
    "  loop for each step of the episode:",
    "    A ← the action π gives for S; take A, observe R, S'",
    "    V(S) ← V(S) + α·[R + γ·V(S') − V(S)]",
    "    S ← S'",
    "  until S is terminal",
};

void check_rates(const PredictionWalkthroughOptions& a) {
  if (!(a.gamma > 0.0 && a.gamma <= 1.0))
    throw mdp::InvalidArgument("--gamma must be in (0, 1], got " + wnum(a.gamma));
  if (!(a.alpha > 0.0 && a.alpha <= 1.0))
    throw mdp::InvalidArgument("--alpha must be in (0, 1], got " + wnum(a.alpha));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// monte-carlo

Narration narrate_monte_carlo(const MonteCarloWalkthroughOptions& a) {
  check_rates(a);
  const EpisodeInput in = read_episodes(a.episodes, a.file, kDefaultEpisodes);
  const mdp::TrajectoryEnvironment env(in.states, in.episodes, a.gamma);
  const mdp::MonteCarloTrace t = mdp::trace_monte_carlo(env, a.alpha);
  const auto& names = in.states;  // the terminal state is never printed as a visit
  auto name = [&](mdp::StateIndex s) { return names[static_cast<std::size_t>(s)]; };

  Narration n;
  n.name = "monte-carlo";
  n.intro = fmt::format(
      "Monte Carlo prediction on {} {}, γ = {} (Sutton & Barto 2nd ed. §5.1 and eq. 6.1)\n"
      "The return that follows time t is G_t = R_{{t+1}} + γ·G_{{t+1}}, with G_T = 0 at the end.\n"
      "First-visit MC averages, for each state, the returns that follow its first visit in each\n"
      "episode; every-visit MC averages the returns of all its visits. Both keep the average\n"
      "online, V ← V + (G − V)/N; constant-α MC uses V ← V + α·(G − V) instead (α = {}).\n"
      "A state an episode never visits gets no return from it.\n\n",
      in.episodes.size(), in.episodes.size() == 1 ? "episode" : "episodes", wnum(a.gamma),
      wnum(a.alpha));
  nlohmann::json eps = nlohmann::json::array();
  for (const auto& l : in.lines) eps.push_back({{"text", l.text}, {"from", l.origin}});
  n.setup = {{"episodes", eps}, {"states", names}, {"gamma", a.gamma}, {"alpha", a.alpha}};

  NarrationSection sec;
  sec.key = "episodes";
  sec.noun = "episodes";
  // The three estimates as the page draws them: no value until a state's first return.
  const double none = std::nan("");
  std::vector<std::vector<double>> estimates(3, std::vector<double>(names.size(), none));
  for (std::size_t e = 0; e < t.episodes.size(); ++e) {
    const auto& et = t.episodes[e];
    const auto T = et.visits.size();
    std::string text = fmt::format("Episode {} ({}): {}\n", e + 1, in.lines[e].origin,
                                   episode_text(names, in.episodes[e]));
    text += fmt::format("  Returns, computed backwards from the end (G_{} = 0):\n", T);
    std::vector<std::vector<std::string>> rows{
        {"t", "S_t", "R_t+1", "G_t = R_t+1 + γ·G_t+1", "visit"}};
    std::vector<std::int64_t> first_time(names.size(), -1);
    for (const auto& v : et.visits)
      if (v.first_visit) first_time[static_cast<std::size_t>(v.state)] = v.t;
    for (std::size_t k = T; k-- > 0;) {
      const auto& v = et.visits[k];
      const double next = k + 1 < T ? et.visits[k + 1].ret : 0.0;
      rows.push_back(
          {std::to_string(v.t), name(v.state), signed_num(v.reward),
           fmt::format("{} + {}·{} = {}", wnum(v.reward), wnum(a.gamma), factor(next), wnum(v.ret)),
           v.first_visit ? "first visit"
                         : fmt::format("again (first at t = {})",
                                       first_time[static_cast<std::size_t>(v.state)])});
    }
    for (const auto& line : split_lines(table(rows))) text += "    " + line + "\n";

    auto appended = [&](bool first_only) {
      std::string out;
      for (std::size_t s = 0; s < names.size(); ++s) {
        std::string g;
        for (const auto& v : et.visits)
          if (static_cast<std::size_t>(v.state) == s && (v.first_visit || !first_only))
            g += fmt::format("{}G_{} = {}", g.empty() ? "" : ", ", v.t, wnum(v.ret));
        if (!g.empty()) out += fmt::format("{}{}: {}", out.empty() ? "" : ";  ", names[s], g);
      }
      return out;
    };
    text += "  First-visit MC appends the return of each state's first visit:\n    " +
            appended(true) + "\n";
    text += "  Every-visit MC appends the return of every visit:\n    " + appended(false) + "\n";
    if (!et.unvisited.empty()) {
      std::string u;
      for (mdp::StateIndex s : et.unvisited) u += (u.empty() ? "" : ", ") + name(s);
      text += fmt::format(
          "  Not visited in this episode: {} — no return is appended, and the estimate{} "
          "do{} not move.\n",
          u, et.unvisited.size() == 1 ? "" : "s", et.unvisited.size() == 1 ? "es" : "");
    }
    text += "  The learners' updates, in the order of the book's loop (t = T−1 down to 0):\n";
    auto averaged = [&](const char* title, const std::vector<mdp::UpdateRecord>& us) {
      std::string out = fmt::format("    {}\n", title);
      for (const auto& u : us) {
        const double count = std::round(1.0 / u.step_size);
        out += fmt::format("      t = {}  {}: N = {}, V = {} + ({} − {})/{} = {}\n", u.step,
                           name(u.state), wnum(count), wnum(u.old_value), wnum(u.target),
                           factor(u.old_value), wnum(count), wnum(u.new_value));
      }
      return out;
    };
    text += averaged("first-visit, V ← V + (G − V)/N:", et.first_visit);
    text += averaged("every-visit, V ← V + (G − V)/N:", et.every_visit);
    text += fmt::format("    constant-α, V ← V + α·(G − V), α = {}:\n", wnum(a.alpha));
    for (const auto& u : et.constant_alpha)
      text += fmt::format("      t = {}  {}: V = {} + {}·({} − {}) = {}\n", u.step, name(u.state),
                          wnum(u.old_value), wnum(u.step_size), wnum(u.target), factor(u.old_value),
                          wnum(u.new_value));
    text += "\n";

    nlohmann::json returns = nlohmann::json::array();
    for (const auto& v : et.visits)
      returns.push_back({{"t", v.t},
                         {"state", name(v.state)},
                         {"reward", v.reward},
                         {"G", v.ret},
                         {"first_visit", v.first_visit}});
    auto updates_json = [&](const std::vector<mdp::UpdateRecord>& us, bool counts) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& u : us) {
        nlohmann::json r{{"t", u.step},
                         {"state", name(u.state)},
                         {"G", u.target},
                         {"old", u.old_value},
                         {"new", u.new_value}};
        if (counts)
          r["N"] = std::llround(1.0 / u.step_size);
        else
          r["alpha"] = u.step_size;
        j.push_back(r);
      }
      return j;
    };
    nlohmann::json unvisited = nlohmann::json::array();
    for (mdp::StateIndex s : et.unvisited) unvisited.push_back(name(s));
    StepView view;
    view.title = fmt::format("Episode {} ({}): {} steps", e + 1, in.lines[e].origin, T);
    const std::vector<mdp::UpdateRecord>* lists[] = {&et.first_visit, &et.every_visit,
                                                     &et.constant_alpha};
    for (std::size_t c = 0; c < 3; ++c)
      for (const auto& u : *lists[c]) estimates[c][static_cast<std::size_t>(u.state)] = u.new_value;
    view.values = estimates;
    for (const auto& v : et.visits)
      if (v.first_visit) view.highlight.push_back(v.state);
    view.mark = "visited";
    view.computation = computation_lines(text);
    view.line = 8;
    sec.steps.push_back({text,
                         {{"episode", e + 1},
                          {"from", in.lines[e].origin},
                          {"returns", returns},
                          {"unvisited", unvisited},
                          {"updates",
                           {{"first_visit", updates_json(et.first_visit, true)},
                            {"every_visit", updates_json(et.every_visit, true)},
                            {"constant_alpha", updates_json(et.constant_alpha, false)}}}},
                         std::move(view)});
  }
  sec.pseudocode = kMonteCarloCode;
  n.sections.push_back(std::move(sec));
  n.page = {names, {"first-visit V", "every-visit V", "constant-α V"}, std::nullopt};

  std::vector<std::vector<std::string>> rows{
      {"state", "first-visit returns", "V", "every-visit returns", "V", "constant-α V"}};
  nlohmann::json fv = nlohmann::json::object(), ev = nlohmann::json::object(),
                 fr = nlohmann::json::object(), er = nlohmann::json::object(),
                 ca = nlohmann::json::object();
  for (std::size_t s = 0; s < names.size(); ++s) {
    const auto& f = t.first_visit_returns[s];
    const auto& v = t.every_visit_returns[s];
    rows.push_back({names[s], "[" + list(f) + "]", wnum(t.first_visit_value[s]),
                    "[" + list(v) + "]", wnum(t.every_visit_value[s]),
                    wnum(t.constant_alpha_value[s])});
    fv[names[s]] = t.first_visit_value[s];
    ev[names[s]] = t.every_visit_value[s];
    fr[names[s]] = f;
    er[names[s]] = v;
    ca[names[s]] = t.constant_alpha_value[s];
  }
  n.conclusion = fmt::format(
      "After {} {}:\n\n{}\n"
      "First-visit and every-visit V are the averages of their returns, reached online by\n"
      "V ← V + (G − V)/N; constant-α MC weights recent returns more heavily. A state with no\n"
      "returns keeps its initial value 0.\n",
      in.episodes.size(), in.episodes.size() == 1 ? "episode" : "episodes", table(rows));
  n.result = {{"first_visit", {{"returns", fr}, {"V", fv}}},
              {"every_visit", {{"returns", er}, {"V", ev}}},
              {"constant_alpha", {{"V", ca}}}};
  return n;
}

// ---------------------------------------------------------------------------------------------
// td0

Narration narrate_td0(const Td0WalkthroughOptions& a) {
  check_rates(a);
  const TransitionInput in = read_transitions(a.transitions, a.file, kDefaultTransitions);
  const mdp::TdTrace t = mdp::trace_td0(in.states, in.steps, a.gamma, a.alpha);
  const auto& names = in.states;
  auto next_name = [&](const mdp::ObservedStep& s) {
    return s.terminal ? std::string("terminal") : names[static_cast<std::size_t>(s.next)];
  };
  auto values = [&](const std::vector<double>& v) {
    std::string out;
    for (std::size_t s = 0; s < names.size(); ++s)
      out += fmt::format("{}{} {}", s ? ", " : "", names[s], wnum(v[s]));
    return out;
  };
  auto values_json = [&](const std::vector<double>& v) {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t s = 0; s < names.size(); ++s) j[names[s]] = v[s];
    return j;
  };

  Narration n;
  n.name = "td0";
  n.intro = fmt::format(
      "TD(0) on {} {}, α = {}, γ = {}, from V = 0 (Sutton & Barto 2nd ed. §6.1, eq. 6.2)\n"
      "After each transition S → S' with reward R, one update:\n"
      "  δ = R + γ·V(S') − V(S)     (the TD error; V(terminal) = 0)\n"
      "  V(S) ← V(S) + α·δ\n"
      "TD(0) bootstraps: its target R + γ·V(S') uses the current estimate of the next state,\n"
      "so it learns from each step without waiting for the end of the episode.\n\n",
      in.steps.size(), in.steps.size() == 1 ? "transition" : "transitions", wnum(a.alpha),
      wnum(a.gamma));
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t i = 0; i < in.steps.size(); ++i)
    steps.push_back({{"state", names[static_cast<std::size_t>(in.steps[i].state)]},
                     {"reward", in.steps[i].reward},
                     {"next", next_name(in.steps[i])},
                     {"from", in.lines[i].origin}});
  n.setup = {{"transitions", steps}, {"states", names}, {"gamma", a.gamma}, {"alpha", a.alpha}};

  NarrationSection sec;
  sec.key = "updates";
  sec.noun = "transitions";
  for (std::size_t i = 0; i < t.updates.size(); ++i) {
    const auto& st = in.steps[i];
    const auto& u = t.updates[i].update;
    const std::string s = names[static_cast<std::size_t>(st.state)], nx = next_name(st);
    std::string text = fmt::format("Transition {} ({}): {} → {}, R = {}\n", i + 1,
                                   in.lines[i].origin, s, nx, signed_num(st.reward));
    text += fmt::format("  target R + γ·V({}) = {} + {}·{} = {}\n", nx, wnum(st.reward),
                        wnum(a.gamma), factor(t.updates[i].next_value), wnum(u.target));
    text += fmt::format("  δ = target − V({}) = {} − {} = {}\n", s, wnum(u.target),
                        factor(u.old_value), wnum(u.error));
    text += fmt::format("  V({}) ← {} + {}·{} = {}\n", s, wnum(u.old_value), wnum(u.step_size),
                        factor(u.error), wnum(u.new_value));
    text += fmt::format("  V is now: {}\n\n", values(t.updates[i].value));
    StepView view;
    view.title = fmt::format("Transition {}: {} → {}, R = {}", i + 1, s, nx, signed_num(st.reward));
    view.values = {t.updates[i].value};
    view.highlight = {st.state};
    if (!st.terminal) view.transition = std::make_pair(st.state, st.next);
    view.computation = computation_lines(text);
    view.line = 6;
    sec.steps.push_back({text,
                         {{"transition", i + 1},
                          {"state", s},
                          {"reward", st.reward},
                          {"next", nx},
                          {"v_next", t.updates[i].next_value},
                          {"target", u.target},
                          {"td_error", u.error},
                          {"alpha", u.step_size},
                          {"old", u.old_value},
                          {"new", u.new_value},
                          {"V", values_json(t.updates[i].value)}},
                         std::move(view)});
  }
  sec.pseudocode = kTd0Code;
  n.sections.push_back(std::move(sec));
  n.page = {names, {"V"}, std::nullopt};
  n.conclusion = fmt::format("After {} {}: V = {}.\n", t.updates.size(),
                             t.updates.size() == 1 ? "update" : "updates", values(t.final_value));
  n.result = {{"V", values_json(t.final_value)}};
  return n;
}

namespace {

// The options both take; `items` is the positional list of episodes or transitions.
std::vector<WalkthroughOption> declare_prediction(PredictionWalkthroughOptions& o,
                                                  std::vector<std::string>& items,
                                                  bool transitions) {
  return {
      {transitions ? "transitions" : "episodes",
       transitions ? "Transitions S,R,S' or episodes S,R,S,R,...,S,R (see below)"
                   : "Episodes S,R,S,R,...,S,R, one per argument (see below)",
       &items, false},
      {"--file,-f",
       std::string("Read the ") + (transitions ? "transitions" : "episodes") +
           " from FILE, one per line",
       &o.file, false},
      {"--gamma", "Discount γ in (0, 1]", &o.gamma},
      {"--alpha", transitions ? "Step size α in (0, 1]" : "Step size α of constant-α MC, in (0, 1]",
       &o.alpha}};
}

std::vector<WalkthroughOption> declare_monte_carlo(MonteCarloWalkthroughOptions& o) {
  return declare_prediction(o, o.episodes, false);
}

std::vector<WalkthroughOption> declare_td0(Td0WalkthroughOptions& o) {
  return declare_prediction(o, o.transitions, true);
}

}  // namespace

WalkthroughInfo monte_carlo_walkthrough() {
  return make_walkthrough("monte-carlo",
                          "First-visit vs every-visit Monte Carlo (and constant-α) on given "
                          "episodes: which returns each averages",
                          input_format_help(false) +
                              "\nWithout input: the episodes A,-2,B,+3,A,-2,B,+3,A,-2 and "
                              "B,+1,C,+2.",
                          &declare_monte_carlo, &narrate_monte_carlo);
}

WalkthroughInfo td0_walkthrough() {
  return make_walkthrough(
      "td0", "TD(0) one transition at a time, with each target and TD error",
      input_format_help(true) + "\nWithout input: the transitions A,+3,A  A,-2,B  B,+1,terminal.",
      &declare_td0, &narrate_td0);
}

}  // namespace mdp::lab
