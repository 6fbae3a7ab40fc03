#include "mdp/learn/td_lambda.hpp"

#include "mdp/learn/learner_parameters.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

const AlgorithmInfo& TdLambda::algorithm() {
  static const AlgorithmInfo info{
      .name = "td-lambda",
      .title = "TD(λ) with eligibility traces",
      .section = "§12.2",
      .kind = LearnerKind::prediction,
      .parameters = {learner_parameter::alpha(), learner_parameter::lambda(),
                     learner_parameter::trace(), learner_parameter::initial_value()},
      .make = make_learner_of<TdLambda>,
  };
  return info;
}

const AlgorithmInfo& TrueOnlineTdLambda::algorithm() {
  static const AlgorithmInfo info{
      .name = "true-online-td-lambda",
      .title = "True online TD(λ) (dutch traces)",
      .section = "§12.5",
      .kind = LearnerKind::prediction,
      .parameters = {learner_parameter::alpha(), learner_parameter::lambda(),
                     learner_parameter::initial_value()},
      .make = make_learner_of<TrueOnlineTdLambda>,
  };
  return info;
}

TdLambda::TdLambda(const Environment& env, const LearnerConfig& config)
    : PredictionLearner(env, config, algorithm()),
      z_(static_cast<std::size_t>(env.num_states()), config.trace_cutoff) {}

// S&B §12.2, "Semi-gradient TD(λ) for estimating v̂ ≈ v_π" (tabular: x(s) one-hot):
//   Initialize S;  z ← 0
//   Loop for each step of episode:
//     Choose A ~ π(·|S); take action A, observe R, S'
//     z ← γλz + ∇v̂(S,w)
//     δ ← R + γv̂(S',w) − v̂(S,w)
//     w ← w + αδz
//     S ← S'
//   until S' is terminal

void TdLambda::begin(StateIndex) {
  z_.clear();
}

int TdLambda::choose(Rng& rng) {
  return sample_policy(state(), rng);
}

void TdLambda::learn(const Transition& r, Rng&) {
  const StateIndex s = r.state;
  z_.decay(gamma_ * config_.lambda);
  if (config_.trace == TraceKind::accumulating)
    z_.add(s, 1.0);
  else
    z_.set(s, 1.0);
  const double alpha = step_size(s);  // counts the visit; each entry keeps its own α
  const double before = v_[s];
  const double target = r.reward + gamma_ * bootstrap(r.next, r.terminated);
  const double delta = target - before;
  if (!config_.alpha.needs_counts()) {
    const double ad = alpha * delta;
    z_.for_each([&](std::int64_t i, double zi) { v_[i] += ad * zi; });
  } else {
    z_.for_each([&](std::int64_t i, double zi) { v_[i] += alpha_[i] * delta * zi; });
  }
  if (observed())
    notify({episodes(), episode_steps(), s, -1, target, delta, alpha, before, v_[s], false});
}

TrueOnlineTdLambda::TrueOnlineTdLambda(const Environment& env, const LearnerConfig& config)
    : PredictionLearner(env, config, algorithm()),
      z_(static_cast<std::size_t>(env.num_states()), config.trace_cutoff) {
  if (config.alpha.kind() != StepSize::Kind::constant)
    throw InvalidArgument(
        "true-online-td-lambda needs a constant step size (its dutch trace is derived for a "
        "constant α), got " +
        config.alpha.describe("s"));
}

// S&B §12.5, "True online TD(λ) for estimating wᵀx ≈ v_π" (tabular: x = e_S):
//   Initialize state and obtain initial feature vector x;  z ← 0;  V_old ← 0
//   Loop for each step of episode:
//     Choose A ~ π; take action A, observe R, x' (feature vector of the next state)
//     V ← wᵀx;  V' ← wᵀx'
//     δ ← R + γV' − V
//     z ← γλz + (1 − αγλ zᵀx) x
//     w ← w + α(δ + V − V_old) z − α(V − V_old) x
//     V_old ← V';  x ← x'
//   until x' = 0 (signaling arrival at a terminal state)

void TrueOnlineTdLambda::begin(StateIndex) {
  z_.clear();
  v_old_ = 0.0;
}

int TrueOnlineTdLambda::choose(Rng& rng) {
  return sample_policy(state(), rng);
}

void TrueOnlineTdLambda::learn(const Transition& r, Rng&) {
  const StateIndex s = r.state;
  const double alpha = config_.alpha.parameter();
  const double decay = gamma_ * config_.lambda;
  const double v = v_[s];
  const double v_next = bootstrap(r.next, r.terminated);
  const double delta = r.reward + gamma_ * v_next - v;
  const double zx = z_[s];
  z_.decay(decay);
  z_.add(s, 1.0 - alpha * decay * zx);
  const double c = alpha * (delta + v - v_old_);
  z_.for_each([&](std::int64_t i, double zi) { v_[i] += c * zi; });
  v_[s] -= alpha * (v - v_old_);
  if (observed())
    notify({episodes(), episode_steps(), s, -1, r.reward + gamma_ * v_next, delta, alpha, v, v_[s],
            false});
  v_old_ = v_next;
  ++visits_[s];
}

}  // namespace mdp
