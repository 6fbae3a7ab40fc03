// Bounded least squares with NLopt against closed forms: linear regression (estimate and
// standard errors), an exponential decay, and the errors it must report.

#include <catch2/catch.hpp>

#include <cmath>

#include "mdp/model/error.hpp"
#include "mdp/sysid/least_squares.hpp"
#include "mdp/util/random.hpp"

using namespace mdp;

TEST_CASE("least squares matches the closed form of linear regression", "[sysid][least-squares]") {
  // y_i = 2 + 0.5 t_i + noise, i = 0..49. The ordinary least-squares solution and its
  // standard errors have closed forms (e.g. Seber & Lee, Linear Regression Analysis, §3.1):
  //   b = Sxy/Sxx, a = ȳ − b t̄, s² = RSS/(n−2), se(b) = s/√Sxx, se(a) = s √(1/n + t̄²/Sxx).
  const int n = 50;
  std::vector<double> t(n), y(n);
  Rng rng(1, 0);
  for (int i = 0; i < n; ++i) {
    t[i] = 0.2 * i;
    y[i] = 2.0 + 0.5 * t[i] + 0.3 * rng.normal();
  }
  double tm = 0, ym = 0;
  for (int i = 0; i < n; ++i) tm += t[i] / n, ym += y[i] / n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) sxx += (t[i] - tm) * (t[i] - tm), sxy += (t[i] - tm) * (y[i] - ym);
  const double b = sxy / sxx, a = ym - b * tm;
  double rss = 0;
  for (int i = 0; i < n; ++i) rss += (y[i] - a - b * t[i]) * (y[i] - a - b * t[i]);
  const double s = std::sqrt(rss / (n - 2));
  const double se_b = s / std::sqrt(sxx), se_a = s * std::sqrt(1.0 / n + tm * tm / sxx);

  LeastSquaresProblem p;
  p.names = {"a", "b"};
  p.initial = {0.0, 0.0};
  p.lower = {-10.0, -10.0};
  p.upper = {10.0, 10.0};
  p.num_residuals = n;
  p.residuals = [&](std::span<const double> th, std::span<double> r) {
    for (int i = 0; i < n; ++i) r[i] = y[i] - th[0] - th[1] * t[i];
  };
  for (const char* algo : {"LN_BOBYQA", "LD_LBFGS", "LN_NELDERMEAD"}) {
    LeastSquaresOptions o;
    o.algorithm = algo;
    const auto fit = fit_least_squares(p, o);
    INFO(algo << " " << fit.status << " after " << fit.evaluations);
    CHECK(fit.theta[0] == Approx(a).epsilon(1e-5));
    CHECK(fit.theta[1] == Approx(b).epsilon(1e-5));
    CHECK(fit.cost == Approx(0.5 * rss).epsilon(1e-8));
    CHECK(fit.rms == Approx(std::sqrt(rss / n)).epsilon(1e-6));
    // The Jacobian of a linear model is exact under central differences.
    CHECK(fit.standard_errors[0] == Approx(se_a).epsilon(1e-4));
    CHECK(fit.standard_errors[1] == Approx(se_b).epsilon(1e-4));
    // corr(a, b) = −t̄ / sqrt(t̄² + Sxx/n).
    CHECK(fit.correlation[1] == Approx(-tm / std::sqrt(tm * tm + sxx / n)).epsilon(1e-4));
    CHECK(fit.correlation[0] == Approx(1.0));
    CHECK(fit.evaluations > 0);
  }
}

TEST_CASE("least squares recovers an exponential decay exactly from noise-free data",
          "[sysid][least-squares]") {
  LeastSquaresProblem p;
  p.names = {"amplitude", "rate"};
  p.initial = {1.0, 1.0};
  p.lower = {0.0, 0.01};
  p.upper = {10.0, 10.0};
  p.num_residuals = 30;
  p.residuals = [](std::span<const double> th, std::span<double> r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double t = 0.1 * static_cast<double>(i);
      r[i] = 3.0 * std::exp(-0.7 * t) - th[0] * std::exp(-th[1] * t);
    }
  };
  const auto fit = fit_least_squares(p);
  CHECK(fit.theta[0] == Approx(3.0).epsilon(1e-7));
  CHECK(fit.theta[1] == Approx(0.7).epsilon(1e-7));
  CHECK(fit.cost < 1e-14);
}

TEST_CASE("least squares respects its bounds", "[sysid][least-squares]") {
  // The unconstrained optimum x = 5 is outside [0, 2]: the fit stops at the bound.
  LeastSquaresProblem p;
  p.names = {"x"};
  p.initial = {1.0};
  p.lower = {0.0};
  p.upper = {2.0};
  p.num_residuals = 1;
  p.residuals = [](std::span<const double> th, std::span<double> r) { r[0] = th[0] - 5.0; };
  CHECK(fit_least_squares(p).theta[0] == Approx(2.0));
}

TEST_CASE("least squares reports bad problems", "[sysid][least-squares]") {
  LeastSquaresProblem p;
  p.names = {"x"};
  p.initial = {3.0};
  p.lower = {0.0};
  p.upper = {2.0};
  p.num_residuals = 1;
  p.residuals = [](std::span<const double> th, std::span<double> r) { r[0] = th[0]; };
  CHECK_THROWS_WITH(fit_least_squares(p), Catch::Contains("outside its bounds"));
  p.initial = {1.0};
  LeastSquaresOptions o;
  o.algorithm = "NO_SUCH_METHOD";
  CHECK_THROWS_WITH(fit_least_squares(p, o), Catch::Contains("unknown NLopt algorithm"));
  p.num_residuals = 0;
  CHECK_THROWS_AS(fit_least_squares(p), InvalidArgument);
  p.num_residuals = 1;
  p.residuals = [](std::span<const double>, std::span<double> r) { r[0] = std::nan(""); };
  CHECK_THROWS_WITH(fit_least_squares(p), Catch::Contains("not finite"));
}
