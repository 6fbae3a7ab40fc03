#include "mdp/sysid/cell_sampling.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>

#include "mdp/model/error.hpp"

namespace mdp {

CellSamplingReport sample_uniform_in_cells(ModelLearner& learner, const CellSampler& sampler,
                                           const CellSamplingOptions& options) {
  if (options.samples_per_pair < 1)
    throw InvalidArgument(
        "uniform-in-cell sampling needs at least one sample per (cell, action), "
        "got " +
        std::to_string(options.samples_per_pair));
  if (sampler.dimension < 1 || !sampler.sample_state || !sampler.step)
    throw InvalidArgument("the cell sampler needs a dimension and both callbacks");

  // The blocks: one per (non-terminal cell, action position), in row order.
  struct Pair {
    StateIndex cell;
    int action;
  };
  std::vector<Pair> pairs;
  for (StateIndex s = 0; s < learner.num_states(); ++s)
    for (int a = 0; a < learner.num_actions(s); ++a) pairs.push_back({s, a});
  const auto P = static_cast<std::int64_t>(pairs.size());
  const std::int64_t N = options.samples_per_pair;

  // Simulate in chunks so the outcome buffer stays small and the observer is called often;
  // each chunk is recorded in pair order before the next one starts.
  const std::int64_t chunk = std::max<std::int64_t>(1, std::min<std::int64_t>(P, (1 << 20) / N));
  std::vector<SampledStep> out;
  CellSamplingReport report;
  for (std::int64_t begin = 0; begin < P; begin += chunk) {
    const std::int64_t end = std::min(P, begin + chunk);
    out.assign(static_cast<std::size_t>((end - begin) * N), SampledStep{});
    std::atomic<bool> error{false};
    std::exception_ptr first_error;
    std::mutex error_mutex;
#pragma omp parallel
    {
      std::vector<double> x(static_cast<std::size_t>(sampler.dimension));
#pragma omp for schedule(dynamic, 4)
      for (std::int64_t k = begin; k < end; ++k) {
        if (error.load(std::memory_order_relaxed)) continue;
        try {
          Rng rng(options.seed, options.stream_offset + static_cast<std::uint64_t>(k));
          const Pair& pr = pairs[static_cast<std::size_t>(k)];
          for (std::int64_t i = 0; i < N; ++i) {
            sampler.sample_state(pr.cell, rng, x);
            out[static_cast<std::size_t>((k - begin) * N + i)] = sampler.step(x, pr.action, rng);
          }
        } catch (...) {
          // An exception must not leave an OpenMP region: keep the first and rethrow it below.
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!first_error) first_error = std::current_exception();
          error.store(true);
        }
      }
    }
    if (first_error) std::rethrow_exception(first_error);
    for (std::int64_t k = begin; k < end; ++k) {
      const Pair& pr = pairs[static_cast<std::size_t>(k)];
      for (std::int64_t i = 0; i < N; ++i) {
        const SampledStep& st = out[static_cast<std::size_t>((k - begin) * N + i)];
        learner.observe(pr.cell, pr.action, st.reward, st.next);
      }
    }
    report.pairs = end;
    report.transitions = end * N;
    if (options.observer && !options.observer(end, P)) {
      report.partial = end < P;
      break;
    }
  }
  return report;
}

std::int64_t observe_trajectories(ModelLearner& learner,
                                  std::span<const CellTrajectory> trajectories) {
  std::int64_t n = 0;
  for (const auto& t : trajectories) {
    learner.observe_episode(t.states, t.actions, t.rewards);
    n += static_cast<std::int64_t>(t.actions.size());
  }
  return n;
}

}  // namespace mdp
