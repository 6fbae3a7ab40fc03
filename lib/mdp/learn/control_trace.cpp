#include "mdp/learn/control_trace.hpp"

#include <algorithm>
#include <stdexcept>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

// Forwards everything to the learner's environment and logs each step, so the trace sees
// exactly the experience the learner saw.
class RecordingEnvironment final : public Environment {
 public:
  struct Logged {
    StateIndex state;
    int action;
    StepResult result;
  };

  explicit RecordingEnvironment(Environment& inner) : inner_(inner) {}

  StateIndex num_states() const noexcept override { return inner_.num_states(); }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    return inner_.actions(s);
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return inner_.state_names();
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return inner_.action_names();
  }
  double discount() const noexcept override { return inner_.discount(); }
  std::string name() const override { return inner_.name(); }
  StateIndex reset(Rng& rng) override {
    log.clear();
    return inner_.reset(rng);
  }
  StepResult step(int action, Rng& rng) override {
    const StateIndex s = inner_.observation();
    const StepResult r = inner_.step(action, rng);
    log.push_back({s, action, r});
    return r;
  }
  StateIndex observation() const noexcept override { return inner_.observation(); }
  std::int64_t max_episode_steps() const noexcept override { return inner_.max_episode_steps(); }
  void set_max_episode_steps(std::int64_t limit) override { inner_.set_max_episode_steps(limit); }
  const Mdp* model() const noexcept override { return inner_.model(); }
  std::unique_ptr<Environment> clone() const override { return inner_.clone(); }

  std::vector<Logged> log;

 private:
  Environment& inner_;
};

}  // namespace

ControlEpisodeTrace trace_control_episode(Learner& learner, Environment& env, Rng& rng,
                                          std::int64_t max_steps) {
  const std::string& algo = learner.info().name;
  const bool sarsa = algo == "sarsa";
  if (!sarsa && algo != "q-learning")
    throw InvalidArgument("a control trace narrates sarsa or q-learning, not '" + algo + "'");
  const ActionLayout& layout = learner.layout();
  const double gamma = learner.gamma();
  std::vector<double> shadow = learner.action_values();  // Q as the learner holds it
  auto row = [&](StateIndex s) {
    return std::vector<double>(shadow.begin() + layout.begin(s), shadow.begin() + layout.end(s));
  };
  auto max_of = [](const std::vector<double>& q) { return *std::max_element(q.begin(), q.end()); };

  RecordingEnvironment rec(env);
  ControlEpisodeTrace trace;
  auto& steps = trace.steps;
  learner.set_update_observer([&](const UpdateRecord& u) {
    if (u.planning) return;
    const auto t = static_cast<std::size_t>(u.step);
    if (t != steps.size() || t >= rec.log.size())
      throw std::logic_error("control trace: an update out of step with the experience");
    const auto& lg = rec.log[t];
    ControlStep cs;
    cs.t = u.step;
    cs.state = lg.state;
    cs.action = lg.action;
    cs.reward = lg.result.reward;
    cs.next = lg.result.next;
    cs.terminated = lg.result.terminated;
    // Sarsa chose A_t before updating (S_{t−1}, A_{t−1}): the values it chose from are the ones
    // the previous update read. Q-learning chooses after the previous update.
    cs.q_at_choice = sarsa && t > 0 ? steps[t - 1].q_next : row(cs.state);
    cs.greedy = cs.q_at_choice[static_cast<std::size_t>(cs.action)] == max_of(cs.q_at_choice);
    if (!cs.terminated) cs.q_next = row(cs.next);
    cs.q_learning_target =
        cs.reward + gamma * (cs.terminated ? 0.0 : max_of(cs.q_next));  // QLearning's arithmetic
    cs.sarsa_target = cs.reward;
    if (t > 0) {
      // The previous step's A' is this step's A.
      ControlStep& prev = steps[t - 1];
      prev.next_action = cs.action;
      prev.sarsa_target =
          prev.reward + gamma * prev.q_next[static_cast<std::size_t>(cs.action)];  // Sarsa's
    }
    cs.update = u;
    shadow[static_cast<std::size_t>(layout.begin(cs.state) + cs.action)] = u.new_value;
    steps.push_back(std::move(cs));
  });
  try {
    trace.stats = run_episode(learner, rec, rng, max_steps);
  } catch (...) {
    learner.set_update_observer({});
    throw;
  }
  learner.set_update_observer({});

  // Sarsa chose A' at the last step of a truncated episode but never took it, so the log
  // cannot show it: that one target is the learner's own.
  if (sarsa && !steps.empty() && !steps.back().terminated)
    steps.back().sarsa_target = steps.back().update.target;
  for (const ControlStep& cs : steps) {
    const double expected = sarsa ? cs.sarsa_target : cs.q_learning_target;
    if (cs.update.target != expected)
      throw std::logic_error("control trace: the recomputed target differs from the learner's");
  }
  return trace;
}

GreedyPath greedy_path(const Mdp& m, const std::vector<int>& greedy, StateIndex start,
                       std::int64_t max_steps) {
  GreedyPath p;
  std::vector<char> seen(static_cast<std::size_t>(m.num_states()), 0);
  StateIndex s = start;
  p.states.push_back(s);
  for (std::int64_t n = 0; n < max_steps; ++n) {
    if (m.is_terminal(s)) {
      p.reaches_terminal = true;
      return p;
    }
    if (seen[static_cast<std::size_t>(s)]) {
      p.loops = true;
      return p;
    }
    seen[static_cast<std::size_t>(s)] = 1;
    const int a = greedy.at(static_cast<std::size_t>(s));
    if (a < 0 || a >= m.num_actions_in(s))
      throw InvalidArgument("greedy_path: no valid action in state '" + m.state_name(s) + "'");
    const RowIndex k = m.row_begin(s) + a;
    NonzeroIndex best = m.nz_begin(k);
    for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
      if (m.probabilities()[j] > m.probabilities()[best]) best = j;
    p.rows.push_back(k);
    p.total_reward += m.rewards()[best];
    s = m.next_states()[best];
    p.states.push_back(s);
  }
  p.reaches_terminal = m.is_terminal(s);
  return p;
}

}  // namespace mdp
