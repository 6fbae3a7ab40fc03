#include "mdp/learn/td_afterstate.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/env/afterstate_environment.hpp"
#include "mdp/learn/learner_parameters.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

const AlgorithmInfo& Td0Afterstate::algorithm() {
  static const AlgorithmInfo info{
      .name = "td0-afterstate",
      .title = "TD(0) on afterstates (the tic-tac-toe learner)",
      .section = "§1.5, §6.8",
      .kind = LearnerKind::control,
      .needs_afterstates = true,
      .parameters = {learner_parameter::alpha(), learner_parameter::epsilon(),
                     learner_parameter::initial_value(), learner_parameter::learn_exploratory()},
      .make = make_learner_of<Td0Afterstate>,
  };
  return info;
}

Td0Afterstate::Td0Afterstate(const Environment& env, const LearnerConfig& config)
    : Learner(env, config, algorithm()) {
  const auto* a = dynamic_cast<const AfterstateEnvironment*>(&env);
  if (!a)
    throw InvalidArgument(
        "td0-afterstate needs a task whose moves have afterstates (a game: "
        "tic-tac-toe, tank-duel); '" +
        env.name() + "' has none");
  slot_after_.resize(static_cast<std::size_t>(layout_.num_slots()));
  for (StateIndex s = 0; s < layout_.num_states(); ++s)
    for (int k = 0; k < layout_.size(s); ++k)
      slot_after_[static_cast<std::size_t>(layout_.begin(s) + k)] = a->afterstate(s, k);
  w_.assign(static_cast<std::size_t>(a->num_afterstates()), config_.initial_value.value);
  updates_.assign(w_.size(), 0);
}

std::vector<double> Td0Afterstate::action_values() const {
  std::vector<double> q(slot_after_.size());
  for (std::size_t k = 0; k < q.size(); ++k) q[k] = w_[static_cast<std::size_t>(slot_after_[k])];
  return q;
}

std::vector<double> Td0Afterstate::state_values() const {
  std::vector<double> v(static_cast<std::size_t>(layout_.num_states()), 0.0);
  for (StateIndex s = 0; s < layout_.num_states(); ++s) {
    if (layout_.size(s) == 0) continue;
    double best = -INFINITY;
    for (int k = 0; k < layout_.size(s); ++k)
      best = std::max(best, w_[static_cast<std::size_t>(after(s, k))]);
    v[static_cast<std::size_t>(s)] = best;
  }
  return v;
}

void Td0Afterstate::set_afterstate_values(std::vector<double> w) {
  if (w.size() != w_.size())
    throw InvalidArgument("td0-afterstate: " + std::to_string(w.size()) + " values given for " +
                          std::to_string(w_.size()) + " afterstates");
  for (double x : w)
    if (!std::isfinite(x)) throw InvalidArgument("td0-afterstate: a value is not finite");
  w_ = std::move(w);
}

int Td0Afterstate::move(StateIndex s, std::int64_t t, Rng& rng) {
  const int n = layout_.size(s);
  scratch_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    scratch_[static_cast<std::size_t>(k)] = w_[static_cast<std::size_t>(after(s, k))];
  const double eps = config_.exploration.parameter(episodes(), steps() + t);
  const int a = Exploration::select_epsilon_greedy(scratch_, eps, rng);
  exploratory_ =
      scratch_[static_cast<std::size_t>(a)] < *std::max_element(scratch_.begin(), scratch_.end());
  return a;
}

int Td0Afterstate::choose(Rng& rng) {
  // S&B §1.5 (Figure 1.1): at each move, look at the afterstates of the legal moves; usually
  // move greedily to the one of highest value (the highest estimated probability of winning),
  // occasionally (probability ε) to a random one instead. The first move of an episode is
  // chosen here, every later one in `learn`, after the backup it decides.
  return episode_steps() == 0 ? move(state(), 0, rng) : next_action_;
}

void Td0Afterstate::learn(const Transition& r, Rng& rng) {
  // The backup of S&B eq. (1.1) on afterstates, V(S_t) ← V(S_t) + α[V(S_{t+1}) − V(S_t)], with
  // the rewards and discount of the MDP form: the target is R + γ W(B_{t+1}) (R alone when the
  // game is over). It is made after the next move B_{t+1} is chosen, since that is the value
  // backed up; before an exploratory move it is skipped unless learn_from_exploration.
  const std::int64_t t = episode_steps();
  const std::int64_t b = after(r.state, r.action);
  double target = r.reward;
  next_action_ = -1;
  bool update = true;
  if (!r.terminated) {
    next_action_ = move(r.next, t + 1, rng);
    target += gamma_ * w_[static_cast<std::size_t>(after(r.next, next_action_))];
    update = config_.learn_from_exploration || !exploratory_;
  }
  if (!update) return;
  auto& wb = w_[static_cast<std::size_t>(b)];
  const auto n = ++updates_[static_cast<std::size_t>(b)];
  const double before = wb, alpha = config_.alpha(n);
  wb += alpha * (target - before);
  if (observed())
    notify({episodes(), t, r.state, r.action, target, target - before, alpha, before, wb});
}

}  // namespace mdp
