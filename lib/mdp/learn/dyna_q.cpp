#include "mdp/learn/dyna_q.hpp"

#include <algorithm>

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& DynaQ::algorithm() {
  static const AlgorithmInfo info{
      .name = "dyna-q",
      .title = "Tabular Dyna-Q (planning with a learned model)",
      .section = "§8.2",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::planning(), learner_parameter::dyna_model(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<DynaQ>,
  };
  return info;
}

DynaQ::DynaQ(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()),
      model_(q_.size()),
      state_known_(static_cast<std::size_t>(env.num_states()), 0),
      taken_count_(static_cast<std::size_t>(env.num_states()), 0),
      taken_(q_.size(), 0) {
  if (config_.dyna_model == DynaModel::sample) {
    outcomes_.resize(q_.size());
    samples_.assign(q_.size(), 0);
  }
}

void DynaQ::q_update(StateIndex s, int a, double reward, StateIndex next, bool terminal,
                     std::int64_t t, bool planning) {
  // Q(S,A) ← Q(S,A) + α[R + γ max_a Q(S',a) − Q(S,A)]
  const double target = reward + gamma_ * max_bootstrap(next, terminal);
  const std::int64_t k = slot(s, a);
  const double before = q_[k], alpha = step_size(k);
  q_[k] += alpha * (target - before);
  report(t, s, a, target, alpha, before, planning);
}

// S&B §8.2, "Tabular Dyna-Q" (one episode of its "Loop forever"):
//   (a) S ← current (nonterminal) state
//   (b) A ← ε-greedy(S, Q)
//   (c) Take action A; observe resultant reward, R, and state, S'
//   (d) Q(S,A) ← Q(S,A) + α[R + γ max_a Q(S',a) − Q(S,A)]
//   (e) Model(S,A) ← R, S'   (assuming deterministic environment)
//   (f) Loop repeat n times:
//         S ← random previously observed state
//         A ← random action previously taken in S
//         R, S' ← Model(S,A)
//         Q(S,A) ← Q(S,A) + α[R + γ max_a Q(S',a) − Q(S,A)]

int DynaQ::choose(Rng& rng) {
  return behave(state(), episode_steps(), rng);
}  // (a), (b)

void DynaQ::learn(const Transition& r, Rng& rng) {
  const std::int64_t t = episode_steps();
  const StateIndex s = r.state;
  const int a = r.action;
  q_update(s, a, r.reward, r.next, r.terminated, t, false);  // (d)
  const std::int64_t k = slot(s, a);                         // (e)
  if (!model_[k].known) {
    if (!state_known_[s]) state_known_[s] = 1, observed_.push_back(s);
    taken_[layout_.begin(s) + taken_count_[s]++] = a;
    ++model_pairs_;
  }
  if (config_.dyna_model == DynaModel::last) {
    model_[k] = {r.reward, r.next, r.terminated, true};
  } else {
    model_[k].known = true;
    auto& seen = outcomes_[k];
    auto it = std::find_if(seen.begin(), seen.end(), [&](const Seen& o) {
      return o.next == r.next && o.terminal == r.terminated;
    });
    if (it == seen.end()) it = seen.insert(seen.end(), Seen{r.next, r.terminated, 0, 0.0});
    ++it->count;
    it->reward_sum += r.reward;
    ++samples_[k];
  }
  for (int i = 0; i < config_.planning_steps; ++i) {  // (f)
    const StateIndex ps = observed_[rng.below(observed_.size())];
    const int pa =
        taken_[layout_.begin(ps) +
               static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(taken_count_[ps])))];
    const std::int64_t pk = slot(ps, pa);
    if (config_.dyna_model == DynaModel::last) {
      const Outcome& o = model_[pk];
      q_update(ps, pa, o.reward, o.next, o.terminal, t, true);
    } else {
      // An outcome drawn with its observed frequency, with its mean reward.
      auto u = static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(samples_[pk])));
      const Seen* o = outcomes_[pk].data();
      while (u >= o->count) u -= o->count, ++o;
      q_update(ps, pa, o->reward_sum / static_cast<double>(o->count), o->next, o->terminal, t,
               true);
    }
  }
}

}  // namespace mdp
