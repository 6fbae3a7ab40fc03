#include "mdp/learn/linear_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/learn/exploration.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

// ---------------------------------------------------------------------------------------------
// Shared machinery

LinearControlLearner::LinearControlLearner(std::string name, const VectorEnvironment& env,
                                           const ParameterSet& p)
    : name_(std::move(name)),
      phi_(make_features(p.text("features"), env)),
      d_(phi_->size()),
      na_(env.num_actions()),
      gamma_(env.discount()),
      alpha_(p.real("alpha")),
      q0_(p.real("initial-value")),
      epsilon_(Schedule::parse(p.text("epsilon"))) {
  if (na_ < 1) throw InvalidArgument(name_ + ": the task has no actions");
  if (epsilon_.max_value() > 1.0 && epsilon_.kind() != Schedule::Kind::glie)
    throw InvalidArgument(name_ + ": epsilon must stay in [0, 1]");
  if (static_cast<double>(d_) * na_ > 2e8)
    throw InvalidArgument(name_ + ": " + std::to_string(d_) + " features x " + std::to_string(na_) +
                          " actions is too many weights");
  w_.assign(static_cast<std::size_t>(d_) * na_, 0.0);
  q_.resize(static_cast<std::size_t>(na_));
}

double LinearControlLearner::q(const SparseFeatures& x, int a) const noexcept {
  return q0_ + x.dot(std::span<const double>(w_).subspan(static_cast<std::size_t>(a) * d_));
}

std::span<const double> LinearControlLearner::all_q(const SparseFeatures& x) const {
  for (int a = 0; a < na_; ++a) q_[a] = q(x, a);
  return q_;
}

void LinearControlLearner::action_values(std::span<const double> s, std::span<double> out) const {
  SparseFeatures x;
  featurise(s, x);
  for (int a = 0; a < na_; ++a) out[a] = q(x, a);
}

int LinearControlLearner::behave(const SparseFeatures& x, Rng& rng) const {
  // The tabular learners' ε-greedy (Exploration::select_epsilon_greedy: one uniform for the
  // coin, one for the action), so one-hot features reproduce their draws exactly.
  return Exploration::select_epsilon_greedy(all_q(x), epsilon_(episodes_), rng);
}

void LinearControlLearner::step(const SparseFeatures& x, int a, double delta) noexcept {
  double* w = w_.data() + static_cast<std::size_t>(a) * d_;
  for (std::size_t k = 0; k < x.index.size(); ++k)
    w[x.index[k]] += alpha_ * phi_->step_scale(x.index[k]) * delta * x.value[k];
  ++updates_;
}

// ---------------------------------------------------------------------------------------------
// Sarsa

LinearSarsa::LinearSarsa(const VectorEnvironment& env, const ParameterSet& p)
    : LinearControlLearner("sarsa-linear", env, p) {}

void LinearSarsa::start_episode(std::span<const double> s0) {
  featurise(s0, x_);
  pending_ = -1;
}

int LinearSarsa::act(Rng& rng) {
  // S&B §10.1, "Episodic Semi-gradient Sarsa for Estimating q̂ ≈ q*":
  //   S, A ← initial state and action of episode (e.g., ε-greedy)
  //   Loop for each step of episode:
  //     Take action A, observe R, S'
  //     If S' is terminal: w ← w + α[R − q̂(S,A,w)]∇q̂(S,A,w); go to next episode
  //     Choose A' as a function of q̂(S',·,w) (e.g., ε-greedy)
  //     w ← w + α[R + γq̂(S',A',w) − q̂(S,A,w)]∇q̂(S,A,w)
  //     S ← S'; A ← A'
  if (pending_ < 0) pending_ = behave(x_, rng);
  return pending_;
}

void LinearSarsa::observe(const VectorTransition& t, Rng& rng) {
  double target = t.reward;
  int next_action = -1;
  if (!t.terminated) {
    // A' is chosen even when the episode is cut here: it is the bootstrap of the cut tail.
    featurise(t.next, next_);
    next_action = behave(next_, rng);
    target += gamma_ * q(next_, next_action);
  }
  step(x_, t.action, target - q(x_, t.action));
  if (!t.terminated) std::swap(x_, next_);
  pending_ = next_action;
}

// ---------------------------------------------------------------------------------------------
// Q-learning

LinearQLearning::LinearQLearning(const VectorEnvironment& env, const ParameterSet& p)
    : LinearControlLearner("q-learning-linear", env, p) {}

void LinearQLearning::start_episode(std::span<const double> s0) {
  featurise(s0, x_);
}

int LinearQLearning::act(Rng& rng) {
  return behave(x_, rng);
}

void LinearQLearning::observe(const VectorTransition& t, Rng& /*rng*/) {
  double target = t.reward;
  if (!t.terminated) {
    featurise(t.next, next_);
    const std::span<const double> qn = all_q(next_);
    target += gamma_ * *std::max_element(qn.begin(), qn.end());
  }
  step(x_, t.action, target - q(x_, t.action));
  if (!t.terminated) std::swap(x_, next_);
}

// ---------------------------------------------------------------------------------------------
// n-step Sarsa

LinearNStepSarsa::LinearNStepSarsa(const VectorEnvironment& env, const ParameterSet& p)
    : LinearControlLearner("sarsa-n-linear", env, p), n_(static_cast<int>(p.integer("n"))) {
  x_.resize(static_cast<std::size_t>(n_) + 1);
  a_.assign(static_cast<std::size_t>(n_) + 1, 0);
  r_.assign(static_cast<std::size_t>(n_) + 1, 0.0);
}

void LinearNStepSarsa::start_episode(std::span<const double> s0) {
  t_ = 0;
  end_ = std::numeric_limits<std::int64_t>::max();
  bootstrap_at_end_ = false;
  ended_ = false;
  featurise(s0, x_[0]);
  a_[0] = -1;
}

int LinearNStepSarsa::act(Rng& rng) {
  // S&B §10.2, "Episodic semi-gradient n-step Sarsa": A_0 ε-greedy; every later A_{t+1} is
  // chosen when S_{t+1} is observed.
  const std::size_t m = static_cast<std::size_t>(n_) + 1;
  int& a = a_[static_cast<std::size_t>(t_) % m];
  if (t_ == 0) a = behave(x_[0], rng);
  return a;
}

void LinearNStepSarsa::observe(const VectorTransition& t, Rng& rng) {
  const std::size_t m = static_cast<std::size_t>(n_) + 1;
  const auto next = static_cast<std::size_t>(t_ + 1) % m;
  r_[next] = t.reward;
  if (t.terminated) {
    end_ = t_ + 1;
    x_[next].clear();
  } else {
    featurise(t.next, x_[next]);
    a_[next] = behave(x_[next], rng);
    if (t.truncated) {
      end_ = t_ + 1;
      bootstrap_at_end_ = true;
    }
  }
  update_at(t_ - n_ + 1);
  ++t_;
}

void LinearNStepSarsa::end_episode() {
  if (end_ == std::numeric_limits<std::int64_t>::max()) {  // ended by the caller: cut here
    end_ = t_;
    bootstrap_at_end_ = true;
  }
  for (std::int64_t tau = std::max<std::int64_t>(0, end_ - n_ + 1); tau < end_; ++tau)
    update_at(tau);
  LinearControlLearner::end_episode();
}

void LinearNStepSarsa::update_at(std::int64_t tau) {
  //   If τ ≥ 0:
  //     G ← Σ_{i=τ+1}^{min(τ+n, T)} γ^{i−τ−1} R_i
  //     If τ + n < T: G ← G + γⁿ q̂(S_{τ+n}, A_{τ+n}, w)
  //     w ← w + α[G − q̂(S_τ, A_τ, w)]∇q̂(S_τ, A_τ, w)
  if (tau < 0) return;
  const auto m = static_cast<std::int64_t>(n_) + 1;
  auto at = [m](std::int64_t t) { return static_cast<std::size_t>(t % m); };
  const std::int64_t last = std::min<std::int64_t>(tau + n_, end_);
  double g = 0.0, discount = 1.0;
  for (std::int64_t i = tau + 1; i <= last; ++i) g += discount * r_[at(i)], discount *= gamma_;
  if (tau + n_ < end_)
    g += discount * q(x_[at(tau + n_)], a_[at(tau + n_)]);
  else if (bootstrap_at_end_)
    g += discount * q(x_[at(end_)], a_[at(end_)]);
  step(x_[at(tau)], a_[at(tau)], g - q(x_[at(tau)], a_[at(tau)]));
}

// ---------------------------------------------------------------------------------------------
// Sarsa(λ)

LinearSarsaLambda::LinearSarsaLambda(const VectorEnvironment& env, const ParameterSet& p)
    : LinearControlLearner("sarsa-lambda-linear", env, p),
      lambda_(p.real("lambda")),
      replacing_(p.text("trace") == "replacing") {
  z_.assign(w_.size(), 0.0);
  is_live_.assign(w_.size(), 0);
}

void LinearSarsaLambda::start_episode(std::span<const double> s0) {
  for (int i : live_) z_[i] = 0.0, is_live_[i] = 0;
  live_.clear();
  featurise(s0, x_);
  pending_ = -1;
}

int LinearSarsaLambda::act(Rng& rng) {
  if (pending_ < 0) pending_ = behave(x_, rng);
  return pending_;
}

void LinearSarsaLambda::observe(const VectorTransition& t, Rng& rng) {
  // S&B §12.7, "Sarsa(λ) with binary features and linear function approximation":
  //   δ ← R − Σ_{i∈F(S,A)} wᵢ;  for i in F(S,A): zᵢ ← zᵢ + 1 (accumulating) or zᵢ ← 1
  //   If S' is terminal: w ← w + αδz; go to next episode
  //   Choose A' ~ π(·|S') or ε-greedy according to q̂(S',·,w)
  //   δ ← δ + γ Σ_{i∈F(S',A')} wᵢ;  w ← w + αδz;  z ← γλz;  S ← S'; A ← A'
  // (For non-binary features the accumulating trace adds x itself.)
  double delta = t.reward - q(x_, t.action);
  const std::size_t block = static_cast<std::size_t>(t.action) * d_;
  for (std::size_t k = 0; k < x_.index.size(); ++k) {
    const std::size_t i = block + x_.index[k];
    if (!is_live_[i]) is_live_[i] = 1, live_.push_back(static_cast<int>(i));
    z_[i] = replacing_ ? x_.value[k] : z_[i] + x_.value[k];
  }
  int next_action = -1;
  if (!t.terminated) {
    featurise(t.next, next_);
    next_action = behave(next_, rng);
    delta += gamma_ * q(next_, next_action);
  }
  const double decay = gamma_ * lambda_;
  std::size_t keep = 0;
  for (int i : live_) {
    w_[i] += alpha_ * phi_->step_scale(static_cast<int>(i % d_)) * delta * z_[i];
    z_[i] *= decay;
    // A trace below 1e-12 moves a weight by less than α·δ·1e-12: dropped, so that a step
    // costs the live traces, not every weight.
    if (std::abs(z_[i]) < 1e-12) {
      z_[i] = 0.0;
      is_live_[i] = 0;
    } else {
      live_[keep++] = i;
    }
  }
  live_.resize(keep);
  ++updates_;
  if (!t.terminated) std::swap(x_, next_);
  pending_ = next_action;
}

// ---------------------------------------------------------------------------------------------
// True online Sarsa(λ)

TrueOnlineSarsa::TrueOnlineSarsa(const VectorEnvironment& env, const ParameterSet& p)
    : LinearControlLearner("true-online-sarsa", env, p), lambda_(p.real("lambda")) {
  z_.assign(w_.size(), 0.0);
}

void TrueOnlineSarsa::start_episode(std::span<const double> s0) {
  std::fill(z_.begin(), z_.end(), 0.0);
  q_old_ = 0.0;
  featurise(s0, x_);
  pending_ = -1;
}

int TrueOnlineSarsa::act(Rng& rng) {
  if (pending_ < 0) pending_ = behave(x_, rng);
  return pending_;
}

void TrueOnlineSarsa::observe(const VectorTransition& t, Rng& rng) {
  // S&B §12.8, "True online Sarsa(λ) for estimating wᵀx ≈ q_π or q*":
  //   x ← x(S,A); z ← 0; Q_old ← 0
  //   Loop: take A, observe R, S'; choose A' ~ π(·|S'); x' ← x(S',A') (0 if S' terminal)
  //     Q ← wᵀx; Q' ← wᵀx'; δ ← R + γQ' − Q
  //     z ← γλz + (1 − αγλ zᵀx)x
  //     w ← w + α(δ + Q − Q_old)z − α(Q − Q_old)x
  //     Q_old ← Q'; x ← x'; A ← A'
  const double alpha = alpha_ * phi_->step_scale(0);
  const std::size_t block = static_cast<std::size_t>(t.action) * d_;
  const double Q = q(x_, t.action);
  double Qn = 0.0;
  int next_action = -1;
  if (!t.terminated) {
    featurise(t.next, next_);
    next_action = behave(next_, rng);
    Qn = q(next_, next_action);
  }
  const double delta = t.reward + gamma_ * Qn - Q;
  const double decay = gamma_ * lambda_;
  double zx = 0.0;
  for (std::size_t k = 0; k < x_.index.size(); ++k) zx += z_[block + x_.index[k]] * x_.value[k];
  for (double& z : z_) z *= decay;
  const double c = 1.0 - alpha * decay * zx;
  for (std::size_t k = 0; k < x_.index.size(); ++k) z_[block + x_.index[k]] += c * x_.value[k];
  const double a1 = alpha * (delta + Q - q_old_), a2 = alpha * (Q - q_old_);
  for (std::size_t i = 0; i < w_.size(); ++i) w_[i] += a1 * z_[i];
  for (std::size_t k = 0; k < x_.index.size(); ++k) w_[block + x_.index[k]] -= a2 * x_.value[k];
  ++updates_;
  q_old_ = Qn;
  if (!t.terminated) std::swap(x_, next_);
  pending_ = next_action;
}

// ---------------------------------------------------------------------------------------------
// Catalogue

namespace {

std::vector<ParameterSpec> linear_common(const char* default_features) {
  return {
      ParameterSpec("features", default_features,
                    "features of the observation: tiles:tilings=T,tiles=N[,size=S] | "
                    "fourier:order=K | poly:degree=K | onehot:bins=B"),
      real_parameter("alpha", "0.5",
                     "step size alpha (component i uses alpha*beta_i: beta = 1/tilings for tile "
                     "coding, 1/|c| for Fourier, 1 otherwise)",
                     0.0, 1e6),
      ParameterSpec("epsilon", "0.1",
                    "epsilon of epsilon-greedy: a constant, glie:b=B[,floor=F] or "
                    "linear:from=X,to=Y,over=K (counting episodes)"),
      real_parameter("initial-value", "0",
                     "constant offset q0 of every estimate (0 is optimistic for -1 rewards)", -1e12,
                     1e12),
  };
}

template <class L>
VectorAlgorithmInfo linear_entry(std::string name, std::string title, std::string source,
                                 std::vector<ParameterSpec> extra) {
  std::vector<ParameterSpec> ps = linear_common("tiles:tilings=8,tiles=8");
  for (auto& e : extra) ps.push_back(std::move(e));
  VectorAlgorithmInfo info;
  info.name = std::move(name);
  info.title = std::move(title);
  info.source = std::move(source);
  info.parameters = std::move(ps);
  info.make = [](const VectorEnvironment& env, const ParameterSet& p, Rng&) {
    return std::unique_ptr<VectorLearner>(std::make_unique<L>(env, p));
  };
  return info;
}

}  // namespace

const std::vector<VectorAlgorithmInfo>& linear_control_algorithms() {
  static const std::vector<VectorAlgorithmInfo> list{
      linear_entry<LinearSarsa>("sarsa-linear", "Episodic semi-gradient Sarsa", "S&B §10.1", {}),
      linear_entry<LinearNStepSarsa>(
          "sarsa-n-linear", "Episodic semi-gradient n-step Sarsa", "S&B §10.2",
          {integer_parameter("n", "4", "steps of the n-step return", 1)}),
      linear_entry<LinearSarsaLambda>(
          "sarsa-lambda-linear", "Sarsa(lambda) with linear features", "S&B §12.7",
          {real_parameter("lambda", "0.9", "trace decay lambda", 0.0, 1.0),
           choice_parameter("trace", "accumulating", "eligibility traces",
                            {"accumulating", "replacing"})}),
      linear_entry<TrueOnlineSarsa>(
          "true-online-sarsa", "True online Sarsa(lambda)", "S&B §12.8; van Seijen et al. 2016",
          {real_parameter("lambda", "0.9", "trace decay lambda", 0.0, 1.0)}),
      linear_entry<LinearQLearning>("q-learning-linear", "Q-learning with linear features",
                                    "S&B §6.5 and §10.1", {}),
  };
  return list;
}

}  // namespace mdp
