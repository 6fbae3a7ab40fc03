// Numerical edge cases, each with its expected behaviour: solved with an honest bound,
// or refused with a clear message — never a crash, a hang or a silently wrong value.

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "mdp/io/cassandra.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/solver.hpp"

using namespace mdp;

namespace {

// Two states: 'stay' keeps the state with reward r, 'swap' moves to the other with reward 0.
// With r = (r0, r1), r1 > r0 >= 0: V(1) = r1 / (1 - g), V(0) = g V(1) when swapping is better.
Mdp stay_or_swap(double gamma, double r0, double r1) {
  MdpBuilder b;
  b.add_state("a");
  b.add_state("b");
  const auto stay = b.add_action("stay"), swap = b.add_action("swap");
  b.add_transition(0, stay, 0, 1.0, r0);
  b.add_transition(1, stay, 1, 1.0, r1);
  b.add_transition(0, swap, 1, 1.0, 0.0);
  b.add_transition(1, swap, 0, 1.0, 0.0);
  b.set_discount(gamma);
  return b.build();
}

const std::vector<SolveMethod> kMethods = solver_methods();

}  // namespace

TEST_CASE("discount 0.9999 solves with every method within the bound", "[solve][edge]") {
  const double g = 0.9999;
  const Mdp m = stay_or_swap(g, 0.5, 1.0);
  const double v1 = 1.0 / (1.0 - g), v0 = std::max(0.5 / (1.0 - g), g * v1);
  for (const auto& method : kMethods) {
    INFO(to_string(method));
    SolveOptions o;
    o.epsilon = 1e-6;
    const Solution s = solve(m, method, o);
    // The reference is a closed form; its own rounding (a few ulp of 1e4) is far below 1e-9.
    CHECK(std::abs(s.value[0] - v0) <= s.error_bound + 1e-9);
    CHECK(std::abs(s.value[1] - v1) <= s.error_bound + 1e-9);
    CHECK(s.error_bound <= 1e-6);
  }
}

TEST_CASE("discount 1 - 1e-9: policy iteration solves and value iteration says why it cannot",
          "[solve][edge]") {
  const double g = 1.0 - 1e-9;
  const Mdp m = stay_or_swap(g, 0.0, 1.0);
  // Values are about 1e9 and the system's condition number is 1/(1-g) = 1e9, so rounding
  // alone can move them by hundreds: an absolute epsilon of 1e-6 cannot be certified, and the
  // solver says so instead of pretending.
  REQUIRE_THROWS_WITH(solve(m, SolveMethod::policy_iteration),
                      Catch::Contains("below what double precision can certify"));
  SolveOptions loose;
  loose.epsilon = 1e4;  // a relative accuracy of 1e-5
  const Solution s = solve(m, SolveMethod::policy_iteration, loose);
  const double v1 = 1.0 / (1.0 - g);
  CHECK(std::abs(s.value[1] - v1) <= s.error_bound + 1e-6 * v1);
  CHECK(s.error_bound <= 1e4);
  CHECK(m.row_action_name(s.policy[0]) == "swap");
  // Plain value iteration would need about 1e9 * ln(1/eps) sweeps to converge, but here every
  // state's increment becomes the same after two sweeps, so the MacQueen bounds close at once:
  // value iteration certifies the same answer in a handful of sweeps.
  SolveOptions o = loose;
  o.max_iterations = 100;
  const Solution v = solve(m, SolveMethod::value_iteration, o);
  CHECK(std::abs(v.value[1] - v1) <= v.error_bound + 1e-6 * v1);
  CHECK(v.iterations < 10);
  // Two separate absorbing states with different rewards: their increments differ by
  // 0.75 g^n for ever, so the span shrinks only like g^n and 100 sweeps cannot certify
  // anything at this discount; value iteration says so.
  MdpBuilder b;
  b.add_state("a");
  b.add_state("b");
  const auto go = b.add_action("go");
  b.add_transition(0, go, 0, 1.0, 1.0);
  b.add_transition(1, go, 1, 1.0, 0.25);
  b.set_discount(g);
  REQUIRE_THROWS_WITH(solve(b.build(), SolveMethod::value_iteration, o),
                      Catch::Contains("iteration cap"));
}

TEST_CASE("a probability of 1e-300 is kept, solved and written back exactly", "[solve][edge]") {
  const std::string text =
      "discount: 0.9\nvalues: reward\nstates: a b\nactions: go\n"
      "T: go : a : a 1\nT: go : a : b 1e-300\nT: go : b : b 1\nR: go : a : b 1000\n"
      "R: go : b : b 1\n";
  std::istringstream in(text);
  const CassandraModel r = read_cassandra(in, "tiny.mdp");
  REQUIRE(r.mdp.num_nonzeros() == 3);
  CHECK(r.mdp.probabilities()[1] == 1e-300);
  // V(a) = (1e-300 * (1000 + 0.9 * 10)) / (1 - 0.9): about 1e-296, and V(b) = 10.
  for (const auto& method : kMethods) {
    INFO(to_string(method));
    SolveOptions o;
    o.epsilon = 1e-9;
    const Solution s = solve(r.mdp, method, o);
    CHECK(std::abs(s.value[1] - 10.0) <= s.error_bound + 1e-12);
    CHECK(std::abs(s.value[0]) <= s.error_bound + 1e-12);
  }
  std::ostringstream out;
  write_cassandra(out, r.mdp);
  std::istringstream back(out.str());
  CHECK(read_cassandra(back, "again").mdp.probabilities()[1] == 1e-300);
}

TEST_CASE("rewards of plus and minus 1e300 are solved where the values stay finite",
          "[solve][edge]") {
  // V = 1e300 / (1 - 0.5) = 2e300: finite, every method agrees to its bound.
  const Mdp big = stay_or_swap(0.5, -1e300, 1e300);
  // An absolute epsilon of 1e-6 is meaningless at this scale, and refused as such ...
  REQUIRE_THROWS_WITH(solve(big, SolveMethod::value_iteration),
                      Catch::Contains("below what double precision can certify"));
  // ... while one matched to the scale is certified.
  SolveOptions o;
  o.epsilon = 1e290;
  for (const SolveMethod method :
       {SolveMethod::value_iteration, SolveMethod::gauss_seidel, SolveMethod::policy_iteration,
        SolveMethod::modified_policy_iteration}) {
    INFO(to_string(method));
    const Solution s = solve(big, method, o);
    CHECK(s.value[1] == Approx(2e300).epsilon(1e-12));
    CHECK(s.error_bound <= 1e290);
  }
  // Clp works to absolute tolerances: it refuses such rewards instead of aborting.
  REQUIRE_THROWS_WITH(solve(big, SolveMethod::linear_programming, o),
                      Catch::Contains("cannot handle expected rewards as large as 1e+300"));
  // At discount 0.999 the values would be 1e303 ... fine; at 1e306 they overflow double:
  // refused with a message rather than returned as infinity.
  const Mdp huge = stay_or_swap(0.999, 0.0, 1e306);
  SolveOptions h;
  h.epsilon = 1e300;
  for (const auto& method : kMethods) {
    INFO(to_string(method));
    REQUIRE_THROWS_AS(solve(huge, method, h), Error);
  }
}

TEST_CASE("a model where every row is a self-loop", "[solve][edge]") {
  MdpBuilder b;
  for (int s = 0; s < 4; ++s) b.add_state("s" + std::to_string(s));
  const auto a = b.add_action("stay");
  for (int s = 0; s < 4; ++s) b.add_transition(s, a, s, 1.0, s - 1.5);
  b.set_discount(0.8);
  const Mdp m = b.build();
  for (const auto& method : kMethods) {
    INFO(to_string(method));
    SolveOptions o;
    o.epsilon = 1e-10;
    const Solution s = solve(m, method, o);
    for (int i = 0; i < 4; ++i)
      CHECK(std::abs(s.value[i] - (i - 1.5) / 0.2) <= s.error_bound + 1e-12);
  }
  // At discount 1 the same model has no terminal state: refused, naming a state.
  MdpBuilder c;
  c.add_state("x");
  c.add_transition(0, c.add_action("stay"), 0, 1.0, -1.0);
  c.set_discount(1.0);
  REQUIRE_THROWS_WITH(solve(c.build(), SolveMethod::policy_iteration),
                      Catch::Contains("state 'x'"));
}

TEST_CASE("a one-state one-action model", "[solve][edge]") {
  MdpBuilder b;
  b.add_state("only");
  b.add_transition(0, b.add_action("act"), 0, 1.0, 1.0);
  b.set_discount(0.9);
  const Mdp m = b.build();
  for (const auto& method : kMethods) {
    INFO(to_string(method));
    SolveOptions o;
    o.epsilon = 1e-10;
    const Solution s = solve(m, method, o);
    CHECK(std::abs(s.value[0] - 10.0) <= s.error_bound + 1e-12);
    CHECK(s.policy[0] == 0);
  }
  // With discount 1 and reward 0 the state is a zero-reward component: V* = 0.
  MdpBuilder z;
  z.add_state("only");
  z.add_transition(0, z.add_action("act"), 0, 1.0, 0.0);
  z.set_discount(1.0);
  CHECK(solve(z.build(), SolveMethod::value_iteration).value[0] == 0.0);
}

TEST_CASE("a state without actions must be declared terminal", "[solve][edge]") {
  MdpBuilder b;
  b.add_state("a");
  b.add_state("limbo");
  b.add_transition(0, b.add_action("go"), 1, 1.0, 1.0);
  b.set_discount(0.9);
  REQUIRE_THROWS_WITH(b.build(),
                      Catch::Contains("state 'limbo' has no actions and is not marked terminal"));
  std::istringstream in(
      "discount: 0.9\nvalues: reward\nstates: a b\nactions: go\n"
      "#! mdplab unavailable b go\nT: go identity\n");
  REQUIRE_THROWS_WITH(read_cassandra(in, "f.mdp"),
                      Catch::Contains("every action of state 'b' is marked unavailable"));
}
