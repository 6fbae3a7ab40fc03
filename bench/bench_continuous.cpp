// Environment steps per second of each continuous task (a random policy, resetting when an
// episode ends), beside the cost of one random-number draw measured in the same run: report
// the ratio, not the absolute rate (the machine is shared).

#include <benchmark/benchmark.h>

#include <memory>

#include "mdp/problems/continuous.hpp"

namespace {

void BM_ContinuousRngDraw(benchmark::State& state) {
  mdp::Rng rng(1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(rng.below(3));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ContinuousRngDraw);

void BM_ContinuousTaskStep(benchmark::State& state, const char* spec) {
  std::unique_ptr<mdp::VectorEnvironment> env = mdp::problems::make_vector_environment(spec);
  mdp::Rng rng(1, 0);
  env->reset(rng);
  const auto actions = static_cast<std::uint64_t>(env->num_actions());
  for (auto _ : state) {
    const mdp::VectorStepResult r = env->step(static_cast<int>(rng.below(actions)), rng);
    if (r.terminated || r.truncated) env->reset(rng);
    benchmark::DoNotOptimize(env->observation().data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_ContinuousTaskStep, cartpole, "cartpole");
BENCHMARK_CAPTURE(BM_ContinuousTaskStep, mountain_car, "mountain-car");
BENCHMARK_CAPTURE(BM_ContinuousTaskStep, pendulum_balance, "pendulum-balance");
BENCHMARK_CAPTURE(BM_ContinuousTaskStep, pendulum_swingup, "pendulum-swingup");

}  // namespace
