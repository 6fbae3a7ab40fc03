// Building the problem library's large models: the random generator (which fills MdpData in
// parallel, one random stream per block of 1024 states) and the forest at scale.
//
//   build/release/bench/mdplab_bench --benchmark_filter=Problem
//
// Peak memory is not measured here; run one size under `/usr/bin/time -v` for it. The
// 10^7-state case runs only with MDPLAB_BENCH_HUGE=1.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "mdp/problems/forest.hpp"
#include "mdp/problems/random_mdp.hpp"

namespace {

void BM_ProblemRandom(benchmark::State& state) {
  mdp::problems::RandomMdpParams p;
  p.states = state.range(0);
  p.actions = 4;
  p.branching = 8;
  p.seed = 7;
  for (auto _ : state) {
    mdp::Mdp m = mdp::problems::random_mdp(p);
    benchmark::DoNotOptimize(m.num_nonzeros());
  }
  state.counters["nonzeros"] = static_cast<double>(p.states * 32);
}
BENCHMARK(BM_ProblemRandom)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
// 10^7 states × 4 × 8 = 3.2·10^8 transitions, about 7.5 GB: registered only when
// MDPLAB_BENCH_HUGE=1 is set, so that a plain bench run does not take the machine's memory.
const bool kHugeRegistered = [] {
  const char* on = std::getenv("MDPLAB_BENCH_HUGE");
  if (on != nullptr && std::string(on) == "1")
    benchmark::RegisterBenchmark("BM_ProblemRandomHuge", BM_ProblemRandom)
        ->Arg(10'000'000)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  return true;
}();

void BM_ProblemForest(benchmark::State& state) {
  mdp::problems::ForestParams p;
  p.states = state.range(0);
  for (auto _ : state) {
    mdp::Mdp m = mdp::problems::forest(p);
    benchmark::DoNotOptimize(m.num_nonzeros());
  }
}
BENCHMARK(BM_ProblemForest)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

}  // namespace
