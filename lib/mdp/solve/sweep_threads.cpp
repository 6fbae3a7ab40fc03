#include "mdp/solve/sweep_threads.hpp"

#include <omp.h>

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "mdp/solve/parallel.hpp"

namespace mdp {

namespace {

// A re-check should cost at most this fraction of the time spent in the chosen mode.
constexpr double kRecheckBudget = 0.02;
// The longest interval between re-checks that confirms the choice (in sweeps).
constexpr std::int64_t kMaxBaseInterval = 4096;
// A mode is "clearly" slower when its best time is this factor above the other's.
constexpr double kClearFactor = 2.0;
// A parallel sweep on a loaded machine can cost a whole scheduler time slice (2-thread sweeps of
// 10²–10³ states took 12 ms on average at load 5.5, docs/performance.md): the first parallel
// sweep is tried only once the serial sweeps have taken 20 times a 4 ms slice, so that a probe
// lost to a stall costs at most about 5 % of the solve.
constexpr double kFirstProbeSeconds = 0.08;
// Started parallel (the cores were idle), serial is first timed once the parallel sweeps have
// taken this long (a solve shorter than that stays parallel: on idle cores it is the faster
// mode from 10^2 states up, and timing serial would cost it more than it could find) ...
constexpr double kFirstSerialProbeSeconds = 0.02;
// ... or as soon as a parallel sweep of at least a millisecond takes twice the best one so far:
// the sign of a second thread that was descheduled (the cores were not idle after all).
constexpr double kStallSeconds = 0.001;

// Switching needs the other mode faster by this margin (hysteresis against noise; within it
// either choice is as good).
constexpr double kSwitchMargin = 0.95;

}  // namespace

std::string to_string(SweepThreads threads) {
  switch (threads) {
    case SweepThreads::automatic:
      return "automatic";
    case SweepThreads::serial:
      return "serial";
    case SweepThreads::parallel:
      return "parallel";
  }
  return "automatic";
}

std::string describe(const SweepThreadsReport& r) {
  std::string s = r.parallel ? "parallel (" + std::to_string(r.threads) + " threads)" : "serial";
  if (r.requested != SweepThreads::automatic)
    s += ", forced";
  else if (r.measured)
    s += r.started_parallel ? ", measured (started parallel: the cores were idle)" : ", measured";
  else if (r.threads < 2)
    s += " (one thread available)";
  else
    s += " (below the parallel floor)";
  if (r.switches > 0) s += ", " + std::to_string(r.switches) + " switches";
  return s;
}

namespace {

// Reads a small /proc file into `buf` (NUL-terminated); false if it cannot be read. Plain
// system calls: this runs at the start of every solve above the idle floor.
bool read_small(const char* path, char* buf, std::size_t size) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const ssize_t n = ::read(fd, buf, size - 1);
  ::close(fd);
  if (n <= 0) return false;
  buf[n] = '\0';
  return true;
}

// Runnable tasks of the whole machine now (the numerator of /proc/loadavg's fourth field, the
// kernel's nr_running), or -1 when unknown.
int machine_running_tasks() {
  char buf[128];
  if (!read_small("/proc/loadavg", buf, sizeof buf)) return -1;
  double load[3];
  int running = -1, total = 0;
  if (std::sscanf(buf, "%lf %lf %lf %d/%d", &load[0], &load[1], &load[2], &running, &total) != 5)
    return -1;
  return running;
}

// Threads of this process that are running or runnable now (state R), the caller included, or
// -1 when unknown.
int own_running_threads() {
  DIR* dir = ::opendir("/proc/self/task");
  if (!dir) return -1;
  int n = 0;
  while (const dirent* e = ::readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    char path[300], buf[512];
    std::snprintf(path, sizeof path, "/proc/self/task/%s/stat", e->d_name);
    if (!read_small(path, buf, sizeof buf)) continue;
    // "tid (comm) S ...": the state follows the last ')' (comm may hold spaces and parentheses).
    const char* close = std::strrchr(buf, ')');
    if (close && close[1] == ' ' && close[2] == 'R') ++n;
  }
  ::closedir(dir);
  return std::max(n, 1);
}

}  // namespace

bool cores_idle_for(int threads) {
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const int running = machine_running_tasks(), own = own_running_threads();
  if (cores <= 0 || running < 0 || own < 0) return false;
  // What else is runnable: the machine's count less this process's (an OpenMP worker still
  // spinning after the last parallel region is ours, not load). One reading: repeated readings
  // within a solve's start gave the same count, and a wrong answer costs about one scheduler
  // time slice before the first serial probe (kStallSeconds).
  const int others = std::max(0, running - own);
  return others + threads <= cores;
}

AdaptiveSweeps::AdaptiveSweeps(std::int64_t work, SweepThreads mode, int threads,
                               bool start_parallel) {
  report_.requested = mode;
  report_.threads = threads > 0 ? threads : omp_get_max_threads();
  switch (mode) {
    case SweepThreads::serial:
      next_parallel_ = false;
      break;
    case SweepThreads::parallel:
      next_parallel_ = true;
      break;
    case SweepThreads::automatic:
      adaptive_ = report_.threads >= 2 &&
                  (work >= kParallelWork || (start_parallel && work >= kIdleParallelWork));
      report_.measured = adaptive_;
      interval_ = std::numeric_limits<std::int64_t>::max();  // the first probe is timed
      if (adaptive_ && start_parallel) {
        // The team fits on idle cores: start parallel; serial is timed once the parallel sweeps
        // took kFirstSerialProbeSeconds, or at the first stall (first_probe_due).
        chosen_parallel_ = next_parallel_ = true;
        report_.started_parallel = true;
      }
      break;
  }
  report_.parallel = next_parallel_;
}

void AdaptiveSweeps::start_recheck() {
  const int chosen = chosen_parallel_ ? 1 : 0;
  measuring_ = true;
  samples_[0] = samples_[1] = 0;
  // The chosen mode is represented by the mean of its sweeps since the last measurement: what
  // the solve actually paid under the current load, stalls included.
  sample_[chosen][samples_[chosen]++] = since_ > 0 ? window_ / static_cast<double>(since_) : 0.0;
  next_parallel_ = !chosen_parallel_;
  ++report_.measurements;
}

double AdaptiveSweeps::typical(int mode) const {
  // The median of the samples: one outlier (the cold first sweep, a time slice lost to another
  // process) moves it less than the mean, and unlike the minimum it does not take the one
  // parallel sweep that found the second core free for the usual case under load.
  double x[kSamples + 1];
  const int n = samples_[mode];
  for (int i = 0; i < n; ++i) {  // insertion sort of at most kSamples + 1 times
    int j = i;
    for (; j > 0 && x[j - 1] > sample_[mode][i]; --j) x[j] = x[j - 1];
    x[j] = sample_[mode][i];
  }
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

void AdaptiveSweeps::record(double seconds) {
  const int mode = next_parallel_ ? 1 : 0;
  const double best_parallel_before = report_.best_parallel_seconds;
  if (next_parallel_) {
    ++report_.parallel_sweeps;
    if (report_.best_parallel_seconds == 0.0 || seconds < report_.best_parallel_seconds)
      report_.best_parallel_seconds = seconds;
  } else {
    ++report_.serial_sweeps;
    if (report_.best_serial_seconds == 0.0 || seconds < report_.best_serial_seconds)
      report_.best_serial_seconds = seconds;
  }
  if (!adaptive_) return;

  if (measuring_) {
    sample_[mode][samples_[mode]++] = seconds;
    const int other = chosen_parallel_ ? 0 : 1;
    const bool clear = typical(other) >= kClearFactor * typical(1 - other);
    if (samples_[other] >= (other == 1 ? kSamples : 2) || clear) decide();
    return;
  }

  // Steady: the chosen mode runs. A change of load that could change the answer shows as
  // serial sweeps getting much faster (the load went away: a second core may be free now), or
  // as parallel sweeps costing on average more than a serial one did (the second thread is
  // being descheduled: an occasional wait of a whole time slice counts in the mean, not in a
  // median). The opposite drifts only make the chosen mode better, and are not re-checked.
  ++since_;
  window_ += seconds;
  drift_ = !chosen_parallel_ && seconds < 0.5 * reference_ ? drift_ + 1 : 0;
  // (Before the first measurement there is no serial time to compare with.)
  const bool stalls = chosen_parallel_ && report_.measurements > 0 && since_ >= 8 &&
                      window_ / static_cast<double>(since_) > other_reference_;
  if ((drift_ >= 4 && since_ >= 8) || stalls) {
    base_interval_ = 64;
    start_recheck();
  } else if (since_ >= interval_ ||
             (report_.measurements == 0 && first_probe_due(seconds, best_parallel_before))) {
    start_recheck();
  }
}

bool AdaptiveSweeps::first_probe_due(double seconds, double best_parallel_before) const {
  if (!chosen_parallel_) return window_ >= kFirstProbeSeconds;
  const bool stall = seconds >= kStallSeconds && best_parallel_before > 0.0 &&
                     seconds > kClearFactor * best_parallel_before;
  return window_ >= kFirstSerialProbeSeconds || stall;
}

void AdaptiveSweeps::decide() {
  const int current = chosen_parallel_ ? 1 : 0;
  const double t[2] = {typical(0), typical(1)};
  const int other = 1 - current;
  // Ties (within the margin) keep the current mode; the first time that is serial.
  const bool parallel = t[other] < kSwitchMargin * t[current] ? other == 1 : current == 1;
  if (report_.measurements == 1) {
    base_interval_ = 64;
  } else if (parallel != chosen_parallel_) {
    ++report_.switches;
    base_interval_ = 64;
  } else {
    base_interval_ = std::min(2 * base_interval_, kMaxBaseInterval);
  }
  chosen_parallel_ = parallel;
  const int chosen = parallel ? 1 : 0;
  reference_ = t[chosen];
  other_reference_ = t[1 - chosen];
  // A re-check runs the other mode once or twice; space them so that what they lose (at the
  // times just measured) is at most kRecheckBudget of the time in between.
  const double loss = std::max(0.0, t[1 - chosen] - reference_);
  const double samples = t[1 - chosen] >= kClearFactor * reference_ ? 1.0 : 2.0;
  const double spacing = reference_ > 0.0 ? samples * loss / (kRecheckBudget * reference_) : 0.0;
  interval_ = std::max<std::int64_t>(base_interval_,
                                     static_cast<std::int64_t>(std::min(std::ceil(spacing), 1e9)));
  measuring_ = false;
  since_ = 0;
  drift_ = 0;
  window_ = 0.0;
  next_parallel_ = parallel;
  report_.parallel = parallel;
}

}  // namespace mdp
