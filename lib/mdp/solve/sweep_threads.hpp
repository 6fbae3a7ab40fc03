#pragma once
/// @file
/// The run-time choice between a serial and a parallel sweep (issue 18, item 5a).
///
/// Why at run time: on a quiet 2-core machine two threads halve a Jacobi sweep from about 10⁴
/// states up; on the same machine shared with other sessions an OpenMP team waits at every
/// barrier for a descheduled thread, and two threads lost at every size up to 10⁶ states
/// (docs/performance.md, "When a second thread pays"). No constant threshold serves both, so
/// the solvers time their own sweeps: below a static floor (`kParallelWork`, where a parallel
/// region never pays) they stay serial; above it they time the first sweeps alternately
/// serial and parallel, keep the faster, and re-check from time to time because the load on a
/// shared machine changes. Every parallel loop of the sweeps writes disjoint outputs or
/// reduces with min/max, so the choice changes the time and never a bit of the result.

#include <cstdint>
#include <string>

namespace mdp {

/// How a solver's sweeps use the OpenMP team.
enum class SweepThreads {
  /// Serial below `kParallelWork`; above it, whichever of serial and parallel the solver
  /// measures faster (`AdaptiveSweeps`).
  automatic,
  /// Always one thread.
  serial,
  /// Always the whole OpenMP team, whatever the model's size (tests, benchmarks).
  parallel
};

/// The name of a choice: "automatic", "serial" or "parallel".
std::string to_string(SweepThreads threads);

/// What the choice of serial or parallel sweeps did during one solve.
struct SweepThreadsReport {
  /// What was asked for.
  SweepThreads requested = SweepThreads::automatic;
  /// The size of the OpenMP team a parallel sweep used.
  int threads = 1;
  /// Whether the choice was made from timed sweeps (automatic, above the floor, 2+ threads).
  bool measured = false;
  /// Whether the sweeps were parallel at the end of the solve.
  bool parallel = false;
  /// Sweeps run in parallel.
  std::int64_t parallel_sweeps = 0;
  /// Sweeps run on one thread.
  std::int64_t serial_sweeps = 0;
  /// How many times the choice was measured (the first time, and every re-check).
  std::int64_t measurements = 0;
  /// How many times a re-check changed the choice.
  std::int64_t switches = 0;
  /// The fastest serial sweep timed, in seconds (0 if none was timed).
  double best_serial_seconds = 0.0;
  /// The fastest parallel sweep timed, in seconds (0 if none was timed).
  double best_parallel_seconds = 0.0;
  /// Whether the sweeps started parallel because the team fitted on idle cores
  /// (`cores_idle_for`), rather than serial.
  bool started_parallel = false;
};

/// Whether a team of `threads` threads would find idle cores now: the machine's runnable tasks
/// other than this process's own threads, plus the team, fit on the online cores. Read from
/// /proc (Linux); false where that cannot be read. An instantaneous sample, so only a hint for
/// where `AdaptiveSweeps` starts: its timings decide what it keeps.
bool cores_idle_for(int threads);

/// One line for output: "parallel (2 threads), measured", "serial, measured", "serial (below the
/// parallel floor)", "parallel (2 threads), forced", ...
std::string describe(const SweepThreadsReport& report);

/// Decides, sweep by sweep, whether the next sweep of a solve runs in parallel, from the times
/// of the sweeps already done. Usage: `bool p = a.parallel(); <sweep with p>; a.record(t);`.
///
/// The rule (automatic, work ≥ `kParallelWork`, a team of 2+ threads):
/// - *Start*: serial, unless the solver found the cores idle (`cores_idle_for`, an instant
///   reading of the machine's runnable tasks): then parallel, and once the parallel sweeps have
///   taken 0.02 s — or at once when a parallel sweep of 1 ms or more takes twice the best one,
///   the sign of a descheduled thread — one or two serial sweeps are timed against their mean,
///   and the rule goes on as below. Without that start, a solve shorter than the first probe's
///   delay stayed serial on a quiet machine too, 1.6–1.9× slower than parallel at 10³–10⁵
///   states (docs/performance.md).
/// - *First probe*: sweeps run serial until they have taken 0.08 s (20 scheduler slices of
///   4 ms: a parallel sweep under load can cost one, so a lost probe costs ≤ ~5 %); then up to
///   `kSamples` parallel sweeps run back to back (one when it is clearly, 2×, slower) and their
///   median is compared with the serial mean so far. Parallel wins only by 5 % (one thread
///   never waits for another). The median, not the minimum: under load the one parallel sweep
///   that found the second core free is not the usual one. A solve shorter than the probe
///   delay stays serial.
/// - *Steady*: the chosen mode runs. A re-check times the other mode again (one sample, or
///   two when the first is not clearly worse) against the chosen mode's mean since the last,
///   after `interval` sweeps: at least 64, doubling (up to 4096) while re-checks confirm the
///   choice, and large enough that re-checking costs at most 2 % of the time when the other
///   mode is slower by what it measured. A re-check also happens early when the load moved
///   the way that could change the answer: four serial sweeps in a row under half their
///   reference time (the load went away), or parallel sweeps costing on average (stalls
///   included) more than a serial one measured (the second thread is being descheduled).
class AdaptiveSweeps {
 public:
  /// Best-of samples per mode in a measurement.
  static constexpr int kSamples = 3;

  /// For sweeps of `work` memory operations (rows + nonzeros), as asked by `mode`, with a team
  /// of `threads` threads (0: `omp_get_max_threads()`). `start_parallel` (automatic mode): start
  /// with parallel sweeps and time serial later (see *Start* above), and measure from the lower
  /// floor `kIdleParallelWork` — what a solver does when `cores_idle_for` its team.
  AdaptiveSweeps(std::int64_t work, SweepThreads mode, int threads = 0,
                 bool start_parallel = false);

  /// Whether the next sweep runs in parallel.
  bool parallel() const noexcept { return next_parallel_; }
  /// Records the wall time of the sweep just run with `parallel()`, and decides the next.
  void record(double seconds);
  /// What happened so far.
  const SweepThreadsReport& report() const noexcept { return report_; }

 private:
  void start_recheck();
  void decide();
  /// Whether the first measurement is due after a sweep of `seconds` (steady state, none yet).
  bool first_probe_due(double seconds, double best_parallel_before) const;
  SweepThreadsReport report_;
  bool adaptive_ = false;
  bool next_parallel_ = false;
  bool measuring_ = false;
  bool chosen_parallel_ = false;
  // The median of the current measurement's samples of `mode` (0: serial, 1: parallel).
  double typical(int mode) const;
  // The current measurement's sample times and their number per mode.
  double sample_[2][kSamples + 1] = {};
  int samples_[2] = {0, 0};
  // Steady state: the chosen mode's reference time, sweeps since the last measurement, the
  // re-check interval, and how many of the last sweeps were out of [ref/2, 2 ref] in a row.
  double reference_ = 0.0;
  std::int64_t since_ = 0;
  std::int64_t interval_ = 64;
  std::int64_t base_interval_ = 64;
  int drift_ = 0;
  // The other mode's median at the last measurement, and the chosen mode's total time since.
  double other_reference_ = 0.0;
  double window_ = 0.0;
};

}  // namespace mdp
