#include "mdp/solve/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/solve/parallel.hpp"

namespace mdp {

namespace {

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;

}  // namespace

BackupExtremes backup_extremes(const double* v, const double* w, std::size_t S) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, mad = 0.0, maw = 0.0;
#pragma omp parallel for schedule(static) reduction(min   \
                                                    : lo) \
    reduction(max                                         \
              : hi, mad, maw) if (S >= static_cast <std::size_t>(kParallelVector))
  for (std::size_t s = 0; s < S; ++s) {
    const double d = w[s] - v[s];
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    mad = std::max(mad, std::abs(d));
    maw = std::max(maw, std::abs(w[s]));
  }
  return {lo, hi, mad, maw};
}

namespace {

BackupExtremes extremes(const std::vector<double>& v, const std::vector<double>& w) {
  return backup_extremes(v.data(), w.data(), v.size());
}

// The computed Δ̂ = fl(ŵ − v) with ŵ = Tv + e, |e| ≤ ρ, is within ρ + u|Δ̂| of the true Δ; so the
// true bounds are the computed ones widened by ρ(1 + γ/(1−γ)) = ρ/(1−γ), by γ/(1−γ) u max|Δ̂|,
// and by the few roundings of forming w + c·Δ (8u of the magnitudes involved).
double slack(double gamma, double rho, const BackupExtremes& x) {
  const double c = gamma / (1.0 - gamma);
  return rho / (1.0 - gamma) + c * kUnit * x.max_abs_delta +
         8.0 * kUnit * (x.max_abs_w + c * x.max_abs_delta);
}

}  // namespace

double backup_rounding(const Mdp& m, const std::vector<double>& v) {
  NonzeroIndex longest = 0;
  for (RowIndex k = 0; k < m.num_rows(); ++k)
    longest = std::max(longest, m.nz_end(k) - m.nz_begin(k));
  double rmax = 0.0, vmax = 0.0;
  for (double r : m.expected_rewards()) rmax = std::max(rmax, std::abs(r));
  for (double x : v) vmax = std::max(vmax, std::abs(x));
  return backup_rounding_bound(longest, rmax, m.discount(), vmax);
}

double backup_rounding_bound(NonzeroIndex longest_row, double max_abs_reward, double gamma,
                             double max_abs_value) {
  return 1.01 * static_cast<double>(longest_row + 3) * kUnit *
         (max_abs_reward + gamma * max_abs_value);
}

MacqueenShifts macqueen_shifts(double gamma, double rho, const BackupExtremes& x) {
  const double c = gamma / (1.0 - gamma);
  const double sl = slack(gamma, rho, x);
  return {c * x.lo - sl, c * x.hi + sl, c * (x.lo + x.hi) / 2.0, c * (x.hi - x.lo) / 2.0 + sl, sl};
}

double macqueen_half_width(const Mdp& m, const std::vector<double>& v, const std::vector<double>& w,
                           double rho, double* rounding) {
  const MacqueenShifts sh = macqueen_shifts(m.discount(), rho, extremes(v, w));
  if (rounding) *rounding = sh.slack;
  return sh.half_width;
}

double macqueen_certificate(const Mdp& m, const std::vector<double>& v,
                            const std::vector<double>& w, double rho, Solution& sol) {
  const MacqueenShifts sh = macqueen_shifts(m.discount(), rho, extremes(v, w));
  const std::size_t S = v.size();
  sol.value.resize(S);
  sol.lower.resize(S);
  sol.upper.resize(S);
  for (std::size_t s = 0; s < S; ++s) {
    if (m.is_terminal(static_cast<StateIndex>(s))) {
      sol.value[s] = sol.lower[s] = sol.upper[s] = 0.0;
      continue;
    }
    sol.lower[s] = w[s] + sh.lower_shift;
    sol.upper[s] = w[s] + sh.upper_shift;
    sol.value[s] = w[s] + sh.value_shift;
  }
  sol.error_bound = sh.half_width;
  return sol.error_bound;
}

}  // namespace mdp
