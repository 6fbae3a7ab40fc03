// The pendulum tasks' discretisations: cell mapping at the edges (θ = ±π, ω = 0, horizontal,
// the velocity limit), sampling inside cells, the start distribution and the rewards.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <regex>

#include "mdp/model/error.hpp"
#include "mdp/problems/pendulum_task.hpp"

using namespace mdp::problems;
constexpr double kPi = std::numbers::pi;

namespace {

// The swing-up angle index of a cell (the state index is 2·idx + sign).
int angle_index(const PendulumTask& t, PendulumState x) {
  return t.cell_of(x) / 2;
}

}  // namespace

TEST_CASE("swingup cells at the angle boundaries", "[problems][pendulum]") {
  const PendulumTask t = PendulumTask::swingup();
  const double h = 2 * kPi / 63;  // 0.0997 rad
  CHECK(t.num_states() == 126);
  // Cell 0 is upright ± h/2 (0.0499 rad), half-open [−h/2, h/2).
  CHECK(angle_index(t, {0.0, 0.0}) == 0);
  CHECK(angle_index(t, {0.0498, 0.0}) == 0);
  CHECK(angle_index(t, {-0.0498, 0.0}) == 0);
  CHECK(angle_index(t, {0.0500, 0.0}) == 1);
  CHECK(angle_index(t, {-0.0500, 0.0}) == 62);  // cell −1
  // π lies on the boundary of cells +31 and −31 (index 32); both ±π fall in cell −31, and
  // the neighbourhood on each side goes to its own cell.
  CHECK(angle_index(t, {kPi, 0.0}) == 32);
  CHECK(angle_index(t, {-kPi, 0.0}) == 32);
  CHECK(angle_index(t, {3 * kPi, 0.0}) == 32);
  CHECK(angle_index(t, {kPi - 1e-9, 0.0}) == 31);
  CHECK(angle_index(t, {-kPi + 1e-9, 0.0}) == 32);
  CHECK(angle_index(t, {kPi + 1e-9, 0.0}) == 32);
  CHECK(angle_index(t, {30.5 * h + 1e-9, 0.0}) == 31);
  CHECK(angle_index(t, {30.5 * h - 1e-9, 0.0}) == 30);
  // Angles outside [−π, π) wrap.
  CHECK(angle_index(t, {2 * kPi + 0.3, 0.0}) == angle_index(t, {0.3, 0.0}));
  CHECK(angle_index(t, {-4 * kPi - 0.3, 0.0}) == angle_index(t, {-0.3, 0.0}));
  // Every angle index is in range, even at the floating-point edges of the boundary.
  for (double th : {kPi, -kPi, std::nextafter(kPi, 0.0), std::nextafter(-kPi, 0.0),
                    std::nextafter(kPi, 4.0), std::nextafter(-kPi, -4.0)}) {
    const int i = angle_index(t, {th, 0.0});
    REQUIRE((i == 31 || i == 32));
  }
  // Names say which cell is which.
  const auto names = t.state_names();
  CHECK(names[t.cell_of({0.0, 1.0})] == "th0_wpos");
  CHECK(names[t.cell_of({kPi, 0.0})] == "th-31_wpos");
  CHECK(names[t.cell_of({kPi - 1e-9, -1.0})] == "th31_wneg");
  CHECK(names[t.cell_of({-0.3, -1.0})] == "th-3_wneg");
}

TEST_CASE("swingup cells by the sign of the velocity", "[problems][pendulum]") {
  const PendulumTask t = PendulumTask::swingup();
  // ω ≥ 0 → the "pos" cell (index 1 of the pair); ω < 0 → "neg"; −0.0 counts as ≥ 0.
  CHECK(t.cell_of({0.2, 0.0}) % 2 == 1);
  CHECK(t.cell_of({0.2, -0.0}) % 2 == 1);
  CHECK(t.cell_of({0.2, 1e-300}) % 2 == 1);
  CHECK(t.cell_of({0.2, -1e-300}) % 2 == 0);
  CHECK(t.cell_of({0.2, -8.0}) % 2 == 0);
  CHECK(t.cell_of({0.2, 1e6}) % 2 == 1);
  const auto c = t.cell_of({std::nan(""), std::nan("")});
  CHECK((c >= 0 && c < t.num_states()));
}

TEST_CASE("balance cells at horizontal and at the velocity limit", "[problems][pendulum]") {
  const PendulumTask t = PendulumTask::balance();
  const auto names = t.state_names();
  const double h = kPi / 63;  // 0.0499 rad
  CHECK(t.num_states() == 63 * 21 + 1);
  CHECK(t.fail_state() == 1323);
  CHECK(names[t.fail_state()] == "FAIL");
  // The centre cell is (0, 0) ± half a cell.
  CHECK(names[t.cell_of({0.0, 0.0})] == "th0_w0");
  CHECK(names[t.cell_of({0.49 * h, 0.09})] == "th0_w0");
  CHECK(names[t.cell_of({0.51 * h, 0.0})] == "th1_w0");
  CHECK(names[t.cell_of({-0.51 * h, -0.1})] == "th-1_w-1");
  // |θ| ≥ π/2 fails, just inside does not.
  CHECK(t.cell_of({kPi / 2, 0.0}) == t.fail_state());
  CHECK(t.cell_of({-kPi / 2, 0.0}) == t.fail_state());
  CHECK(t.cell_of({2.0, 0.0}) == t.fail_state());
  CHECK(names[t.cell_of({std::nextafter(kPi / 2, 0.0), 0.0})] == "th31_w0");
  CHECK(names[t.cell_of({std::nextafter(-kPi / 2, 0.0), 0.0})] == "th-31_w0");
  // On the simulator the velocity is clipped for the lookup; in the model beyond ±2 is FAIL.
  CHECK(names[t.cell_of({0.0, 2.5})] == "th0_w10");
  CHECK(names[t.cell_of({0.0, -30.0})] == "th0_w-10");
  CHECK(names[t.cell_of({0.0, 2.0})] == "th0_w10");
  CHECK(t.model_cell_of({0.0, 2.5}) == t.fail_state());
  CHECK(t.model_cell_of({0.0, -2.0001}) == t.fail_state());
  CHECK(names[t.model_cell_of({0.0, 2.0})] == "th0_w10");
  CHECK(names[t.model_cell_of({0.0, -2.0})] == "th0_w-10");
  PendulumTask lenient = t;
  lenient.velocity_limit_fails = false;
  CHECK(names[lenient.model_cell_of({0.0, 2.5})] == "th0_w10");
  // NaN is a failure, never an out-of-range index.
  CHECK(t.cell_of({std::nan(""), 0.0}) == t.fail_state());
  const auto c = t.cell_of({0.0, std::nan("")});
  CHECK((c >= 0 && c < t.num_states()));
}

TEST_CASE("pendulum cells contain the states sampled in them", "[problems][pendulum]") {
  for (const PendulumTask& t : {PendulumTask::balance(), PendulumTask::swingup()}) {
    mdp::Rng rng(7, 0);
    for (mdp::StateIndex c = 0; c < t.num_states(); ++c) {
      if (c == t.fail_state()) continue;
      for (int k = 0; k < 20; ++k) {
        const PendulumState x = t.sample_in_cell(c, rng);
        REQUIRE(t.cell_of(x) == c);
        if (t.kind == PendulumTaskKind::swingup) {
          REQUIRE(std::abs(x.omega) <= t.swing_velocity_max);
        }
      }
      REQUIRE(t.cell_of(t.cell_centre(c)) == c);
    }
  }
}

TEST_CASE("pendulum model spaces have Cassandra-safe names and a start distribution",
          "[problems][pendulum]") {
  const std::regex name_re("[A-Za-z][A-Za-z0-9_-]*");
  for (const PendulumTask& t : {PendulumTask::balance(), PendulumTask::swingup()}) {
    const mdp::ModelSpace sp = t.model_space();
    REQUIRE(sp.state_names.size() == static_cast<std::size_t>(t.num_states()));
    for (const auto& n : sp.state_names) REQUIRE(std::regex_match(n, name_re));
    for (const auto& n : sp.action_names) REQUIRE(std::regex_match(n, name_re));
    CHECK(sp.action_names == std::vector<std::string>{"F-50", "F-10", "F0", "F10", "F50"});
    double sum = 0.0;
    for (double p : sp.start) sum += p;
    CHECK(sum == Approx(1.0));
    if (t.fail_state() >= 0) CHECK(sp.actions[t.fail_state()].empty());
  }
  // Balance: the start box U(−0.2, 0.2)² covers 9 angle cells (±0.2/0.0499 → ±4.5 cells,
  // hence −4..4) and 3 velocity cells (±0.2/0.19 → −1..1); the centre cell's share is its area
  // fraction (h_θ · h_ω) / 0.4².
  const PendulumTask b = PendulumTask::balance();
  const auto sp = b.model_space();
  int support = 0;
  for (double p : sp.start) support += p > 0 ? 1 : 0;
  CHECK(support == 9 * 3);
  const double centre_share = (kPi / 63) * (4.0 / 21) / (0.4 * 0.4);
  CHECK(sp.start[b.cell_of({0.0, 0.0})] == Approx(centre_share));
  // Swing-up: all mass on the hanging cell.
  const PendulumTask s = PendulumTask::swingup();
  CHECK(s.model_space().start[s.cell_of({kPi, 0.0})] == 1.0);
}

TEST_CASE("pendulum rewards", "[problems][pendulum]") {
  PendulumTask b = PendulumTask::balance();
  const auto fail = b.fail_state();
  CHECK(b.reward({0.0, 0.0}, b.cell_of({0.0, 0.0})) == 0.0);
  CHECK(b.reward({kPi / 4, 0.0}, b.cell_of({kPi / 4, 0.0})) == Approx(-0.25));
  CHECK(b.reward({2.0, 0.0}, fail) == Approx(-100.0));  // −1/(1−γ), γ = 0.99
  b.balance_reward = BalanceReward::lspi;
  CHECK(b.reward({kPi / 4, 0.0}, b.cell_of({kPi / 4, 0.0})) == 0.0);
  CHECK(b.reward({2.0, 0.0}, fail) == -1.0);
  b.balance_reward = BalanceReward::goal;
  CHECK(b.reward({0.0, 0.0}, b.cell_of({0.0, 0.0})) == 0.0);
  CHECK(b.reward({0.1, 0.0}, b.cell_of({0.1, 0.0})) == -1.0);
  CHECK(b.reward({2.0, 0.0}, fail) == Approx(-100.0));
  const PendulumTask s = PendulumTask::swingup();
  CHECK(s.reward({kPi, 0.0}, 0) == Approx(-kPi));
  CHECK(s.reward({-0.5, 0.0}, 0) == Approx(-0.5));
  CHECK(s.reward({2 * kPi + 0.5, 0.0}, 0) == Approx(-0.5));
}

TEST_CASE("pendulum task validation names the bad field", "[problems][pendulum]") {
  PendulumTask b = PendulumTask::balance();
  b.angle_cells = 62;
  CHECK_THROWS_WITH(b.validate(), Catch::Contains("odd"));
  b = PendulumTask::balance();
  b.forces = {10.0, 10.0};
  CHECK_THROWS_WITH(b.validate(), Catch::Contains("twice"));
  b = PendulumTask::balance();
  b.simulator.plant.l = 0.0;
  CHECK_THROWS_AS(b.validate(), mdp::InvalidArgument);
  b = PendulumTask::balance();
  b.gamma = 1.0;
  CHECK_THROWS_WITH(b.validate(), Catch::Contains("discount"));
  PendulumTask s = PendulumTask::swingup();
  s.angle_cells = 62;  // any count of at least 2 works for the swing-up's circle
  CHECK_NOTHROW(s.validate());
  CHECK(s.cell_of({kPi, 0.0}) / 2 == 31);  // 62 cells: π/h = 31 exactly
}
