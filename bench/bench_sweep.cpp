// Bellman sweep throughput against a memory-bandwidth probe of the same size, in the same run.
//
// A Jacobi sweep (value_iteration.cpp) streams the CSR arrays of the model once: per nonzero its
// successor (4 B) and probability (8 B); per row its nonzero offset (8 B) and expected reward
// (8 B); per state its row offset (8 B), the value written (8 B) and the greedy row read and
// written (8 B). Those are `streamed_bytes`. The gathers v[next[j]] come on top: they are what a
// sweep does that a streaming read does not, so they count against the sweep, not for it.
//
// The probe reads a buffer of exactly `streamed_bytes` on the same number of threads, with eight
// independent integer accumulators per thread so that it is limited by memory, not by the
// latency of an add chain (a single `std::accumulate` over doubles runs at ~4 GB/s on a 2 GHz
// core whatever the memory can do). Every benchmark iteration times one sweep and then one
// probe pass; the counters are medians over the iterations, and `of_probe` is the median of
// the per-iteration ratios probe time / sweep time (adjacent pairs see the same machine load).
//
// Counters: nonzeros/s, sweep_GB/s (streamed_bytes per sweep second), probe_GB/s, of_probe
// (the target of docs/performance.md is ≥ 0.5 for Jacobi on 10⁶ states with 2 threads),
// threads.
//
//   build/release/bench/mdplab_bench --benchmark_filter=Sweep
//
// BM_SweepJacobiLocal runs the same sweep on a model of the same shape whose successors are near
// the diagonal, which separates the cost of streaming the matrix from that of scattered gathers.
// BM_SweepJacobiSpan draws the successors at random from the first 2^span_log2 states only, so
// that the gathers come from a slice of v of a chosen size: from L1 (span 12) to all of v (20).
//
// BM_SolveSweepThreads runs value iteration end to end (ε = 10⁻⁶) three times per iteration, in
// rotating order so that each sees the same load: with the run-time choice of serial or
// parallel sweeps (SweepThreads::automatic), forced serial and forced parallel, on a team of two.
// Counters: the median seconds of each, `adaptive/best` = median automatic ÷ the smaller of the
// two forced medians (the claim of docs/performance.md: ≤ ~1.05 at every size), the fraction of
// the automatic solve's sweeps that ran in parallel, and the load average (1 min) before and
// after.
//
// The 10⁷-state models (320 M nonzeros, ~6.5 GB each) are registered only with
// MDPLAB_BENCH_HUGE=1.

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mdp/problems/random_mdp.hpp"
#include "mdp/solve/blocked_sweep.hpp"
#include "mdp/solve/gauss_seidel.hpp"
#include "mdp/solve/sweep_threads.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "mdp/util/huge_pages.hpp"
#include "mdp/util/random.hpp"

namespace {

// The benchmark family's model: `random` with 4 actions and 8 successors per row.
const mdp::Mdp& random_model(long long states) {
  static std::map<long long, std::unique_ptr<mdp::Mdp>> cache;
  auto& slot = cache[states];
  if (!slot) {
    cache.clear();  // one large model at a time
    mdp::problems::RandomMdpParams p;
    p.states = states;
    p.actions = 4;
    p.branching = 8;
    p.seed = 42;
    p.gamma = 0.95;
    cache[states] = std::make_unique<mdp::Mdp>(mdp::problems::random_mdp(p));
    return *cache[states];
  }
  return *slot;
}

// The same shape (states × 4 actions × 8 successors, random probabilities and rewards) with
// local successors: row (s, a) goes to s+1+8a .. s+8+8a (mod S). It streams exactly the bytes
// of the random model; only the gathers v[next[j]] change, from uniformly scattered (the worst
// case, every one a likely cache miss) to near the diagonal (cache hits). The difference
// between the two is what the random model's scattered successors cost.
// A model of the random model's shape (states × 4 actions × 8 successors, random
// probabilities and rewards) with successors from `successors(s, a, rng, out)`, cached by `key`
// (one at a time).
template <class Successors>
const mdp::Mdp& synthetic_model(long long states, const std::string& key, Successors&& successors) {
  static std::map<std::string, std::unique_ptr<mdp::Mdp>> cache;
  auto& slot = cache[key];
  if (!slot) {
    cache.clear();
    const auto S = static_cast<mdp::StateIndex>(states);
    mdp::MdpData d;
    d.state_names.resize(static_cast<std::size_t>(S));
    for (mdp::StateIndex s = 0; s < S; ++s) d.state_names[s] = "s" + std::to_string(s);
    for (int a = 0; a < 4; ++a) d.action_names.push_back("a" + std::to_string(a));
    d.state_rows.push_back(0);
    d.row_nonzeros.push_back(0);
    mdp::Rng rng(42);
    std::vector<mdp::StateIndex> succ;
    for (mdp::StateIndex s = 0; s < S; ++s) {
      for (int a = 0; a < 4; ++a) {
        succ.clear();
        successors(s, a, rng, succ);
        std::sort(succ.begin(), succ.end());
        const auto first = d.probability.size();
        double total = 0.0;
        for (auto t : succ) {
          d.next_state.push_back(t);
          d.probability.push_back(rng.uniform() + 1e-3);
          d.reward.push_back(rng.uniform());
          total += d.probability.back();
        }
        for (auto j = first; j < d.probability.size(); ++j) d.probability[j] /= total;
        d.row_action.push_back(a);
        d.row_nonzeros.push_back(static_cast<mdp::NonzeroIndex>(d.next_state.size()));
      }
      d.state_rows.push_back(static_cast<mdp::RowIndex>(d.row_action.size()));
    }
    d.discount = 0.95;
    d.name = key;
    cache[key] = std::make_unique<mdp::Mdp>(mdp::Mdp(std::move(d)));
    return *cache[key];
  }
  return *slot;
}

// Local successors: row (s, a) goes to s+1+8a .. s+8+8a (mod S). It streams exactly the bytes
// of the random model; only the gathers v[next[j]] change, from uniformly scattered (the worst
// case, every one a likely cache miss) to near the diagonal (cache hits). The difference
// between the two is what the random model's scattered successors cost.
const mdp::Mdp& local_model(long long states) {
  return synthetic_model(
      states, "local:" + std::to_string(states),
      [states](mdp::StateIndex s, int a, mdp::Rng&, auto& out) {
        for (int i = 0; i < 8; ++i)
          out.push_back(static_cast<mdp::StateIndex>((s + 1 + 8 * a + i) % states));
      });
}

// Successors drawn uniformly (8 distinct per row) from the first 2^span_log2 states only: the
// same stream, with the gathers confined to a slice of v of 8·2^span_log2 bytes — from the L1
// cache (2¹² states, 32 KB) through L2 (2¹⁶, 512 KB) to all of v (2²⁰ ≥ 10⁶ states, as the
// random model). Which cache level the gathers come from, and what that costs one core.
const mdp::Mdp& span_model(long long states, int span_log2) {
  const long long span = std::min(states, 1LL << span_log2);
  return synthetic_model(
      states, "span:" + std::to_string(states) + ":" + std::to_string(span),
      [span](mdp::StateIndex, int, mdp::Rng& rng, auto& out) {
        while (out.size() < 8) {
          const auto t = static_cast<mdp::StateIndex>(rng.uniform() * static_cast<double>(span));
          if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
        }
      });
}

double streamed_bytes(const mdp::Mdp& m) {
  return static_cast<double>(m.num_nonzeros()) * (4 + 8) +
         static_cast<double>(m.num_rows()) * (8 + 8) + static_cast<double>(m.num_states()) * 24;
}

// Seconds for one streaming read of `data` on `threads` threads.
double probe_seconds(const std::vector<std::uint64_t>& data, int threads) {
  const std::uint64_t* p = data.data();
  const std::size_t n = data.size() / 8 * 8;
  std::uint64_t total = 0;
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : total)
  for (std::size_t i = 0; i < n; i += 8) {
    total +=
        (p[i] + p[i + 1]) + (p[i + 2] + p[i + 3]) + (p[i + 4] + p[i + 5]) + (p[i + 6] + p[i + 7]);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(total);
  return s;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

enum class SweepKind { jacobi, jacobi_blocked, jacobi_forced, gauss_seidel };

// The model a sweep benchmark runs on.
enum class ModelKind { random, local, span };

void sweep_benchmark(benchmark::State& state, SweepKind kind, ModelKind model = ModelKind::random) {
  const long long S = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const mdp::Mdp& m = model == ModelKind::local  ? local_model(S)
                      : model == ModelKind::span ? span_model(S, static_cast<int>(state.range(2)))
                                                 : random_model(S);
  // The blocked layout as value_iteration builds it, with the block sizes of the arguments
  // (log2 of the column block in states and of the row block in rows; 0 for the defaults).
  std::optional<mdp::BlockedRows> blocked;
  if (kind == SweepKind::jacobi_blocked) {
    mdp::SweepBlocking b;
    b.column_block = state.range(2) ? mdp::StateIndex{1} << state.range(2) : 0;
    b.row_block = state.range(3) ? std::int64_t{1} << state.range(3) : 0;
    blocked.emplace(mdp::BlockedRows::all_rows(m, b));
  }
  const double bytes = streamed_bytes(m);
  std::vector<std::uint64_t> buffer(static_cast<std::size_t>(bytes / 8.0), 1);
  probe_seconds(buffer, threads);  // fault the pages in

  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  // The value vectors as the solvers allocate them (value_iteration.cpp).
  std::vector<double> v = mdp::huge_page_vector(static_cast<std::size_t>(S), 0.0),
                      out = mdp::huge_page_vector(v.size(), 0.0);
  mdp::Policy greedy(v.size(), mdp::kNoRow);
  double lo = 0, hi = 0;
  // Each iteration times one sweep and, outside the benchmark's clock, one probe: on a shared
  // machine the load changes from second to second, and adjacent pairs see the same load.
  std::vector<double> sweeps, probes, ratios;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (kind == SweepKind::jacobi) {
      mdp::bellman_sweep(m, v, out, greedy);
      std::swap(v, out);
    } else if (kind == SweepKind::jacobi_forced) {
      mdp::bellman_sweep(m, v, out, greedy, threads > 1);
      std::swap(v, out);
    } else if (kind == SweepKind::jacobi_blocked) {
      mdp::bellman_sweep(m, *blocked, v, out, greedy);
      std::swap(v, out);
    } else {
      mdp::gauss_seidel_sweep(m, v, greedy, lo, hi);
    }
    benchmark::ClobberMemory();
    sweeps.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    state.PauseTiming();
    probes.push_back(probe_seconds(buffer, threads));
    ratios.push_back(probes.back() / sweeps.back());
    state.ResumeTiming();
  }
  omp_set_num_threads(saved);

  const double sweep = median(sweeps), probe = median(probes);
  state.counters["threads"] = threads;
  state.counters["nonzeros"] = static_cast<double>(m.num_nonzeros());
  state.counters["nonzeros/s"] = static_cast<double>(m.num_nonzeros()) / sweep;
  state.counters["streamed_MB"] = bytes / 1e6;
  state.counters["sweep_GB/s"] = bytes / sweep * 1e-9;
  state.counters["probe_GB/s"] = bytes / probe * 1e-9;
  state.counters["of_probe"] = median(ratios);
  if (blocked) state.counters["layout_MB"] = static_cast<double>(blocked->bytes()) / 1e6;
}

void BM_SweepJacobi(benchmark::State& s) {
  sweep_benchmark(s, SweepKind::jacobi);
}
void BM_SweepGaussSeidel(benchmark::State& s) {
  sweep_benchmark(s, SweepKind::gauss_seidel);
}
void BM_SweepJacobiBlocked(benchmark::State& s) {
  sweep_benchmark(s, SweepKind::jacobi_blocked);
}
void BM_SweepJacobiCrossover(benchmark::State& s) {
  sweep_benchmark(s, SweepKind::jacobi_forced);
}
void BM_SweepJacobiLocal(benchmark::State& s) {
  sweep_benchmark(s, SweepKind::jacobi, ModelKind::local);
}
void BM_SweepJacobiSpan(benchmark::State& s) {
  sweep_benchmark(s, SweepKind::jacobi, ModelKind::span);
}

double sweep_bench_load_average() {
  double load = 0.0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = 0.0;
    std::fclose(f);
  }
  return load;
}

void BM_SolveSweepThreads(benchmark::State& state) {
  const mdp::Mdp& m = random_model(state.range(0));
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  const mdp::SweepThreads modes[3] = {mdp::SweepThreads::automatic, mdp::SweepThreads::serial,
                                      mdp::SweepThreads::parallel};
  std::vector<double> seconds[3];
  double parallel_fraction = 0.0;
  const double load_before = sweep_bench_load_average();
  int round = 0;
  for (auto _ : state) {
    // All six orders in turn: each mode follows each other equally often (a solve right after
    // the forced-parallel one shares the CPU with its still-spinning OpenMP worker).
    static constexpr int kOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                          {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int i = 0; i < 3; ++i) {
      const int k = kOrders[round % 6][i];
      mdp::SolveOptions o;
      o.record_trace = false;
      o.threads = modes[k];
      const auto t0 = std::chrono::steady_clock::now();
      const mdp::Solution sol = mdp::value_iteration(m, o);
      seconds[k].push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (k == 0)
        parallel_fraction += static_cast<double>(sol.sweep_threads->parallel_sweeps) /
                             static_cast<double>(sol.iterations);
      benchmark::DoNotOptimize(sol.value.data());
    }
    ++round;
  }
  omp_set_num_threads(saved);
  const double adaptive = median(seconds[0]), serial = median(seconds[1]),
               parallel = median(seconds[2]);
  state.counters["adaptive_s"] = adaptive;
  state.counters["serial_s"] = serial;
  state.counters["parallel_s"] = parallel;
  state.counters["adaptive/best"] = adaptive / std::min(serial, parallel);
  state.counters["parallel_frac"] = parallel_fraction / static_cast<double>(round);
  state.counters["load_before"] = load_before;
  state.counters["load_after"] = sweep_bench_load_average();
}

// Jacobi on 1 and 2 threads (the thread-scaling of sweeps); Gauss–Seidel is sequential by
// nature (each state reads the values just written), so it runs on one.
void jacobi_args(benchmark::internal::Benchmark* b) {
  for (long long S : {10'000LL, 100'000LL, 1'000'000LL})
    for (int t : {1, 2}) b->Args({S, t});
  if (std::getenv("MDPLAB_BENCH_HUGE"))
    for (int t : {1, 2}) b->Args({10'000'000LL, t});
}
void gs_args(benchmark::internal::Benchmark* b) {
  for (long long S : {10'000LL, 100'000LL, 1'000'000LL}) b->Args({S, 1});
  if (std::getenv("MDPLAB_BENCH_HUGE")) b->Args({10'000'000LL, 1});
}
BENCHMARK(BM_SweepJacobi)
    ->Apply(jacobi_args)
    ->ArgNames({"states", "threads"})
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
// The blocked layout beside the unblocked sweep above, default block sizes; then, for tuning,
// 10⁶ states with other block sizes (MDPLAB_BENCH_TUNE=1).
void blocked_args(benchmark::internal::Benchmark* b) {
  for (long long S : {10'000LL, 100'000LL, 1'000'000LL})
    for (int t : {1, 2}) b->Args({S, t, 0, 0});
  if (std::getenv("MDPLAB_BENCH_HUGE"))
    for (int t : {1, 2}) b->Args({10'000'000LL, t, 0, 0});
  if (std::getenv("MDPLAB_BENCH_TUNE"))
    for (auto [c, r] : {std::pair{14, 17}, {15, 17}, {16, 16}, {17, 15}, {18, 14}})
      for (int t : {1, 2}) b->Args({1'000'000LL, t, c, r});
}
BENCHMARK(BM_SweepJacobiBlocked)
    ->Apply(blocked_args)
    ->ArgNames({"states", "threads", "col_log2", "row_log2"})
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
// Where a parallel sweep starts to pay (the thresholds of solve/parallel.hpp): the Jacobi
// sweep on one thread and, regardless of the threshold, on two, from 10² to 3·10⁵ states
// (rows + nonzeros from 3.6·10³ to 1.1·10⁷).
BENCHMARK(BM_SweepJacobiCrossover)
    ->ArgsProduct({{100, 300, 1'000, 3'000, 10'000, 30'000, 100'000, 300'000}, {1, 2}})
    ->ArgNames({"states", "threads"})
    ->UseRealTime()
    ->MinTime(0.5)
    ->Unit(benchmark::kMicrosecond);
// The run-time choice against both forced choices, 10³ to 10⁶ states (an iteration is three
// solves: about 20 s at 10⁶ states on one free core).
BENCHMARK(BM_SolveSweepThreads)
    ->Arg(1'000)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->ArgNames({"states"})
    ->UseRealTime()
    ->MinTime(5.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepJacobiLocal)
    ->Args({1'000'000, 1})
    ->Args({1'000'000, 2})
    ->ArgNames({"states", "threads"})
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepJacobiSpan)
    ->ArgsProduct({{1'000'000}, {1}, {12, 16, 18, 20}})
    ->ArgNames({"states", "threads", "span_log2"})
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepGaussSeidel)
    ->Apply(gs_args)
    ->ArgNames({"states", "threads"})
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
