#include "mdp/learn/eligibility_control.hpp"

#include "mdp/learn/learner_parameters.hpp"

namespace mdp {

const AlgorithmInfo& SarsaLambda::algorithm() {
  static const AlgorithmInfo info{
      .name = "sarsa-lambda",
      .title = "Sarsa(λ)",
      .section = "§12.7",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::lambda(), learner_parameter::trace(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<SarsaLambda>,
  };
  return info;
}

const AlgorithmInfo& WatkinsQLambda::algorithm() {
  static const AlgorithmInfo info{
      .name = "q-lambda",
      .title = "Watkins's Q(λ)",
      .section = "§12.10",
      .kind = LearnerKind::control,
      .parameters = {learner_parameter::alpha(), learner_parameter::exploration(),
                     learner_parameter::epsilon(), learner_parameter::temperature(),
                     learner_parameter::lambda(), learner_parameter::trace(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<WatkinsQLambda>,
  };
  return info;
}

namespace {

// Q ← Q + αδz over the active trace, each entry with its own (cached) step size.
void apply_trace(HugePageVector<double>& q, const EligibilityTrace& z, const StepSize& alpha,
                 const std::vector<double>& entry_alpha, double delta) {
  if (!alpha.needs_counts()) {
    const double ad = alpha.parameter() * delta;
    z.for_each([&](std::int64_t i, double zi) { q[i] += ad * zi; });
  } else {
    z.for_each([&](std::int64_t i, double zi) { q[i] += entry_alpha[i] * delta * zi; });
  }
}

}  // namespace

SarsaLambda::SarsaLambda(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()), z_(q_.size(), config.trace_cutoff) {}

// S&B §12.7, "Sarsa(λ) with binary features and linear function approximation" (tabular:
// F(S,A) = {the slot of (S,A)}):
//   Initialize S;  choose A ~ ε-greedy according to Q(S,·);  z ← 0
//   Loop for each step of episode:
//     Take action A, observe R, S'
//     δ ← R − Q(S,A);  z(S,A) ← z(S,A) + 1 (accumulating) or 1 (replacing)
//     If S' is terminal: Q ← Q + αδz; go to next episode
//     Choose A' ~ ε-greedy according to Q(S',·)
//     δ ← δ + γQ(S',A')
//     Q ← Q + αδz;  z ← γλz
//     S ← S';  A ← A'

void SarsaLambda::begin(StateIndex) {
  z_.clear();
}

int SarsaLambda::choose(Rng& rng) {
  return episode_steps() == 0 ? behave(state(), 0, rng) : next_action_;
}

void SarsaLambda::learn(const Transition& r, Rng& rng) {
  const std::int64_t t = episode_steps();
  const std::int64_t k = slot(r.state, r.action);
  const double before = q_[k];
  if (config_.trace == TraceKind::accumulating)
    z_.add(k, 1.0);
  else
    z_.set(k, 1.0);
  const double alpha = step_size(k);  // counts the visit; each entry keeps its own α
  next_action_ = -1;
  double target = r.reward;
  if (!r.terminated) {
    next_action_ = behave(r.next, t + 1, rng);
    target += gamma_ * q_[slot(r.next, next_action_)];
  }
  // δ = R + γQ(S',A') − Q(S,A), summed in the same order as Sarsa's target so that λ = 0
  // reproduces Sarsa bit for bit.
  const double delta = target - before;
  apply_trace(q_, z_, config_.alpha, alpha_, delta);
  report(t, r.state, r.action, target, alpha, before);
  if (!r.terminated && !r.truncated) z_.decay(gamma_ * config_.lambda);
}

WatkinsQLambda::WatkinsQLambda(const Environment& env, const LearnerConfig& config)
    : ControlLearner(env, config, algorithm()), z_(q_.size(), config.trace_cutoff) {}

// Watkins's Q(λ), S&B §12.10 (tabular form: first edition, Figure 7.14):
//   Initialize S, A;  z ← 0
//   Repeat (for each step of episode):
//     Take action A, observe R, S'
//     Choose A' from S' using the policy derived from Q (ε-greedy)
//     A* ← argmax_b Q(S',b)   (if A' ties for the max, then A* ← A')
//     δ ← R + γQ(S',A*) − Q(S,A)
//     z(S,A) ← z(S,A) + 1   (or ← 1 for replacing traces)
//     For all s, a:  Q(s,a) ← Q(s,a) + αδz(s,a)
//                    If A' = A*, then z(s,a) ← γλz(s,a), else z(s,a) ← 0
//     S ← S';  A ← A'
//   until S is terminal

void WatkinsQLambda::begin(StateIndex) {
  z_.clear();
}

int WatkinsQLambda::choose(Rng& rng) {
  return episode_steps() == 0 ? behave(state(), 0, rng) : next_action_;
}

void WatkinsQLambda::learn(const Transition& r, Rng& rng) {
  const std::int64_t t = episode_steps();
  const std::int64_t k = slot(r.state, r.action);
  const double before = q_[k];
  double target = r.reward;
  next_action_ = -1;
  bool greedy_next = false;
  if (!r.terminated) {
    next_action_ = behave(r.next, t + 1, rng);
    const double best = max_value(q(r.next));
    greedy_next = q_[slot(r.next, next_action_)] == best;  // A' ties for the max: A* = A'
    target += gamma_ * best;
  }
  const double delta = target - before;
  if (config_.trace == TraceKind::accumulating)
    z_.add(k, 1.0);
  else
    z_.set(k, 1.0);
  const double alpha = step_size(k);
  apply_trace(q_, z_, config_.alpha, alpha_, delta);
  report(t, r.state, r.action, target, alpha, before);
  if (r.terminated || r.truncated) return;
  if (greedy_next)
    z_.decay(gamma_ * config_.lambda);
  else
    z_.clear();
}

}  // namespace mdp
