// The tour through the lab layer alone (no CLI): its sections, its data, its text and stopping.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "mdp/lab/tour.hpp"

namespace {

// V* of the recycling robot (S&B Example 3.3, the defaults α 0.9, β 0.6, r_search 2, r_wait 1,
// rescue −3, γ 0.9), by enumerating its six deterministic policies and solving each 2×2 system
// (I − γP)v = r by Cramer's rule; V* is their state-wise maximum.
std::array<double, 2> recycling_robot_v_star() {
  const double a = 0.9, b = 0.6, rs = 2.0, rw = 1.0, rr = -3.0, g = 0.9;
  std::array<double, 2> best{-1e300, -1e300};
  for (int hi = 0; hi < 2; ++hi)      // high: search, wait
    for (int lo = 0; lo < 3; ++lo) {  // low: search, wait, recharge
      // Rows: P(high | ·), P(low | ·) and the expected reward of each state's action.
      const double p_hh = hi == 0 ? a : 1.0, p_hl = 1.0 - p_hh, r_h = hi == 0 ? rs : rw;
      const double p_lh = lo == 0 ? 1.0 - b : lo == 1 ? 0.0 : 1.0, p_ll = 1.0 - p_lh;
      const double r_l = lo == 0 ? (1.0 - b) * rr + b * rs : lo == 1 ? rw : 0.0;
      const double m11 = 1 - g * p_hh, m12 = -g * p_hl, m21 = -g * p_lh, m22 = 1 - g * p_ll;
      const double det = m11 * m22 - m12 * m21;
      const double vh = (r_h * m22 - m12 * r_l) / det, vl = (m11 * r_l - m21 * r_h) / det;
      best[0] = std::max(best[0], vh);
      best[1] = std::max(best[1], vl);
    }
  return best;
}

}  // namespace

TEST_CASE("the quick tour runs through the lab layer and reports the exact V*", "[lab][tour]") {
  mdp::lab::TourOptions o;
  o.quick = true;
  o.threads = 2;
  std::string text;
  const auto r = mdp::lab::run_tour(o, {}, [&](const std::string& t) { text += t; });
  REQUIRE_FALSE(r.partial);
  const auto& sections = r.json.at("sections");
  REQUIRE(sections.size() == 4);
  CHECK(sections[0].at("id") == "recycling-robot");
  CHECK(sections[1].at("id") == "gridworld");
  CHECK(sections[2].at("id") == "cliff-walk");
  // The robot's exact solution against the enumeration, within its certified bound.
  const auto& exact = sections[0].at("comparison").at("exact");
  const double bound = exact.at("error_bound").get<double>();
  const auto v_star = recycling_robot_v_star();
  CHECK(std::abs(exact.at("v")[0].get<double>() - v_star[0]) <= bound + 1e-9);
  CHECK(std::abs(exact.at("v")[1].get<double>() - v_star[1]) <= bound + 1e-9);
  // The text came through the sink, section by section, with the closing line.
  CHECK(text.find("1 · The recycling robot") != std::string::npos);
  CHECK(text.find("3 · The cliff walk") != std::string::npos);
  CHECK(text.find("Tour done in") != std::string::npos);
  CHECK(text.find("\033[") == std::string::npos);  // no colour unless the style asks for it
}

TEST_CASE("the tour stops when its progress callback says so, and says it is partial",
          "[lab][tour]") {
  mdp::lab::TourOptions o;
  o.quick = true;
  // Stop at the first report: whichever section it comes from is the last one, and partial.
  const auto r = mdp::lab::run_tour(
      o, [](const std::string&, const std::string&, std::int64_t, std::int64_t) { return false; });
  CHECK(r.partial);
  CHECK(r.json.at("partial") == true);
  const auto& sections = r.json.at("sections");
  REQUIRE_FALSE(sections.empty());
  const auto& last = sections.back();
  const bool last_partial = last.contains("comparison")
                                ? last.at("comparison").at("partial") == true
                                : last.at("partial") == true;
  CHECK(last_partial);
  for (std::size_t i = 0; i + 1 < sections.size(); ++i)
    CHECK(sections[i].at("comparison").at("partial") == false);
}
