// The exact solvers on large sparse random models: time, iterations, and memory.
//
// The headline case is 10⁶ states × 4 actions × 3 successors (12·10⁶ nonzeros), solved by value
// iteration and by policy iteration. Memory is reported three ways:
//   model_MB       the model's own arrays (computed from their sizes);
//   solver_peak_MB the largest amount of heap the solver itself held at once (every operator
//                  new is counted in this binary; the matrix-free BiCGSTAB, the sweeps and the
//                  policies all allocate through it);
//   rss_during_MB  the process's peak resident set while the solver ran (/proc/self/status
//                  VmHWM, reset through /proc/self/clear_refs just before the solve), which
//                  includes the model and whatever else is resident;
// and bytes_per_nonzero = (model + solver peak) / nonzeros. A dense S×S matrix at 10⁶ states
// would need 8 TB; memory proportional to the nonzeros is what these numbers show.
//
// Also: PI and MPI on the forest (10⁴ … 10⁶ states) and on a 1000×1000 slippery gridworld, and
// LP (Clp) on the forest up to 3·10⁴ states.
//
// Run: build/release/bench/mdplab_bench --benchmark_filter=Solve

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <random>
#include <sstream>
#include <string>

#include "mdp/problems/forest.hpp"
#include "mdp/problems/gridworld.hpp"
#include "mdp/solve/solver.hpp"

// ---- heap accounting ------------------------------------------------------------------------

namespace {
std::atomic<std::size_t> g_heap_now{0}, g_heap_peak{0};
constexpr std::size_t kHeader = 16;  // keeps max_align_t alignment

void* counted_alloc(std::size_t n) {
  void* raw = std::malloc(n + kHeader);
  if (!raw) throw std::bad_alloc();
  *static_cast<std::size_t*>(raw) = n;
  const std::size_t now = g_heap_now.fetch_add(n, std::memory_order_relaxed) + n;
  std::size_t peak = g_heap_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_heap_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
  return static_cast<char*>(raw) + kHeader;
}

void counted_free(void* p) noexcept {
  if (!p) return;
  void* raw = static_cast<char*>(p) - kHeader;
  g_heap_now.fetch_sub(*static_cast<std::size_t*>(raw), std::memory_order_relaxed);
  std::free(raw);
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  counted_free(p);
}
void operator delete[](void* p) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_free(p);
}

namespace {

double mb(double bytes) {
  return bytes / (1024.0 * 1024.0);
}

double rss_peak_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * 1024.0;
}

// The process's peak resident set since the last `reset_vm_hwm()` (/proc/self/status VmHWM),
// or getrusage's lifetime peak where /proc is not available.
double vm_hwm_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;
  return rss_peak_bytes();
}

// Resets VmHWM to the current resident set (Linux ≥ 4.0: writing 5 to clear_refs), so that the
// peak read afterwards belongs to what ran in between, not to earlier benchmarks.
void reset_vm_hwm() {
  std::ofstream("/proc/self/clear_refs") << "5";
}

// A random model built straight into MdpData (no builder), so building it needs no temporary
// copy: S states, `actions` actions each, `successors` distinct random successors per row,
// rewards uniform in [0, 1].
mdp::Mdp random_model(mdp::StateIndex S, int actions, int successors, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  mdp::MdpData d;
  d.state_names.resize(static_cast<std::size_t>(S));
  for (mdp::StateIndex s = 0; s < S; ++s) d.state_names[s] = "s" + std::to_string(s);
  for (int a = 0; a < actions; ++a) d.action_names.push_back("a" + std::to_string(a));
  const auto rows = static_cast<std::size_t>(S) * static_cast<std::size_t>(actions);
  const auto nnz = rows * static_cast<std::size_t>(successors);
  d.state_rows.reserve(static_cast<std::size_t>(S) + 1);
  d.row_action.reserve(rows);
  d.row_nonzeros.reserve(rows + 1);
  d.next_state.reserve(nnz);
  d.probability.reserve(nnz);
  d.reward.reserve(nnz);
  d.state_rows.push_back(0);
  d.row_nonzeros.push_back(0);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<mdp::StateIndex> succ;
  for (mdp::StateIndex s = 0; s < S; ++s) {
    for (int a = 0; a < actions; ++a) {
      succ.clear();
      while (succ.size() < static_cast<std::size_t>(successors)) {
        const auto t = static_cast<mdp::StateIndex>(rng() % static_cast<std::uint64_t>(S));
        if (std::find(succ.begin(), succ.end(), t) == succ.end()) succ.push_back(t);
      }
      std::sort(succ.begin(), succ.end());
      double total = 0.0;
      const auto first = d.probability.size();
      for (auto t : succ) {
        d.next_state.push_back(t);
        const double w = uniform() + 1e-3;
        d.probability.push_back(w);
        d.reward.push_back(uniform());
        total += w;
      }
      for (auto j = first; j < d.probability.size(); ++j) d.probability[j] /= total;
      d.row_action.push_back(a);
      d.row_nonzeros.push_back(static_cast<mdp::NonzeroIndex>(d.next_state.size()));
    }
    d.state_rows.push_back(static_cast<mdp::RowIndex>(d.row_action.size()));
  }
  d.discount = 0.95;
  d.name = "random";
  return mdp::Mdp(std::move(d));
}

double model_bytes(const mdp::Mdp& m) {
  double names = 0;
  for (const auto& n : m.state_names())
    names += static_cast<double>(sizeof(std::string) + (n.size() > 15 ? n.size() : 0));
  return static_cast<double>(m.num_nonzeros()) * (4 + 8 + 8) +  // successor, p, R
         static_cast<double>(m.num_rows()) * (4 + 8 + 8) +      // action, offset, r
         static_cast<double>(m.num_states()) * 8 + names;       // row offsets, names
}

const mdp::Mdp& cached_model(mdp::StateIndex S) {
  static std::map<mdp::StateIndex, std::unique_ptr<mdp::Mdp>> cache;
  auto& slot = cache[S];
  if (!slot) slot = std::make_unique<mdp::Mdp>(random_model(S, 4, 3, 2024));
  return *slot;
}

// Solves `m` by `method` once per iteration and reports time, iterations and memory.
// `rss_during_MB` is the peak resident set of the process while the solver ran (VmHWM reset
// just before it), which includes the model itself and anything else resident at the time.
void report_solve(benchmark::State& state, const mdp::Mdp& m, const char* method) {
  mdp::SolveOptions o;
  o.epsilon = 1e-6;
  o.record_trace = false;
  const mdp::SolveMethod solve_method = mdp::parse_solve_method(method);
  mdp::Solution sol;
  double solver_peak = 0, rss_during = 0;
  for (auto _ : state) {
    const std::size_t before = g_heap_now.load();
    g_heap_peak.store(before);
    reset_vm_hwm();
    sol = mdp::solve(m, solve_method, o);
    rss_during = std::max(rss_during, vm_hwm_bytes());
    solver_peak = std::max(solver_peak, static_cast<double>(g_heap_peak.load() - before));
    benchmark::DoNotOptimize(sol.value.data());
  }
  const double model = model_bytes(m);
  state.counters["states"] = m.num_states();
  state.counters["nonzeros"] = static_cast<double>(m.num_nonzeros());
  state.counters["iterations"] = static_cast<double>(sol.iterations);
  state.counters["error_bound"] = sol.error_bound;
  state.counters["model_MB"] = mb(model);
  state.counters["solver_peak_MB"] = mb(solver_peak);
  state.counters["rss_during_MB"] = mb(rss_during);
  state.counters["bytes_per_nonzero"] =
      (model + solver_peak) / static_cast<double>(m.num_nonzeros());
  state.counters["solver_bytes_per_nonzero"] = solver_peak / static_cast<double>(m.num_nonzeros());
  state.SetLabel(!sol.evaluation_method
                     ? std::string(method)
                     : std::string(method) + ", " + mdp::to_string(*sol.evaluation_method) +
                           " evaluation");
}

void BM_Solve(benchmark::State& state, const char* method) {
  report_solve(state, cached_model(static_cast<mdp::StateIndex>(state.range(0))), method);
}

// pymdptoolbox's forest-management problem at scale (PI and MPI on 10⁴ … 10⁶ states).
const mdp::Mdp& forest_model(long long states) {
  static std::map<long long, std::unique_ptr<mdp::Mdp>> cache;
  auto& slot = cache[states];
  if (!slot) {
    mdp::problems::ForestParams p;
    p.states = states;
    p.gamma = 0.95;
    slot = std::make_unique<mdp::Mdp>(mdp::problems::forest(p));
  }
  return *slot;
}

void BM_SolveForest(benchmark::State& state, const char* method) {
  report_solve(state, forest_model(state.range(0)), method);
}

// An open n×n slippery gridworld in the map format (problems/gridworld.hpp): start at the top
// left, goal at the bottom right, −1 per move, a move slips to each perpendicular direction
// with probability 1/10, γ = 0.99.
const mdp::Mdp& slippery_grid(int n) {
  static std::map<int, std::unique_ptr<mdp::Mdp>> cache;
  auto& slot = cache[n];
  if (!slot) {
    std::ostringstream text;
    text << "gamma = 0.99\nstep = -1\nslip = 1/5\n";
    for (int r = 0; r < n; ++r) {
      std::string row(static_cast<std::size_t>(n), '.');
      if (r == 0) row.front() = 'S';
      if (r == n - 1) row.back() = 'G';
      text << row << '\n';
    }
    const std::string map = text.str();
    slot = std::make_unique<mdp::Mdp>(
        mdp::problems::gridworld(mdp::problems::parse_grid_map(map, "slippery grid")).mdp);
  }
  return *slot;
}

void BM_SolveGrid(benchmark::State& state, const char* method) {
  report_solve(state, slippery_grid(static_cast<int>(state.range(0))), method);
}

// The headline: 10⁶ states, by VI and by PI (one run each: they take seconds).
BENCHMARK_CAPTURE(BM_Solve, vi, "vi")->Arg(1'000'000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Solve, pi, "pi")->Arg(1'000'000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Solve, mpi, "mpi")->Arg(1'000'000)->Iterations(1)->Unit(benchmark::kSecond);
// Every method at 10⁴ states (Gauss–Seidel is sequential), and LP at 10³: on a random graph
// the simplex basis factorises densely (Clp falls back to LAPACK dgetrf), so 10⁴ states already
// take many minutes.
BENCHMARK_CAPTURE(BM_Solve, vi, "vi")->Arg(10'000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, gs, "gs")->Arg(10'000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, pi, "pi")->Arg(10'000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, mpi, "mpi")->Arg(10'000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, lp, "lp")->Arg(1'000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, pi, "pi")->Arg(1'000)->Unit(benchmark::kMillisecond);

// The end-to-end cases of docs/performance.md: PI and MPI on the forest at 10⁴, 10⁵, 10⁶ states and
// on a 1000×1000 slippery gridworld (10⁶ states, 4 actions, 3 successors).
BENCHMARK_CAPTURE(BM_SolveForest, pi, "pi")
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SolveForest, mpi, "mpi")
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SolveGrid, pi, "pi")->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SolveGrid, mpi, "mpi")->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);
// LP (Clp) on the forest up to the size that still solves in under a minute: the dual simplex
// needs about one pivot per state and each costs O(states), so time grows as states² (measured:
// 10³ states 0.07 s, 10⁴ states 5 s, 3·10⁴ about 45 s of CPU; 10⁵ would take minutes). The
// random model's LP is in the list above (10³ states).
BENCHMARK_CAPTURE(BM_SolveForest, lp, "lp")
    ->Arg(1'000)
    ->Arg(10'000)
    ->Arg(30'000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
