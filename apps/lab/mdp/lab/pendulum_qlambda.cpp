#include "mdp/lab/pendulum_qlambda.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/learn/learner.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/pendulum_environment.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::lab {

using namespace mdp::problems;

namespace {

// Stream layout of the Q(λ) run under its seed: training draws from one stream; the quick
// checks fly from their own block (the same starts and noise at every check, so successive
// scores differ only by the policy); the final flights use the block the model-based
// approach flies on, so both are scored on identical starts and noise (common random numbers).
constexpr std::uint64_t kTrainingStream = 4'000'000'000;
constexpr std::uint64_t kCheckStreams = 5'000'000'000;

CellPolicy greedy_policy(const Learner& learner, const PendulumTask& task) {
  CellPolicy p = learner.greedy_actions();
  if (task.fail_state() >= 0) p[task.fail_state()] = -1;
  return p;
}

}  // namespace

QLambdaResult train_q_lambda(const PendulumTask& task, const QLambdaOptions& o,
                             const WorkObserver& observer) {
  if (o.max_episodes < 1 || o.check_every < 1 || o.check_flights < 0 || o.final_flights < 1)
    throw InvalidArgument("Q(lambda): episodes, check interval and flights must be positive");
  const bool balance = task.kind == PendulumTaskKind::balance;
  Stopwatch clock;
  PendulumEnvironment env(task);
  LearnerConfig c;
  c.algorithm = "q-lambda";
  c.alpha = StepSize::constant(o.alpha);
  c.exploration = Exploration::epsilon_greedy(Schedule::constant(o.epsilon));
  c.lambda = o.lambda;
  c.trace = TraceKind::replacing;
  c.gamma = o.gamma > 0.0 ? o.gamma : task.gamma;
  c.initial_value = o.initial_value;
  const auto learner = make_learner(c, env);

  FlightOptions check;
  check.flights = o.check_flights > 0 ? o.check_flights : (balance ? 100 : 20);
  check.steps = o.check_steps > 0 ? o.check_steps : (balance ? 100 : task.episode_steps);
  check.seed = o.seed;
  check.stream_offset = kCheckStreams;
  FlightOptions final_flights;
  final_flights.flights = o.final_flights;
  final_flights.steps = o.final_steps > 0 ? o.final_steps : task.episode_steps;
  final_flights.seed = o.seed;
  final_flights.stream_offset = kFlightStreams;

  QLambdaResult res;
  Rng rng(o.seed, kTrainingStream + o.learner);
  for (std::int64_t e = 1; e <= o.max_episodes; ++e) {
    const EpisodeStats st = run_episode(*learner, env, rng);
    res.episodes = e;
    res.transitions += st.length;
    if (observer && !observer(e, o.max_episodes)) {
      res.partial = true;
      break;
    }
    if (e % o.check_every != 0) continue;
    const CellPolicy policy = greedy_policy(*learner, task);
    const FlightResult q = fly_policy(task, policy, check);
    res.evaluation_transitions += q.transitions;
    QLambdaCheckpoint cp{
        e, res.transitions,
        balance ? q.success_rate : static_cast<double>(q.reached_upright) / q.flights,
        balance ? 0.0 : q.median_time_to_upright, q.mean_reward_per_step};
    res.curve.push_back(cp);
    if (balance) {
      // The quick check passed: confirm with the full flights before calling it reached.
      if (q.success_rate >= o.target_success) {
        const FlightResult full = fly_policy(task, policy, final_flights);
        res.evaluation_transitions += full.transitions;
        if (full.success_rate >= o.target_success) {
          res.reached = true;
          res.episodes_to_target = e;
          res.transitions_to_target = res.transitions;
          res.flight = full;
          break;
        }
      }
    } else {
      if (q.reached_upright == q.flights) {
        if (res.episodes_to_upright < 0) {
          res.episodes_to_upright = e;
          res.transitions_to_upright = res.transitions;
        }
        if (o.target_median_time >= 0.0 && q.median_time_to_upright <= o.target_median_time) {
          res.reached = true;
          res.episodes_to_target = e;
          res.transitions_to_target = res.transitions;
          break;
        }
      }
    }
  }
  if (res.flight.flights == 0 && !res.partial) {
    res.flight = fly_policy(task, greedy_policy(*learner, task), final_flights);
    res.evaluation_transitions += res.flight.transitions;
  }
  res.seconds = clock.seconds();
  return res;
}

QLambdaSummary summarize(const std::vector<QLambdaResult>& runs) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  auto median = [](std::vector<double> v) {
    if (v.empty()) return nan;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  QLambdaSummary s;
  s.learners = static_cast<int>(runs.size());
  std::vector<double> episodes, transitions, to_target, tr_target, to_up, tr_up, success, time,
      theta, reward;
  for (const auto& r : runs) {
    episodes.push_back(static_cast<double>(r.episodes));
    transitions.push_back(static_cast<double>(r.transitions));
    s.evaluation_transitions += r.evaluation_transitions;
    s.partial = s.partial || r.partial;
    if (r.reached) {
      ++s.reached;
      to_target.push_back(static_cast<double>(r.episodes_to_target));
      tr_target.push_back(static_cast<double>(r.transitions_to_target));
      s.min_episodes_to_target = s.min_episodes_to_target < 0
                                     ? r.episodes_to_target
                                     : std::min(s.min_episodes_to_target, r.episodes_to_target);
      s.max_episodes_to_target = std::max(s.max_episodes_to_target, r.episodes_to_target);
    }
    if (r.episodes_to_upright >= 0) {
      ++s.reached_upright;
      to_up.push_back(static_cast<double>(r.episodes_to_upright));
      tr_up.push_back(static_cast<double>(r.transitions_to_upright));
    }
    if (r.flight.flights > 0) {
      success.push_back(r.flight.success_rate);
      time.push_back(r.flight.median_time_to_upright);
      theta.push_back(r.flight.mean_abs_theta_last_10s);
      reward.push_back(r.flight.mean_reward_per_step);
    }
  }
  s.episodes = median(episodes);
  s.transitions = median(transitions);
  s.episodes_to_target = median(to_target);
  s.transitions_to_target = median(tr_target);
  s.episodes_to_upright = median(to_up);
  s.transitions_to_upright = median(tr_up);
  s.success_rate = median(success);
  s.median_time_to_upright = median(time);
  s.mean_abs_theta_last_10s = median(theta);
  s.mean_reward_per_step = median(reward);
  return s;
}

}  // namespace mdp::lab
