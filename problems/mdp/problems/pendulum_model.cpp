#include "mdp/problems/pendulum_model.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "mdp/model/error.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/sysid/cell_sampling.hpp"

namespace mdp::problems {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The median; for an even count the mean of the middle two (+∞ if either is +∞).
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

UnvisitedPolicy pendulum_unvisited_policy(const PendulumTask& task) {
  if (task.kind == PendulumTaskKind::balance)
    return UnvisitedPolicy::to_state(task.fail_state(),
                                     task.reward({std::numbers::pi, 0.0}, task.fail_state()));
  return UnvisitedPolicy::pessimistic();
}

CellSampler pendulum_cell_sampler(const PendulumTask& task) {
  CellSampler sampler;
  sampler.dimension = 2;
  sampler.sample_state = [&task](StateIndex cell, Rng& rng, std::span<double> x) {
    const PendulumState s = task.sample_in_cell(cell, rng);
    x[0] = s.theta;
    x[1] = s.omega;
  };
  sampler.step = [&task](std::span<const double> x, int action, Rng& rng) {
    const PendulumState next =
        task.simulator.step({x[0], x[1]}, task.forces[static_cast<std::size_t>(action)], rng);
    const StateIndex cell = task.model_cell_of(next);
    return SampledStep{task.reward(next, cell), cell};
  };
  return sampler;
}

PendulumModel learn_pendulum_model_uniform(const PendulumTask& task,
                                           const PendulumModelOptions& options) {
  task.validate();
  ModelLearner learner(task.model_space());
  const CellSampler sampler = pendulum_cell_sampler(task);
  CellSamplingOptions so;
  so.samples_per_pair = options.samples;
  so.seed = options.seed;
  so.stream_offset = options.stream_offset;
  so.observer = options.observer;
  const CellSamplingReport rep = sample_uniform_in_cells(learner, sampler, so);
  PendulumModel out{
      learner.build(pendulum_unvisited_policy(task)), rep.transitions,
      "uniform-in-cell, N = " + std::to_string(options.samples) + " per (cell, force)",
      rep.partial};
  return out;
}

PendulumModel learn_pendulum_model_trajectories(const PendulumTask& task,
                                                const PendulumModelOptions& options) {
  task.validate();
  if (options.episodes < 1) throw InvalidArgument("the trajectory design needs episodes");
  ModelLearner learner(task.model_space());
  const auto A = static_cast<std::uint64_t>(task.num_actions());
  bool partial = false;
  for (std::int64_t e = 0; e < options.episodes; ++e) {
    // One stream per episode: recording is sequential, but per-episode streams keep each
    // episode reproducible on its own.
    Rng rng(options.seed, options.stream_offset + static_cast<std::uint64_t>(e));
    PendulumState x = task.sample_start(rng);
    StateIndex s = task.cell_of(x);
    for (int t = 0; t < task.episode_steps; ++t) {
      const auto a = static_cast<int>(rng.below(A));
      x = task.simulator.step(x, task.forces[static_cast<std::size_t>(a)], rng);
      const StateIndex next = task.model_cell_of(x);
      learner.observe(s, a, task.reward(x, next), next);
      if (next == task.fail_state()) break;
      s = next;
    }
    if (options.observer && (e % 64 == 63 || e + 1 == options.episodes) &&
        !options.observer(e + 1, options.episodes)) {
      partial = e + 1 < options.episodes;
      break;
    }
  }
  const std::int64_t n = learner.transitions();
  return PendulumModel{learner.build(pendulum_unvisited_policy(task)), n,
                       std::to_string(options.episodes) + " random-force episodes (" +
                           std::to_string(n) + " transitions)",
                       partial};
}

CellPolicy cell_policy(const Mdp& model, const Policy& policy) {
  CellPolicy out(static_cast<std::size_t>(model.num_states()), -1);
  for (StateIndex s = 0; s < model.num_states(); ++s)
    if (policy[s] != kNoRow) out[s] = static_cast<int>(policy[s] - model.row_begin(s));
  return out;
}

FlightResult fly_policy(const PendulumTask& task, const CellPolicy& policy,
                        const FlightOptions& options) {
  task.validate();
  if (policy.size() != static_cast<std::size_t>(task.num_states()))
    throw InvalidArgument("the policy has " + std::to_string(policy.size()) + " entries for " +
                          std::to_string(task.num_states()) + " cells");
  for (StateIndex s = 0; s < task.num_states(); ++s)
    if (s != task.fail_state() && (policy[s] < 0 || policy[s] >= task.num_actions()))
      throw InvalidArgument("the policy has no valid action in cell " + std::to_string(s));
  if (options.flights < 1 || options.steps < 1)
    throw InvalidArgument("flights need at least one flight of at least one step");
  const int F = options.flights, T = options.steps;
  const int tail = std::min(T, static_cast<int>(std::lround(10.0 / task.simulator.dt)));
  const bool balance = task.kind == PendulumTaskKind::balance;

  struct One {
    int steps_up = 0;
    double upright = kInf;
    double reward_sum = 0.0;
    int reward_steps = 0;
    double tail_abs_theta = 0.0;
    int tail_up = 0;
    bool full = false;
    bool flown = false;
  };
  std::vector<One> res(static_cast<std::size_t>(F));
  std::atomic<int> done{0};
  std::atomic<bool> stop{false};
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < F; ++i) {
    if (stop.load(std::memory_order_relaxed)) continue;
    Rng rng(options.seed, options.stream_offset + static_cast<std::uint64_t>(i));
    One& r = res[static_cast<std::size_t>(i)];
    PendulumState x = task.sample_start(rng);
    if (!balance && std::abs(wrap_angle(x.theta)) < task.upright_angle) r.upright = 0.0;
    int t = 0;
    for (; t < T; ++t) {
      const int a = policy[task.cell_of(x)];
      x = task.simulator.step(x, task.forces[static_cast<std::size_t>(a)], rng);
      const bool fail = task.failed(x);
      r.reward_sum += task.reward(x, fail ? task.fail_state() : task.cell_of(x));
      ++r.reward_steps;
      if (fail) break;
      const double ath = std::abs(wrap_angle(x.theta));
      if (!balance && r.upright == kInf && ath < task.upright_angle)
        r.upright = (t + 1) * task.simulator.dt;
      if (t >= T - tail) {
        r.tail_abs_theta += ath;
        r.tail_up += ath < std::numbers::pi / 6 ? 1 : 0;
      }
    }
    // A flight that failed on step t+1 stayed up for t full steps.
    r.steps_up = t;
    r.full = t == T;
    r.flown = true;
    const int n = ++done;
    if (options.observer && omp_get_thread_num() == 0 && !options.observer(n, F)) stop = true;
  }
  FlightResult out;
  out.partial = stop.load();
  // An interrupted run reports the flights that finished.
  std::erase_if(res, [](const One& r) { return !r.flown; });
  const int flown = static_cast<int>(res.size());
  if (flown == 0) {
    out.partial = true;
    out.steps = T;
    return out;
  }
  out.flights = flown;
  out.steps = T;
  out.seconds_per_step = task.simulator.dt;
  double reward_sum = 0.0, tail_theta = 0.0;
  long long reward_steps = 0, tail_steps = 0, tail_up = 0;
  for (const One& r : res) {
    if (balance) {
      out.steps_up.push_back(r.steps_up);
      out.successes += r.full ? 1 : 0;
    } else {
      out.time_to_upright.push_back(r.upright);
      out.reached_upright += r.upright < kInf ? 1 : 0;
    }
    reward_sum += r.reward_sum;
    reward_steps += r.reward_steps;
    out.transitions += r.reward_steps;
    if (r.full) {
      tail_theta += r.tail_abs_theta;
      tail_up += r.tail_up;
      tail_steps += tail;
    }
  }
  out.success_rate = balance ? static_cast<double>(out.successes) / flown : 0.0;
  if (!balance) out.median_time_to_upright = median(out.time_to_upright);
  out.mean_reward_per_step = reward_steps ? reward_sum / static_cast<double>(reward_steps) : 0.0;
  out.mean_abs_theta_last_10s = tail_steps ? tail_theta / static_cast<double>(tail_steps) : 0.0;
  out.fraction_up_last_10s =
      tail_steps ? static_cast<double>(tail_up) / static_cast<double>(tail_steps) : 0.0;
  return out;
}

std::vector<double> parse_force_list(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == '/' || c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    double f = 0.0;
    try {
      f = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || !std::isfinite(f))
      throw InvalidArgument("bad force '" + tok + "' in the force list '" + text +
                            "' (expected numbers separated by '/', e.g. -50/-10/0/10/50)");
    out.push_back(f);
  }
  if (out.empty()) throw InvalidArgument("the force list '" + text + "' is empty");
  return out;
}

}  // namespace mdp::problems

namespace mdp::problems {

namespace {

std::vector<ParameterInfo> common_parameters(const PendulumTask& t, std::int64_t samples) {
  std::string forces;
  for (double f : t.forces) forces += (forces.empty() ? "" : "/") + to_text(f);
  return {
      {"samples", std::to_string(samples),
       "states drawn uniformly in each (cell, force) to learn the model"},
      {"seed", "1", "seed of the sampling"},
      {"angle_cells", std::to_string(t.angle_cells), "number of angle cells"},
      {"forces", forces, "the forces in newtons, separated by '/'"},
      {"noise", to_text(t.simulator.noise), "half-width of the uniform actuator noise (N)"},
      {"gamma", to_text(t.gamma), "discount of the learned model"},
      {"m", to_text(t.simulator.plant.m), "pole mass (kg)"},
      {"M", to_text(t.simulator.plant.M), "cart mass (kg)"},
      {"l", to_text(t.simulator.plant.l), "pivot to the pole's centre of mass (m)"},
  };
}

PendulumTask common_task(PendulumTask t, const Parameters& p) {
  t.angle_cells = static_cast<int>(std::clamp<long long>(p.integer("angle_cells"), -1, 1 << 30));
  t.forces = parse_force_list(p.text("forces"));
  t.simulator.noise = p.real("noise");
  t.gamma = p.real("gamma");
  t.simulator.plant.m = p.real("m");
  t.simulator.plant.M = p.real("M");
  t.simulator.plant.l = p.real("l");
  return t;
}

Problem learned_problem(const PendulumTask& task, const Parameters& p) {
  PendulumModelOptions o;
  o.samples = p.integer("samples");
  o.seed = static_cast<std::uint64_t>(p.integer("seed"));
  if (o.samples < 1 || o.samples > 1'000'000)
    throw InvalidArgument(task.name() + ": samples must be in 1..1000000");
  return Problem{learn_pendulum_model_uniform(task, o).learned.mdp, std::nullopt};
}

}  // namespace

void register_pendulum() {
  {
    const PendulumTask t = PendulumTask::balance();
    auto params = common_parameters(t, 30);
    params.insert(params.begin() + 3,
                  {"velocity_cells", std::to_string(t.velocity_cells),
                   "number of angular-velocity cells on [-velocity_limit, velocity_limit]"});
    params.insert(params.begin() + 4,
                  {"velocity_limit", to_text(t.velocity_limit),
                   "the velocity grid's range (rad/s); beyond it the model counts a failure"});
    params.push_back({"reward", "quad", "quad (-(theta/(pi/2))^2), lspi (-1 on failure) or goal"});
    register_problem(
        {"pendulum-balance",
         "Balancing the cart-pendulum of Wang, Tanaka & Griffin (1996) / Lagoudakis & Parr "
         "(2003): 63x21 cells + FAIL, 5 forces; the LEARNED model (uniform-in-cell sampling "
         "of the noisy simulator), see docs/pendulum.md",
         params},
        [](const Parameters& p) {
          PendulumTask task = common_task(PendulumTask::balance(), p);
          task.velocity_cells =
              static_cast<int>(std::clamp<long long>(p.integer("velocity_cells"), -1, 1 << 30));
          task.velocity_limit = p.real("velocity_limit");
          task.balance_reward = parse_balance_reward(p.text("reward"));
          return learned_problem(task, p);
        });
  }
  {
    const PendulumTask t = PendulumTask::swingup();
    auto params = common_parameters(t, 200);
    params.insert(params.begin() + 3,
                  {"velocity_max", to_text(t.swing_velocity_max),
                   "the hidden |omega| of a cell is sampled from U(0, velocity_max]"});
    register_problem(
        {"pendulum-swingup",
         "Swinging up the cart-pendulum (Lagoudakis): 63 angle cells x sign of the velocity, "
         "5 forces, reward -|theta|; the LEARNED model (uniform-in-cell sampling), see "
         "docs/pendulum.md",
         params},
        [](const Parameters& p) {
          PendulumTask task = common_task(PendulumTask::swingup(), p);
          task.swing_velocity_max = p.real("velocity_max");
          return learned_problem(task, p);
        });
  }
}

}  // namespace mdp::problems
