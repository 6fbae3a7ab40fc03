#include "mdp/lab/cartpole_experiment.hpp"

#include <cmath>
#include <cstdio>

#include "mdp/experiment/run.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/cartpole_environment.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::lab {

using namespace mdp::problems;

namespace {

// Greedy test episodes of run i draw their resets from this block of streams.
constexpr std::uint64_t kGreedyStreams = 1'000'000;

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace

CartPoleExperimentResult run_cartpole_experiment(const CartPoleExperimentOptions& o) {
  o.discretisation.validate();
  if (o.runs < 1 || o.episodes < 1 || o.max_steps < 1 || o.window < 1 || o.greedy_episodes < 0)
    throw InvalidArgument("cartpole experiment: runs, episodes, steps and window must be positive");
  if (!(o.epsilon >= 0.0 && o.epsilon <= 1.0))
    throw InvalidArgument("cartpole experiment: epsilon must be in [0, 1]");
  if (!(o.glie_b > 0.0)) throw InvalidArgument("cartpole experiment: GLIE b must be positive");
  if (!(o.gamma > 0.0 && o.gamma < 1.0))
    throw InvalidArgument("cartpole experiment: the discount must be in (0, 1)");
  const double optimistic = o.optimistic_value > 0.0 ? o.optimistic_value : 1.0 / (1.0 - o.gamma);

  CartPoleExperimentResult res;
  res.options = o;
  res.options.progress = {};
  res.options.optimistic_value = optimistic;
  Stopwatch clock;
  const CartPoleEnvironment env(o.discretisation, o.gamma, o.max_steps);

  struct Config {
    bool glie;
    double q0;
  };
  const Config configs[] = {{false, 0.0}, {false, optimistic}, {true, 0.0}, {true, optimistic}};
  const std::int64_t total = 4 * static_cast<std::int64_t>(o.runs) * o.episodes;
  std::int64_t done_before = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    const Config& cf = configs[c];
    LearnerConfig lc;
    lc.algorithm = "q-learning";
    lc.alpha = StepSize::constant(o.alpha);
    const Schedule eps = cf.glie ? Schedule::glie(o.glie_b) : Schedule::constant(o.epsilon);
    lc.exploration = Exploration::epsilon_greedy(eps, ScheduleClock::episodes);
    lc.gamma = o.gamma;
    lc.initial_value = cf.q0;

    CartPoleConfigResult cr;
    cr.initial_value = cf.q0;
    cr.exploration = lc.exploration.describe();
    cr.label = (cf.glie ? "GLIE eps_k = " + number(o.glie_b) + "/(" + number(o.glie_b) + "+k)"
                        : "constant eps = " + number(o.epsilon)) +
               ", Q0 = " + number(cf.q0);

    ExperimentOptions eo;
    eo.runs = o.runs;
    eo.seed = o.seed + c;
    eo.threads = o.threads;
    eo.episodes = o.episodes;
    if (o.progress)
      eo.on_progress = [&](std::int64_t done, std::int64_t) {
        return o.progress(done_before + done, total);
      };
    const ExperimentResult er = run_experiment(env, lc, eo);
    res.threads = er.threads;
    done_before += static_cast<std::int64_t>(o.runs) * o.episodes;

    cr.mean_return = er.mean_episode_return();
    cr.moving_average.resize(cr.mean_return.size());
    double acc = 0.0;
    for (std::size_t e = 0; e < cr.mean_return.size(); ++e) {
      acc += cr.mean_return[e];
      if (e >= static_cast<std::size_t>(o.window)) acc -= cr.mean_return[e - o.window];
      const auto n = std::min<std::size_t>(e + 1, static_cast<std::size_t>(o.window));
      cr.moving_average[e] = acc / static_cast<double>(n);
      if (cr.episodes_to_195 < 0 && n == static_cast<std::size_t>(o.window) &&
          cr.moving_average[e] >= 195.0)
        cr.episodes_to_195 = static_cast<std::int64_t>(e) + 1;
    }

    // Per-run average of the last `window` episodes, then the mean and CI over runs.
    std::vector<double> finals;
    double length_sum = 0.0;
    int length_count = 0;
    for (std::size_t i = 0; i < er.runs.size(); ++i) {
      const RunRecord& run = er.runs[i];
      cr.steps += run.steps;
      if (!run.complete) continue;
      const auto& ret = run.episode_return;
      const std::size_t w = std::min(ret.size(), static_cast<std::size_t>(o.window));
      double s = 0.0;
      for (std::size_t e = ret.size() - w; e < ret.size(); ++e) s += ret[e];
      finals.push_back(w ? s / static_cast<double>(w) : 0.0);
      // The run's final greedy policy, flown without exploration.
      CartPoleEnvironment test(o.discretisation, o.gamma, o.max_steps);
      bool solved = true;
      for (int k = 0; k < o.greedy_episodes; ++k) {
        Rng rng(o.seed + c, kGreedyStreams + i * 100000 + static_cast<std::uint64_t>(k));
        StateIndex s0 = test.reset(rng);
        int len = 0;
        for (;;) {
          const StepResult r = test.step(run.greedy[s0], rng);
          ++len;
          if (r.terminated || r.truncated) break;
          s0 = r.next;
        }
        length_sum += len;
        ++length_count;
        solved = solved && len >= o.max_steps;
      }
      if (o.greedy_episodes > 0 && solved) ++cr.greedy_solved_runs;
    }
    if (!finals.empty()) {
      double mean = 0.0;
      for (double f : finals) mean += f;
      mean /= static_cast<double>(finals.size());
      double var = 0.0;
      for (double f : finals) var += (f - mean) * (f - mean);
      const double n = static_cast<double>(finals.size());
      cr.final_return = mean;
      cr.final_return_ci = n > 1 ? 1.96 * std::sqrt(var / (n - 1) / n) : 0.0;
    }
    cr.greedy_length = length_count ? length_sum / length_count : 0.0;
    res.configs.push_back(std::move(cr));
    if (er.partial) {
      res.partial = true;
      break;
    }
  }
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::lab
