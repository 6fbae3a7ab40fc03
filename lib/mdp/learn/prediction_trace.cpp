#include "mdp/learn/prediction_trace.hpp"

#include <cmath>
#include <string>

#include "mdp/learn/td_prediction.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

std::vector<VisitReturn> episode_returns(const RecordedEpisode& e, double gamma) {
  const std::size_t T = e.states.size();
  std::vector<VisitReturn> v(T);
  double g = 0.0;
  for (std::size_t k = T; k-- > 0;) {
    g = gamma * g + e.rewards[k];  // the learners' G ← γG + R_{t+1}
    v[k] = {static_cast<std::int64_t>(k), e.states[k], e.rewards[k], g, true};
  }
  for (std::size_t k = 0; k < T; ++k)
    for (std::size_t j = 0; j < k; ++j)
      if (e.states[j] == e.states[k]) {
        v[k].first_visit = false;
        break;
      }
  return v;
}

namespace {

// The only policy of a replayed environment: its single action `next` in every state.
LearnerConfig replay_config(const Environment& env, const std::string& algorithm, double alpha) {
  LearnerConfig c;
  c.algorithm = algorithm;
  c.alpha = StepSize::constant(alpha);
  c.policy.assign(static_cast<std::size_t>(ActionLayout(env).num_slots()), 1.0);
  return c;
}

void check_step_size(double alpha) {
  if (!(alpha > 0.0 && alpha <= 1.0))
    throw InvalidArgument("the step size α must be in (0, 1], got " + std::to_string(alpha));
}

}  // namespace

MonteCarloTrace trace_monte_carlo(const TrajectoryEnvironment& env, double alpha) {
  check_step_size(alpha);
  MonteCarloTrace t;
  t.gamma = env.discount();
  t.alpha = alpha;
  const auto& episodes = env.episodes();
  const auto S = static_cast<std::size_t>(env.num_states());
  t.episodes.resize(episodes.size());
  t.first_visit_returns.resize(S);
  t.every_visit_returns.resize(S);
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    auto& et = t.episodes[e];
    et.visits = episode_returns(episodes[e], t.gamma);
    std::vector<char> seen(S, 0);
    for (const auto& v : et.visits) {
      seen[static_cast<std::size_t>(v.state)] = 1;
      t.every_visit_returns[static_cast<std::size_t>(v.state)].push_back(v.ret);
      if (v.first_visit) t.first_visit_returns[static_cast<std::size_t>(v.state)].push_back(v.ret);
    }
    for (std::size_t s = 0; s < S; ++s)
      if (!seen[s] && static_cast<StateIndex>(s) != env.terminal())
        et.unvisited.push_back(static_cast<StateIndex>(s));
  }

  // The real learners, each on its own replay of the episodes.
  struct Method {
    const char* algorithm;
    std::vector<UpdateRecord> MonteCarloEpisodeTrace::*updates;
    std::vector<double>* value;
  };
  const Method methods[] = {
      {"mc-first-visit", &MonteCarloEpisodeTrace::first_visit, &t.first_visit_value},
      {"mc-every-visit", &MonteCarloEpisodeTrace::every_visit, &t.every_visit_value},
      {"mc-constant-alpha", &MonteCarloEpisodeTrace::constant_alpha, &t.constant_alpha_value}};
  for (const Method& m : methods) {
    auto replay = env.clone();
    auto learner = make_learner(replay_config(*replay, m.algorithm, alpha), *replay);
    learner->set_update_observer([&t, &m](const UpdateRecord& u) {
      (t.episodes.at(static_cast<std::size_t>(u.episode)).*m.updates).push_back(u);
    });
    Rng rng(0);  // the replay draws nothing: every state has a single action
    for (std::size_t e = 0; e < episodes.size(); ++e) run_episode(*learner, *replay, rng);
    *m.value = learner->state_values();
  }
  return t;
}

TdTrace trace_td0(const std::vector<std::string>& state_names,
                  const std::vector<ObservedStep>& steps, double gamma, double alpha) {
  check_step_size(alpha);
  if (steps.empty()) throw InvalidArgument("TD(0) needs at least one transition");
  const auto n = static_cast<StateIndex>(state_names.size());
  // An environment that only names the states: the learner's tables follow its layout, and
  // the transitions are fed to `TdZero::update` directly.
  std::vector<RecordedEpisode> dummy;
  for (const ObservedStep& s : steps) {
    if (s.state < 0 || s.state >= n || (!s.terminal && (s.next < 0 || s.next >= n)))
      throw InvalidArgument("a TD(0) transition names a state out of range");
    dummy.push_back({{s.state}, {s.reward}});
  }
  const TrajectoryEnvironment env(state_names, dummy, gamma);
  TdZero td(env, replay_config(env, "td0", alpha));
  TdTrace t;
  t.gamma = gamma;
  t.alpha = alpha;
  UpdateRecord last;
  td.set_update_observer([&last](const UpdateRecord& u) { last = u; });
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const ObservedStep& s = steps[i];
    const StateIndex next = s.terminal ? env.terminal() : s.next;
    TdUpdate u;
    u.next_value = td.value(next);
    td.update(s.state, s.reward, next, s.terminal, static_cast<std::int64_t>(i));
    u.update = last;
    u.value = td.state_values();
    t.updates.push_back(std::move(u));
  }
  t.final_value = td.state_values();
  return t;
}

}  // namespace mdp
