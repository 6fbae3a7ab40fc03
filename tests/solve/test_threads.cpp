// Results do not depend on the number of threads: the parallel loops write disjoint outputs,
// reduce with min/max, or sum in fixed blocks.

#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "mdp/solve/parallel.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/solve/sweep_threads.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

TEST_CASE("solutions are bit-for-bit the same with one thread and with several",
          "[solve][threads]") {
  // Large enough that the sweeps (>= 2^17 rows + nonzeros) and the vector loops and dot
  // products of BiCGSTAB (>= 2^18 entries) all run in parallel.
  mdptest::RandomMdpSpec spec;
  spec.states = 270'000;
  spec.max_actions = 2;
  spec.vary_actions = false;
  spec.successors = 2;
  spec.discount = 0.9;
  spec.seed = 11;
  const Mdp m = mdptest::random_mdp(spec);
  const int saved = omp_get_max_threads();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    SolveOptions o;
    o.epsilon = 1e-3;
    o.record_trace = false;
    std::vector<Solution> out;
    out.push_back(solve(m, SolveMethod::value_iteration, o));
    EvaluationOptions eo;
    eo.method = EvaluationMethod::iterative;
    eo.tolerance = 1e-6;
    Evaluation ev = evaluate_policy(m, uniform_policy(m), eo);
    return std::make_pair(out, ev);
  };
  const auto one = run(1);
  const auto several = run(std::max(2, saved));
  omp_set_num_threads(saved);
  for (std::size_t i = 0; i < one.first.size(); ++i) {
    INFO(to_string(one.first[i].method));
    CHECK(one.first[i].value == several.first[i].value);
    CHECK(one.first[i].policy == several.first[i].policy);
    CHECK(one.first[i].error_bound == several.first[i].error_bound);
    CHECK(one.first[i].iterations == several.first[i].iterations);
  }
  CHECK(one.second.value == several.second.value);
  CHECK(one.second.iterations == several.second.iterations);
  CHECK(one.second.method == EvaluationMethod::iterative);
}

TEST_CASE("blocked sweeps are bit-for-bit the same with one thread and with several",
          "[solve][threads][blocked]") {
  // The blocked layout (solve/blocked_sweep.hpp) with blocks small enough that this model has
  // 10 column blocks and 40 row blocks, so that both threads take many; 1.6·10⁵ nonzeros and
  // 8·10⁴ rows put its sweeps over the parallel threshold.
  mdptest::RandomMdpSpec spec;
  spec.states = 40'000;
  spec.max_actions = 2;
  spec.vary_actions = false;
  spec.successors = 2;
  spec.discount = 0.9;
  spec.seed = 12;
  const Mdp m = mdptest::random_mdp(spec);
  SweepBlocking blocks;
  blocks.layout = SweepLayout::blocked;
  blocks.column_block = 1 << 12;
  blocks.row_block = 1 << 11;
  const int saved = omp_get_max_threads();
  auto run = [&](int threads, const SweepBlocking& b) {
    omp_set_num_threads(threads);
    SolveOptions o;
    o.epsilon = 1e-3;
    o.record_trace = false;
    o.sweep = b;
    EvaluationOptions eo;
    eo.method = EvaluationMethod::iterative;
    eo.tolerance = 1e-6;
    eo.sweep = b;
    return std::make_pair(solve(m, SolveMethod::value_iteration, o),
                          evaluate_policy(m, uniform_policy(m), eo));
  };
  SweepBlocking unblocked;
  unblocked.layout = SweepLayout::unblocked;
  const auto plain = run(1, unblocked);
  const auto one = run(1, blocks);
  const auto several = run(std::max(2, saved), blocks);
  omp_set_num_threads(saved);
  CHECK(one.first.value == several.first.value);
  CHECK(one.first.policy == several.first.policy);
  CHECK(one.first.error_bound == several.first.error_bound);
  CHECK(one.first.iterations == several.first.iterations);
  CHECK(one.second.value == several.second.value);
  CHECK(one.second.iterations == several.second.iterations);

  // Blocked against unblocked: successors are increasing in every row, so the blocked order of
  // each row's terms is the model's and the bits agree. In any case both are certified, so they
  // must agree within the sum of their bounds — the bound's rounding term (bounds.hpp) charges
  // γ_n Σ|terms| per row, which holds for any summation order.
  CHECK(one.first.value == plain.first.value);
  CHECK(one.first.iterations == plain.first.iterations);
  double worst = 0.0;
  for (std::size_t s = 0; s < plain.first.value.size(); ++s)
    worst = std::max(worst, std::abs(one.first.value[s] - plain.first.value[s]));
  CHECK(worst <= one.first.error_bound + plain.first.error_bound);
  CHECK(one.second.value == plain.second.value);
  CHECK(one.second.iterations == plain.second.iterations);
}

TEST_CASE("value iteration gives the same bits serial, parallel and measured, on any team",
          "[solve][threads][sweep_threads]") {
  // 2.2·10⁴ states × 2 actions × 2 successors: 1.3·10⁵ rows + nonzeros, just over the parallel
  // floor (kParallelWork), so the automatic choice times its sweeps instead of staying serial.
  mdptest::RandomMdpSpec spec;
  spec.states = 22'000;
  spec.max_actions = 2;
  spec.vary_actions = false;
  spec.successors = 2;
  spec.discount = 0.9;
  spec.seed = 13;
  const Mdp m = mdptest::random_mdp(spec);
  REQUIRE(m.num_rows() + m.num_nonzeros() >= kParallelWork);
  const int saved = omp_get_max_threads();
  auto run = [&](int threads, SweepThreads mode) {
    omp_set_num_threads(threads);
    SolveOptions o;
    o.epsilon = 1e-6;
    o.record_trace = false;
    o.threads = mode;
    return solve(m, SolveMethod::value_iteration, o);
  };
  const Solution reference = run(1, SweepThreads::serial);
  for (int threads : {1, std::max(2, saved)})
    for (SweepThreads mode :
         {SweepThreads::automatic, SweepThreads::serial, SweepThreads::parallel}) {
      INFO(threads << " threads, " << to_string(mode));
      const Solution s = run(threads, mode);
      CHECK(s.value == reference.value);
      CHECK(s.lower == reference.lower);
      CHECK(s.upper == reference.upper);
      CHECK(s.policy == reference.policy);
      CHECK(s.error_bound == reference.error_bound);
      CHECK(s.iterations == reference.iterations);
      REQUIRE(s.sweep_threads.has_value());
      const SweepThreadsReport& r = *s.sweep_threads;
      CHECK(r.requested == mode);
      CHECK(r.serial_sweeps + r.parallel_sweeps == s.iterations);
      if (mode == SweepThreads::serial) CHECK(r.parallel_sweeps == 0);
      if (mode == SweepThreads::parallel) CHECK(r.serial_sweeps == 0);
      // Timed only when there is a second thread to measure.
      CHECK(r.measured == (mode == SweepThreads::automatic && threads >= 2));
    }
  omp_set_num_threads(saved);
}

TEST_CASE("the sweep-thread rule follows the times it is given",
          "[solve][threads][sweep_threads]") {
  // Synthetic times (no clock): the rule's decisions, not the machine's speed, are under test.
  const std::int64_t work = kParallelWork * 8;
  SECTION("below the floor, or with one thread, it never measures") {
    AdaptiveSweeps small(kParallelWork - 1, SweepThreads::automatic, 2);
    AdaptiveSweeps alone(work, SweepThreads::automatic, 1);
    for (int i = 0; i < 100; ++i) {
      CHECK_FALSE(small.parallel());
      CHECK_FALSE(alone.parallel());
      small.record(1.0);
      alone.record(1.0);
    }
    CHECK_FALSE(small.report().measured);
    CHECK(describe(small.report()) == "serial (below the parallel floor)");
    CHECK(describe(alone.report()) == "serial (one thread available)");
  }
  SECTION("it keeps the faster mode, and switches when the load changes") {
    // Times in powers of two, so that the sums the rule compares are exact.
    AdaptiveSweeps a(work, SweepThreads::automatic, 2);
    auto sweep = [&](double serial, double parallel) {
      a.record(a.parallel() ? parallel : serial);
    };
    const double s = 1.0 / 32, p = 1.0 / 64;
    // Serial until the serial sweeps have taken 0.08 s (3 × 1/32 s), then parallel probes.
    sweep(s, p);
    sweep(s, p);
    CHECK_FALSE(a.parallel());
    sweep(s, p);
    CHECK(a.parallel());
    // Three parallel probes, each twice as fast but not "clearly" (2×) against the serial mean:
    // parallel wins.
    for (int i = 0; i < 3; ++i) sweep(s, p);
    CHECK(a.parallel());
    CHECK(a.report().measurements == 1);
    CHECK(a.report().parallel_sweeps == 3);
    // 64 sweeps later serial is re-checked once (clearly slower) and parallel stays.
    for (int i = 0; i < 64; ++i) sweep(s, p);
    CHECK_FALSE(a.parallel());
    sweep(s, p);
    CHECK(a.parallel());
    CHECK(a.report().measurements == 2);
    CHECK(a.report().serial_sweeps == 4);
    CHECK(a.report().switches == 0);
    // The second thread stops being free: a parallel sweep takes 10×. After 8 of them their
    // mean exceeds the serial time measured, serial is re-checked (two samples) and wins.
    for (int i = 0; i < 10; ++i) sweep(s, 10 * p);
    CHECK_FALSE(a.parallel());
    CHECK(a.report().switches == 1);
    CHECK(describe(a.report()) == "serial, measured, 1 switches");
    // Parallel lost 1/8 s a sweep against 1/32 s serial sweeps: the next re-check is spaced
    // for a cost of at most 2 %, (1/8) / (0.02 / 32) = 200 sweeps later, and takes one sample.
    const auto before = a.report().parallel_sweeps;
    for (int i = 0; i < 199; ++i) sweep(s, 10 * p);
    CHECK(a.report().parallel_sweeps == before);
    sweep(s, 10 * p);
    CHECK(a.parallel());
    sweep(s, 10 * p);
    CHECK_FALSE(a.parallel());
    CHECK(a.report().parallel_sweeps == before + 1);
  }
  SECTION("started parallel on idle cores, serial is timed after 0.02 s or a stall") {
    // Powers of two again: 41 parallel sweeps of 1/2048 s are the first to reach 0.02 s.
    const double p = 1.0 / 2048, s = 1.0 / 1024;
    AdaptiveSweeps a(work, SweepThreads::automatic, 2, true);
    int n = 0;
    while (a.parallel() && n < 100) a.record(p), ++n;
    CHECK(n == 41);
    // The probe: one serial sweep, clearly (2×) slower than the parallel mean: parallel stays.
    a.record(s);
    CHECK(a.parallel());
    CHECK(a.report().measurements == 1);
    CHECK(a.report().serial_sweeps == 1);
    CHECK(a.report().started_parallel);
    CHECK(describe(a.report()) ==
          "parallel (2 threads), measured (started parallel: the cores were idle)");
    // A wrong hint: the third parallel sweep waits 8 ms for a descheduled thread (over twice
    // the best, and over 1 ms), so serial is timed at once, twice, and kept.
    const double q = 1.0 / 512;
    AdaptiveSweeps b(work, SweepThreads::automatic, 2, true);
    b.record(q);
    b.record(q);
    CHECK(b.parallel());
    b.record(4 * q);
    CHECK_FALSE(b.parallel());
    b.record(q);
    CHECK_FALSE(b.parallel());
    b.record(q);
    CHECK_FALSE(b.parallel());
    CHECK(b.report().serial_sweeps == 2);
    CHECK(b.report().parallel_sweeps == 3);
    // On idle cores the floor is kIdleParallelWork; below it the hint is ignored.
    AdaptiveSweeps mid(kParallelWork - 1, SweepThreads::automatic, 2, true);
    CHECK(mid.parallel());
    AdaptiveSweeps small(kIdleParallelWork - 1, SweepThreads::automatic, 2, true);
    CHECK_FALSE(small.parallel());
    CHECK_FALSE(small.report().started_parallel);
  }
  SECTION("a team larger than the machine never finds idle cores") {
    CHECK_FALSE(cores_idle_for(1 << 20));
  }
  SECTION("close times go to serial") {
    AdaptiveSweeps a(work, SweepThreads::automatic, 2);
    for (int i = 0; i < 6; ++i) a.record(a.parallel() ? 0.031 : 1.0 / 32);
    CHECK_FALSE(a.parallel());
    CHECK(a.report().serial_sweeps == 3);
    CHECK(a.report().parallel_sweeps == 3);
    CHECK(a.report().measurements == 1);
  }
}
