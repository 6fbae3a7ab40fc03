#include "mdp/problems/pendulum_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "mdp/model/error.hpp"

namespace mdp::problems {

namespace {

constexpr double kPi = std::numbers::pi;

std::string force_name(double f) {
  char buf[48];
  if (f == std::round(f) && std::abs(f) < 1e15)
    std::snprintf(buf, sizeof buf, "F%.0f", f);
  else
    std::snprintf(buf, sizeof buf, "F%g", f);
  std::string s = buf;
  std::replace(s.begin(), s.end(), '.', 'p');
  std::replace(s.begin(), s.end(), '+', 'p');  // an exponent such as 1e+20
  return s;
}

// Floor of x clamped to [0, n-1] (for clipping a coordinate onto a grid).
int clamp_index(double x, int n) noexcept {
  const double f = std::floor(x);
  if (!(f >= 0.0)) return 0;  // also catches NaN
  if (f >= n - 1) return n - 1;
  return static_cast<int>(f);
}

}  // namespace

std::string to_string(BalanceReward r) {
  switch (r) {
    case BalanceReward::quad:
      return "quad";
    case BalanceReward::lspi:
      return "lspi";
    case BalanceReward::goal:
      return "goal";
  }
  return "?";
}

BalanceReward parse_balance_reward(const std::string& name) {
  if (name == "quad") return BalanceReward::quad;
  if (name == "lspi") return BalanceReward::lspi;
  if (name == "goal") return BalanceReward::goal;
  throw InvalidArgument("unknown balance reward '" + name + "' (choices: quad, lspi, goal)");
}

PendulumTask PendulumTask::balance() {
  return {};
}

PendulumTask PendulumTask::swingup() {
  PendulumTask t;
  t.kind = PendulumTaskKind::swingup;
  t.episode_steps = 200;
  return t;
}

std::string PendulumTask::name() const {
  return kind == PendulumTaskKind::balance ? "pendulum-balance" : "pendulum-swingup";
}

void PendulumTask::validate() const {
  simulator.validate();
  auto bad = [&](const std::string& what) { throw InvalidArgument(name() + ": " + what); };
  if (forces.empty()) bad("needs at least one force");
  for (double f : forces)
    if (!std::isfinite(f)) bad("every force must be finite");
  for (std::size_t i = 0; i < forces.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (forces[i] == forces[j]) bad("force " + force_name(forces[i]) + " is listed twice");
  if (!(gamma > 0.0 && gamma < 1.0)) bad("the discount must be in (0, 1)");
  if (episode_steps < 1) bad("episodes need at least one step");
  if (kind == PendulumTaskKind::balance) {
    if (angle_cells < 1 || angle_cells % 2 == 0 || angle_cells > 100001)
      bad("the number of angle cells must be odd (a cell centred on upright), got " +
          std::to_string(angle_cells));
    if (velocity_cells < 1 || velocity_cells % 2 == 0 || velocity_cells > 100001)
      bad("the number of velocity cells must be odd (a cell centred on 0), got " +
          std::to_string(velocity_cells));
    if (static_cast<long long>(angle_cells) * velocity_cells > 50'000'000)
      bad("the grid is too large");
    if (!(velocity_limit > 0.0)) bad("the velocity limit must be positive");
    if (!(start_half_width >= 0.0 && start_half_width < kPi / 2))
      bad("the start half-width must be in [0, pi/2)");
  } else {
    if (angle_cells < 2 || angle_cells > 10'000'000)
      bad("the number of angle cells must be at least 2, got " + std::to_string(angle_cells));
    if (!(swing_velocity_max > 0.0)) bad("the sampled velocity range must be positive");
    if (!(upright_angle > 0.0)) bad("the upright tolerance must be positive");
  }
}

StateIndex PendulumTask::num_states() const noexcept {
  return kind == PendulumTaskKind::balance ? angle_cells * velocity_cells + 1 : 2 * angle_cells;
}

StateIndex PendulumTask::fail_state() const noexcept {
  return kind == PendulumTaskKind::balance ? angle_cells * velocity_cells : -1;
}

bool PendulumTask::failed(PendulumState x) const noexcept {
  return kind == PendulumTaskKind::balance && !(std::abs(x.theta) < kPi / 2);
}

StateIndex PendulumTask::cell_of(PendulumState x) const noexcept {
  if (kind == PendulumTaskKind::swingup) {
    // Signed index j = round(θ/h) on the wrapped angle, then j mod n: the modulo also absorbs
    // a rounding of −π/h to −n/2 − 1/2 or so, which lands on the same boundary cell.
    const double h = 2.0 * kPi / angle_cells;
    const double jf = std::floor(wrap_angle(x.theta) / h + 0.5);
    // A non-finite angle (only a broken plant produces one) maps to the hanging cell rather
    // than into undefined behaviour.
    const auto j = std::isfinite(jf) ? static_cast<long long>(jf) : angle_cells / 2;
    const long long n = angle_cells;
    const auto idx = static_cast<StateIndex>(((j % n) + n) % n);
    return 2 * idx + (x.omega >= 0.0 ? 1 : 0);
  }
  if (failed(x)) return fail_state();
  const double ht = kPi / angle_cells, hw = 2.0 * velocity_limit / velocity_cells;
  const int i = clamp_index((x.theta + kPi / 2) / ht, angle_cells);
  const int j = clamp_index((x.omega + velocity_limit) / hw, velocity_cells);
  return i * velocity_cells + j;
}

StateIndex PendulumTask::model_cell_of(PendulumState x) const noexcept {
  if (kind == PendulumTaskKind::balance && velocity_limit_fails &&
      !(std::abs(x.omega) <= velocity_limit))
    return fail_state();
  return cell_of(x);
}

double PendulumTask::reward(PendulumState next, StateIndex next_cell) const noexcept {
  if (kind == PendulumTaskKind::swingup) return -std::abs(wrap_angle(next.theta));
  const bool fail = next_cell == fail_state();
  switch (balance_reward) {
    case BalanceReward::quad: {
      if (fail) return -1.0 / (1.0 - gamma);
      const double q = next.theta / (kPi / 2);
      return -q * q;
    }
    case BalanceReward::lspi:
      return fail ? -1.0 : 0.0;
    case BalanceReward::goal: {
      if (fail) return -1.0 / (1.0 - gamma);
      const StateIndex centre = (angle_cells / 2) * velocity_cells + velocity_cells / 2;
      return next_cell == centre ? 0.0 : -1.0;
    }
  }
  return 0.0;
}

PendulumState PendulumTask::sample_in_cell(StateIndex cell, Rng& rng) const noexcept {
  if (kind == PendulumTaskKind::swingup) {
    const double h = 2.0 * kPi / angle_cells;
    const int idx = cell / 2;
    const int j = idx <= angle_cells / 2 ? idx : idx - angle_cells;
    const double theta = wrap_angle(h * (j + rng.uniform() - 0.5));
    // ω ≥ 0 cell: [0, vmax); ω < 0 cell: [−vmax, 0), i.e. −vmax·(1 − u) with u ∈ [0, 1).
    const double omega = cell % 2 == 1 ? swing_velocity_max * rng.uniform()
                                       : -swing_velocity_max * (1.0 - rng.uniform());
    return {theta, omega};
  }
  const int i = cell / velocity_cells, j = cell % velocity_cells;
  const double ht = kPi / angle_cells, hw = 2.0 * velocity_limit / velocity_cells;
  const double theta = -kPi / 2 + ht * (i + rng.uniform());
  const double omega = -velocity_limit + hw * (j + rng.uniform());
  return {theta, omega};
}

PendulumState PendulumTask::sample_start(Rng& rng) const noexcept {
  if (kind == PendulumTaskKind::swingup) return {kPi, 0.0};
  const double theta = rng.uniform(-start_half_width, start_half_width);
  const double omega = rng.uniform(-start_half_width, start_half_width);
  return {theta, omega};
}

PendulumState PendulumTask::cell_centre(StateIndex cell) const noexcept {
  if (kind == PendulumTaskKind::swingup) {
    const int idx = cell / 2;
    const int j = idx <= angle_cells / 2 ? idx : idx - angle_cells;
    return {j * 2.0 * kPi / angle_cells, (cell % 2 == 1 ? 0.5 : -0.5) * swing_velocity_max};
  }
  if (cell == fail_state()) return {kPi / 2, 0.0};
  const int i = cell / velocity_cells, j = cell % velocity_cells;
  const double ht = kPi / angle_cells, hw = 2.0 * velocity_limit / velocity_cells;
  return {-kPi / 2 + ht * (i + 0.5), -velocity_limit + hw * (j + 0.5)};
}

std::vector<std::string> PendulumTask::state_names() const {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(num_states()));
  if (kind == PendulumTaskKind::swingup) {
    for (int idx = 0; idx < angle_cells; ++idx) {
      const int j = idx <= angle_cells / 2 ? idx : idx - angle_cells;
      names.push_back("th" + std::to_string(j) + "_wneg");
      names.push_back("th" + std::to_string(j) + "_wpos");
    }
    return names;
  }
  for (int i = 0; i < angle_cells; ++i)
    for (int j = 0; j < velocity_cells; ++j)
      names.push_back("th" + std::to_string(i - angle_cells / 2) + "_w" +
                      std::to_string(j - velocity_cells / 2));
  names.push_back("FAIL");
  return names;
}

std::vector<std::string> PendulumTask::action_names() const {
  std::vector<std::string> names;
  for (double f : forces) names.push_back(force_name(f));
  return names;
}

ModelSpace PendulumTask::model_space() const {
  std::vector<StateIndex> terminal;
  if (fail_state() >= 0) terminal.push_back(fail_state());
  ModelSpace sp = ModelSpace::uniform(state_names(), action_names(), terminal);
  sp.discount = gamma;
  sp.name = name() + " (learned model)";
  sp.start.assign(static_cast<std::size_t>(num_states()), 0.0);
  if (kind == PendulumTaskKind::swingup) {
    sp.start[static_cast<std::size_t>(cell_of({kPi, 0.0}))] = 1.0;
  } else {
    // The start box [−w, w]² overlaps a few cells: weight each by its overlap area.
    const double w = start_half_width;
    if (w == 0.0) {
      sp.start[static_cast<std::size_t>(cell_of({0.0, 0.0}))] = 1.0;
    } else {
      const double ht = kPi / angle_cells, hw = 2.0 * velocity_limit / velocity_cells;
      double total = 0.0;
      for (int i = 0; i < angle_cells; ++i) {
        const double lo = -kPi / 2 + ht * i, hi = lo + ht;
        const double ot = std::max(0.0, std::min(hi, w) - std::max(lo, -w));
        if (ot == 0.0) continue;
        for (int j = 0; j < velocity_cells; ++j) {
          const double wl = -velocity_limit + hw * j, wh = wl + hw;
          // Velocities beyond the grid are clipped into the edge cells.
          const double a = j == 0 ? -w : std::max(wl, -w);
          const double b = j == velocity_cells - 1 ? w : std::min(wh, w);
          const double ow = std::max(0.0, b - a);
          sp.start[static_cast<std::size_t>(i * velocity_cells + j)] += ot * ow;
          total += ot * ow;
        }
      }
      for (double& p : sp.start) p /= total;
    }
  }
  return sp;
}

}  // namespace mdp::problems
