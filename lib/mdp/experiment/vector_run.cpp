#include "mdp/experiment/vector_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <thread>

#include "mdp/experiment/metrics.hpp"
#include "mdp/experiment/run_pool.hpp"
#include "mdp/learn/vector_catalogue.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

VectorEpisodeStats run_vector_episode(VectorLearner& learner, VectorEnvironment& env, Rng& rng,
                                      std::int64_t max_steps) {
  VectorEpisodeStats e;
  learner.start_episode(env.reset(rng));
  for (;;) {
    const int a = learner.act(rng);
    const VectorStepResult r = env.step(a, rng);
    ++e.length;
    e.total_reward += r.reward;
    const bool cut = !r.terminated && !r.truncated && max_steps > 0 && e.length >= max_steps;
    VectorTransition t;
    t.action = a;
    t.reward = r.reward;
    t.next = env.observation();
    t.terminated = r.terminated;
    t.truncated = r.truncated || cut;
    learner.observe(t, rng);
    if (r.terminated || t.truncated) {
      e.terminated = r.terminated;
      e.truncated = t.truncated;
      break;
    }
  }
  learner.end_episode();
  return e;
}

GreedyEvaluation evaluate_greedy(const VectorLearner& learner, VectorEnvironment& env, int episodes,
                                 Rng& rng, std::int64_t max_steps) {
  GreedyEvaluation g;
  g.episodes = episodes;
  std::vector<double> returns, lengths;
  int terminations = 0;
  std::vector<double> q(static_cast<std::size_t>(learner.num_actions()));
  for (int k = 0; k < episodes; ++k) {
    std::span<const double> s = env.reset(rng);
    double total = 0.0;
    std::int64_t len = 0;
    for (;;) {
      learner.action_values(s, q);
      const int a = static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
      const VectorStepResult r = env.step(a, rng);
      total += r.reward;
      ++len;
      s = env.observation();
      if (r.terminated) ++terminations;
      if (r.terminated || r.truncated || (max_steps > 0 && len >= max_steps)) break;
    }
    returns.push_back(total);
    lengths.push_back(static_cast<double>(len));
  }
  if (episodes > 0) {
    const Summary sr = summarize(returns), sl = summarize(lengths);
    g.mean_return = sr.mean;
    g.ci95 = sr.ci95;
    g.mean_length = sl.mean;
    g.terminated_rate = static_cast<double>(terminations) / episodes;
    switch (env.termination_meaning()) {
      case TerminationMeaning::goal:
        g.success_rate = g.terminated_rate;
        break;
      case TerminationMeaning::failure:
        g.success_rate = static_cast<double>(episodes - terminations) / episodes;
        break;
      case TerminationMeaning::neutral:
        g.success_rate = std::numeric_limits<double>::quiet_NaN();
        break;
    }
  }
  return g;
}

std::size_t VectorRunResult::started_runs() const noexcept {
  std::size_t n = 0;
  for (const auto& r : runs) n += r.started;
  return n;
}

std::int64_t VectorRunResult::common_episodes() const noexcept {
  std::size_t n = 0;
  bool any = false;
  for (const auto& r : runs)
    if (r.started)
      n = any ? std::min(n, r.episode_return.size()) : r.episode_return.size(), any = true;
  return static_cast<std::int64_t>(n);
}

std::vector<double> VectorRunResult::mean_episode_return() const {
  std::vector<double> m(static_cast<std::size_t>(common_episodes()), 0.0);
  for (const auto& r : runs)
    if (r.started)
      for (std::size_t e = 0; e < m.size(); ++e) m[e] += r.episode_return[e];
  for (double& x : m) x /= static_cast<double>(std::max<std::size_t>(1, started_runs()));
  return m;
}

std::vector<double> VectorRunResult::mean_episode_length() const {
  std::vector<double> m(static_cast<std::size_t>(common_episodes()), 0.0);
  for (const auto& r : runs)
    if (r.started)
      for (std::size_t e = 0; e < m.size(); ++e) m[e] += static_cast<double>(r.episode_length[e]);
  for (double& x : m) x /= static_cast<double>(std::max<std::size_t>(1, started_runs()));
  return m;
}

VectorRunResult run_vector_experiment(const VectorEnvironment& prototype,
                                      const VectorAlgorithmInfo& algorithm,
                                      const ParameterValues& values, const VectorRunOptions& o) {
  if (o.runs < 1)
    throw InvalidArgument("the number of runs must be at least 1, got " + std::to_string(o.runs));
  if (o.threads < 0)
    throw InvalidArgument("the number of threads must be 0 (automatic) or positive");
  if ((o.episodes > 0) == (o.steps > 0) || o.episodes < 0 || o.steps < 0)
    throw InvalidArgument("give a positive number of episodes or of steps (exactly one)");
  if (o.eval_every < 0) throw InvalidArgument("the evaluation period must be non-negative");
  if (o.eval_episodes < 0)
    throw InvalidArgument("the number of evaluation episodes must be non-negative");
  {
    // A bad setting is reported here, before any thread starts.
    Rng probe_rng(o.seed, 0);
    std::unique_ptr<VectorEnvironment> probe_env = prototype.clone();
    (void)make_vector_learner(algorithm, *probe_env, values, probe_rng);
  }

  VectorRunResult result;
  result.algorithm = &algorithm;
  result.runs.resize(static_cast<std::size_t>(o.runs));
  const int threads = pool_threads(result.runs.size(), o.threads);
  result.threads = threads;
  const bool step_mode = o.steps > 0;
  const std::int64_t total = static_cast<std::int64_t>(o.runs) * (step_mode ? o.steps : o.episodes);

  std::atomic<std::int64_t> done{0};
  std::atomic<bool> stop{false};

  auto run_one = [&](std::size_t i) {
    const auto t0 = std::chrono::steady_clock::now();
    VectorRunRecord& rec = result.runs[i];
    rec.started = true;
    Rng rng(o.seed, i);
    Rng eval_rng(o.seed, evaluation_stream(i));
    std::unique_ptr<VectorEnvironment> env = prototype.clone();
    std::unique_ptr<VectorEnvironment> eval_env = prototype.clone();
    std::unique_ptr<VectorLearner> learner = make_vector_learner(algorithm, *env, values, rng);
    if (o.on_learner) o.on_learner(i, *learner);
    std::int64_t episodes = 0;
    auto evaluate = [&] {
      learner->prepare_evaluation();
      if (o.eval_episodes <= 0) return;
      GreedyEvaluation g = evaluate_greedy(*learner, *eval_env, o.eval_episodes, eval_rng);
      g.episode = episodes;
      g.steps = rec.steps;
      rec.evaluation_steps += static_cast<std::int64_t>(g.mean_length * g.episodes + 0.5);
      rec.evaluations.push_back(g);
    };
    for (;;) {
      if (step_mode ? rec.steps >= o.steps : episodes >= o.episodes) {
        rec.complete = true;
        break;
      }
      if (stop.load(std::memory_order_relaxed)) break;
      const std::int64_t budget = step_mode ? o.steps - rec.steps : 0;
      const VectorEpisodeStats e = run_vector_episode(*learner, *env, rng, budget);
      ++episodes;
      rec.steps += e.length;
      rec.episode_return.push_back(e.total_reward);
      rec.episode_length.push_back(e.length);
      rec.truncated_episodes += e.truncated;
      done.fetch_add(step_mode ? e.length : 1, std::memory_order_relaxed);
      if (o.eval_every > 0 && episodes % o.eval_every == 0) evaluate();
    }
    const bool evaluated_now =
        !rec.evaluations.empty() && rec.evaluations.back().episode == episodes;
    if (rec.complete && !evaluated_now) {
      if (o.eval_at_end)
        evaluate();
      else
        learner->prepare_evaluation();
    }
    if (rec.complete && o.on_trained) o.on_trained(i, *learner);
    rec.updates = learner->updates();
    rec.diagnostics = learner->diagnostics();
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  const auto t0 = std::chrono::steady_clock::now();
  run_pool(result.runs.size(), threads, stop, run_one,
           [&] { return !o.on_progress || o.on_progress(done.load(), total); });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& r : result.runs) result.partial |= !r.complete;
  return result;
}

}  // namespace mdp
