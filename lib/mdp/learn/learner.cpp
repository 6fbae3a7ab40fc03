#include "mdp/learn/learner.hpp"

#include <cmath>
#include <stdexcept>

#include "mdp/learn/dyna_q.hpp"
#include "mdp/learn/eligibility_control.hpp"
#include "mdp/learn/monte_carlo_control.hpp"
#include "mdp/learn/monte_carlo_prediction.hpp"
#include "mdp/learn/n_step_sarsa.hpp"
#include "mdp/learn/offline_lambda_return.hpp"
#include "mdp/learn/td_control.hpp"
#include "mdp/learn/td_lambda.hpp"
#include "mdp/learn/td_prediction.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

namespace {

AlgorithmInfo entry(std::string name, std::string title, std::string section, LearnerKind kind,
                    std::string uses) {
  AlgorithmInfo i;
  i.name = std::move(name);
  i.title = std::move(title);
  i.section = std::move(section);
  i.kind = kind;
  // One letter per parameter read: E episodic only, a α, x exploration, l λ, n n, p planning,
  // t trace kind, s exploring starts.
  for (char c : uses) {
    switch (c) {
      case 'E':
        i.episodic_only = true;
        break;
      case 'a':
        i.uses_alpha = true;
        break;
      case 'x':
        i.uses_exploration = true;
        break;
      case 'l':
        i.uses_lambda = true;
        break;
      case 'n':
        i.uses_n = true;
        break;
      case 'p':
        i.uses_planning = true;
        break;
      case 't':
        i.uses_trace = true;
        break;
      case 's':
        i.needs_exploring_starts = true;
        break;
      default:
        break;
    }
  }
  return i;
}

}  // namespace

const std::vector<AlgorithmInfo>& algorithms() {
  using K = LearnerKind;
  static const std::vector<AlgorithmInfo> all{
      entry("mc-first-visit", "First-visit Monte Carlo prediction", "§5.1", K::prediction, "E"),
      entry("mc-every-visit", "Every-visit Monte Carlo prediction", "§5.1", K::prediction, "E"),
      entry("mc-constant-alpha", "Constant-α Monte Carlo (every-visit, eq. 6.1)", "§6.1",
            K::prediction, "Ea"),
      entry("td0", "Tabular TD(0)", "§6.1", K::prediction, "a"),
      entry("td-n", "n-step TD prediction", "§7.1", K::prediction, "an"),
      entry("offline-lambda-return", "Offline λ-return algorithm (eq. 12.4)", "§12.1",
            K::prediction, "Eal"),
      entry("td-lambda", "TD(λ) with eligibility traces", "§12.2", K::prediction, "alt"),
      entry("true-online-td-lambda", "True online TD(λ) (dutch traces)", "§12.5", K::prediction,
            "al"),
      entry("mc-es", "Monte Carlo with exploring starts", "§5.3", K::control, "Es"),
      entry("mc-on-policy", "On-policy first-visit Monte Carlo control (ε-soft)", "§5.4",
            K::control, "Ex"),
      entry("mc-off-policy", "Off-policy Monte Carlo control (weighted importance sampling)",
            "§5.7", K::control, "Ex"),
      entry("sarsa", "Sarsa (on-policy TD control)", "§6.4", K::control, "ax"),
      entry("expected-sarsa", "Expected Sarsa", "§6.6", K::control, "ax"),
      entry("q-learning", "Q-learning (off-policy TD control)", "§6.5", K::control, "ax"),
      entry("double-q", "Double Q-learning", "§6.7", K::control, "ax"),
      entry("sarsa-n", "n-step Sarsa", "§7.2", K::control, "axn"),
      entry("sarsa-lambda", "Sarsa(λ)", "§12.7", K::control, "axlt"),
      entry("q-lambda", "Watkins's Q(λ)", "§12.10", K::control, "axlt"),
      entry("dyna-q", "Tabular Dyna-Q (planning with a learned model)", "§8.2", K::control, "axp"),
  };
  return all;
}

const AlgorithmInfo& algorithm_info(std::string_view name) {
  for (const auto& a : algorithms())
    if (a.name == name) return a;
  std::string known;
  for (const auto& a : algorithms()) known += (known.empty() ? "" : ", ") + a.name;
  throw InvalidArgument("unknown algorithm '" + std::string(name) + "' (known: " + known + ")");
}

Learner::Learner(const Environment& env, LearnerConfig config, const AlgorithmInfo& info)
    : config_(std::move(config)),
      layout_(env),
      gamma_(config_.gamma ? *config_.gamma : env.discount()),
      info_(&info) {
  if (!(gamma_ > 0.0 && gamma_ <= 1.0))
    throw InvalidArgument("the discount γ must be in (0, 1], got " + std::to_string(gamma_));
  if (!(config_.lambda >= 0.0 && config_.lambda <= 1.0))
    throw InvalidArgument("λ must be in [0, 1], got " + std::to_string(config_.lambda));
  if (config_.n < 1)
    throw InvalidArgument("n must be at least 1, got " + std::to_string(config_.n));
  if (config_.planning_steps < 0)
    throw InvalidArgument("the number of planning steps must be non-negative, got " +
                          std::to_string(config_.planning_steps));
  if (!std::isfinite(config_.initial_value.value))
    throw InvalidArgument("the initial value must be finite");
  if (!(config_.trace_cutoff >= 0.0))
    throw InvalidArgument("the trace cutoff must be non-negative");
  if (info.needs_exploring_starts && !env.supports_reset_to())
    throw InvalidArgument(info.name + " needs exploring starts, which the environment '" +
                          env.name() + "' cannot provide (it has no reset_to)");
}

void Learner::start_episode(StateIndex s0) {
  if (phase_ != Phase::idle)
    throw std::logic_error(info_->name + ": start_episode while an episode is under way");
  if (s0 < 0 || s0 >= layout_.num_states() || layout_.size(s0) == 0)
    throw InvalidArgument(info_->name + ": an episode must start in a non-terminal state, got " +
                          std::to_string(s0));
  t_ = 0;
  state_ = s0;
  action_ = -1;
  terminated_ = false;
  phase_ = Phase::choosing;
  begin(s0);
}

int Learner::act(Rng& rng) {
  if (phase_ != Phase::choosing)
    throw std::logic_error(info_->name + (phase_ == Phase::acted
                                              ? ": act twice without observe"
                                              : ": act outside a running episode"));
  action_ = choose(rng);
  phase_ = Phase::acted;
  return action_;
}

void Learner::observe(const Transition& t, Rng& rng) {
  if (phase_ != Phase::acted) throw std::logic_error(info_->name + ": observe without act");
  if (t.state != state_ || t.action != action_)
    throw InvalidArgument(info_->name + ": the transition observed is not from the state and " +
                          "action of the current step");
  learn(t, rng);
  ++t_;
  terminated_ = t.terminated;
  if (t.terminated || t.truncated) {
    phase_ = Phase::over;
  } else {
    state_ = t.next;
    phase_ = Phase::choosing;
  }
}

void Learner::end_episode() {
  if (phase_ == Phase::idle) throw std::logic_error(info_->name + ": end_episode without start");
  if (t_ > 0) finish(terminated_);
  ++episodes_;
  steps_ += t_;
  phase_ = Phase::idle;
}

EpisodeStats run_episode(Learner& learner, Environment& env, Rng& rng, std::int64_t max_steps) {
  EpisodeStats stats;
  const std::optional<StateIndex> start = learner.exploring_start(rng);
  StateIndex s = start ? env.reset_to(*start, rng) : env.reset(rng);
  learner.start_episode(s);
  for (;;) {
    const int a = learner.act(rng);
    const StepResult r = env.step(a, rng);
    stats.total_reward += r.reward;
    ++stats.length;
    const bool cut = !r.terminated && (r.truncated || (max_steps > 0 && stats.length >= max_steps));
    learner.observe({s, a, r.reward, r.next, r.terminated, cut}, rng);
    if (r.terminated || cut) {
      stats.terminated = r.terminated;
      stats.truncated = cut;
      break;
    }
    s = r.next;
  }
  learner.end_episode();
  return stats;
}

std::vector<int> Learner::greedy_actions() const {
  const std::vector<double> q = action_values();
  if (q.empty()) return {};
  std::vector<int> g(static_cast<std::size_t>(layout_.num_states()), -1);
  for (StateIndex s = 0; s < layout_.num_states(); ++s)
    if (layout_.size(s) > 0)
      g[s] = first_greedy_action(std::span<const double>(
          q.data() + layout_.begin(s), static_cast<std::size_t>(layout_.size(s))));
  return g;
}

std::unique_ptr<Learner> make_learner(const LearnerConfig& c, const Environment& env) {
  const AlgorithmInfo& info = algorithm_info(c.algorithm);
  const std::string& a = info.name;
  if (a == "mc-first-visit")
    return std::make_unique<MonteCarloPrediction>(env, c, MonteCarloPrediction::Mode::first_visit);
  if (a == "mc-every-visit")
    return std::make_unique<MonteCarloPrediction>(env, c, MonteCarloPrediction::Mode::every_visit);
  if (a == "mc-constant-alpha")
    return std::make_unique<MonteCarloPrediction>(env, c,
                                                  MonteCarloPrediction::Mode::constant_alpha);
  if (a == "td0") return std::make_unique<TdZero>(env, c);
  if (a == "td-n") return std::make_unique<NStepTd>(env, c);
  if (a == "offline-lambda-return") return std::make_unique<OfflineLambdaReturn>(env, c);
  if (a == "td-lambda") return std::make_unique<TdLambda>(env, c);
  if (a == "true-online-td-lambda") return std::make_unique<TrueOnlineTdLambda>(env, c);
  if (a == "mc-es") return std::make_unique<MonteCarloExploringStarts>(env, c);
  if (a == "mc-on-policy") return std::make_unique<OnPolicyMonteCarloControl>(env, c);
  if (a == "mc-off-policy") return std::make_unique<OffPolicyMonteCarloControl>(env, c);
  if (a == "sarsa") return std::make_unique<Sarsa>(env, c);
  if (a == "expected-sarsa") return std::make_unique<ExpectedSarsa>(env, c);
  if (a == "q-learning") return std::make_unique<QLearning>(env, c);
  if (a == "double-q") return std::make_unique<DoubleQLearning>(env, c);
  if (a == "sarsa-n") return std::make_unique<NStepSarsa>(env, c);
  if (a == "sarsa-lambda") return std::make_unique<SarsaLambda>(env, c);
  if (a == "q-lambda") return std::make_unique<WatkinsQLambda>(env, c);
  if (a == "dyna-q") return std::make_unique<DynaQ>(env, c);
  throw InvalidArgument("algorithm '" + a + "' has no implementation");  // unreachable
}

}  // namespace mdp
