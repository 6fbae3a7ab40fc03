// The pendulum pipeline's costs: one simulator step (RK4 × 10), learning the balance model by
// uniform-in-cell sampling, solving it, and flying a policy for 300 s.

#include <benchmark/benchmark.h>

#include "mdp/problems/pendulum_model.hpp"
#include "mdp/solve/solver.hpp"

namespace {

using namespace mdp::problems;

void BM_PendulumStep(benchmark::State& state) {
  const PendulumSimulator sim;
  mdp::Rng rng(1, 0);
  PendulumState x{0.1, 0.0};
  for (auto _ : state) {
    x = sim.step(x, 10.0, rng);
    if (std::abs(x.theta) > 1.5) x = {0.1, 0.0};
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PendulumStep);

// Simulator transitions per second while learning the 1324-state balance model.
void BM_PendulumLearnBalanceModel(benchmark::State& state) {
  const PendulumTask task = PendulumTask::balance();
  PendulumModelOptions o;
  o.samples = state.range(0);
  std::int64_t transitions = 0;
  for (auto _ : state) {
    const auto m = learn_pendulum_model_uniform(task, o);
    transitions += m.simulator_transitions;
    benchmark::DoNotOptimize(m.learned.mdp.num_nonzeros());
  }
  state.SetItemsProcessed(transitions);
}
BENCHMARK(BM_PendulumLearnBalanceModel)->Arg(30)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PendulumSolveBalanceModel(benchmark::State& state) {
  PendulumModelOptions o;
  o.samples = 30;
  const auto m = learn_pendulum_model_uniform(PendulumTask::balance(), o);
  mdp::SolveOptions so;
  so.record_trace = false;
  const char* methods[] = {"vi", "gs", "pi", "mpi"};
  const char* method = methods[state.range(0)];
  const mdp::SolveMethod solve_method = mdp::parse_solve_method(method);
  for (auto _ : state)
    benchmark::DoNotOptimize(mdp::solve(m.learned.mdp, solve_method, so).iterations);
  state.SetLabel(method);
}
BENCHMARK(BM_PendulumSolveBalanceModel)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// 100 flights of 300 s (300 000 simulator steps) with a solved balance policy.
void BM_PendulumFly300s(benchmark::State& state) {
  const PendulumTask task = PendulumTask::balance();
  PendulumModelOptions o;
  o.samples = 10;
  const auto m = learn_pendulum_model_uniform(task, o);
  mdp::SolveOptions so;
  so.record_trace = false;
  const CellPolicy policy = cell_policy(
      m.learned.mdp, mdp::solve(m.learned.mdp, mdp::SolveMethod::policy_iteration, so).policy);
  FlightOptions fo;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto f = fly_policy(task, policy, fo);
    steps += f.transitions;
    benchmark::DoNotOptimize(f.successes);
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_PendulumFly300s)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
