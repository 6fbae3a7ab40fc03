#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

using namespace mdp;

namespace {
MdpBuilder two_state_builder() {
  MdpBuilder b;
  b.add_state("left");
  b.add_state("right");
  b.add_action("go");
  b.add_action("stay");
  b.set_discount(0.9);
  return b;
}
}  // namespace

TEST_CASE("builder merges duplicate transitions and keeps the expected reward",
          "[model][builder]") {
  MdpBuilder b = two_state_builder();
  b.add_transition(0, 0, 1, 0.25, 4.0);
  b.add_transition(0, 0, 1, 0.25, 0.0);  // duplicate of (left, go, right)
  b.add_transition(0, 0, 0, 0.5, 1.0);
  b.add_transition(1, 1, 1, 1.0, 0.0);
  b.add_transition(0, 1, 0, 1.0, -1.0);
  Mdp m = b.build();
  REQUIRE(m.num_states() == 2);
  REQUIRE(m.num_rows() == 3);
  REQUIRE(m.num_nonzeros() == 4);
  const RowIndex go = *m.find_row(0, 0);
  REQUIRE(m.nz_end(go) - m.nz_begin(go) == 2);
  // Successors are sorted: left (0) then right (1) with merged probability 0.5, mean reward 2.
  CHECK(m.next_states()[m.nz_begin(go) + 1] == 1);
  CHECK(m.probabilities()[m.nz_begin(go) + 1] == Approx(0.5));
  CHECK(m.rewards()[m.nz_begin(go) + 1] == Approx(2.0));
  // r(left, go) = 0.5*1 + 0.25*4 + 0.25*0 = 1.5
  CHECK(m.expected_rewards()[go] == Approx(1.5));
  CHECK_FALSE(m.find_row(1, 0).has_value());
  CHECK(m.row_state(*m.find_row(1, 1)) == 1);
}

TEST_CASE("builder rejects invalid transitions with the state and action named",
          "[model][builder]") {
  auto expect = [](auto add, const std::string& fragment) {
    MdpBuilder b = two_state_builder();
    b.add_transition(1, 1, 1, 1.0, 0.0);
    add(b);
    REQUIRE_THROWS_WITH(b.build(), Catch::Contains(fragment));
  };
  expect(
      [](MdpBuilder& b) {
        b.add_transition(0, 0, 1, -0.5, 0.0), b.add_transition(0, 0, 0, 1.5, 0);
      },
      "state 'left', action 'go': the probability of 'right' is negative");
  expect([](MdpBuilder& b) { b.add_transition(0, 0, 1, std::nan(""), 0.0); },
         "state 'left', action 'go': the probability of 'right' is NaN");
  expect([](MdpBuilder& b) { b.add_transition(0, 0, 1, 0.9, 0.0); },
         "state 'left', action 'go': probabilities sum to 0.9");
  expect([](MdpBuilder& b) { b.add_transition(0, 0, 7, 1.0, 0.0); },
         "state 'left', action 'go': successor index 7 is out of range");
  expect([](MdpBuilder& b) { b.add_transition(0, 5, 1, 1.0, 0.0); },
         "state 'left': action index 5 is out of range");
  expect(
      [](MdpBuilder& b) {
        b.add_transition(0, 0, 1, 1.0, std::numeric_limits<double>::infinity());
      },
      "the reward of the transition to 'right' is not finite");
  expect([](MdpBuilder& b) { b.add_transition(0, 0, 1, 1.0, std::nan("")); },
         "the reward of the transition to 'right' is not finite");
}

TEST_CASE("builder requires terminal states to be declared", "[model][builder]") {
  MdpBuilder b = two_state_builder();
  b.add_transition(0, 0, 1, 1.0, 1.0);
  REQUIRE_THROWS_WITH(b.build(),
                      Catch::Contains("state 'right' has no actions and is not marked terminal"));

  MdpBuilder c = two_state_builder();
  c.add_transition(0, 0, 1, 1.0, 1.0);
  c.set_terminal(1);
  Mdp m = c.build();
  CHECK(m.is_terminal(1));
  CHECK_FALSE(m.is_terminal(0));
  CHECK(m.num_terminal_states() == 1);
}

TEST_CASE("discount must lie in the half-open interval from 0 to 1", "[model]") {
  for (double g : {0.0, -0.5, 1.0000001, std::nan("")}) {
    MdpBuilder b = two_state_builder();
    b.add_transition(0, 0, 0, 1.0, 0.0);
    b.add_transition(1, 0, 1, 1.0, 0.0);
    b.set_discount(g);
    REQUIRE_THROWS_WITH(b.build(), Catch::Contains("is outside (0, 1]"));
  }
}

TEST_CASE("row sums use the 1e-9 tolerance", "[model]") {
  MdpBuilder b = two_state_builder();
  b.add_transition(0, 0, 0, 0.5, 0.0);
  b.add_transition(0, 0, 1, 0.5 + 5e-10, 0.0);
  b.add_transition(1, 0, 1, 1.0, 0.0);
  CHECK_NOTHROW(b.build());
  MdpBuilder c = two_state_builder();
  c.add_transition(0, 0, 0, 0.5, 0.0);
  c.add_transition(0, 0, 1, 0.5 + 2e-9, 0.0);
  c.add_transition(1, 0, 1, 1.0, 0.0);
  CHECK_THROWS_AS(c.build(), ModelError);
}

TEST_CASE("offset arrays that decrease and rise again are refused before they are walked",
          "[model]") {
  // Three states, two rows: offsets [0, 2, 1, 2] end at R = 2, but state b's range [2, 1) runs
  // backwards (offsets like [0, 5, 2] would make state a's loop read past the row arrays).
  auto data = [] {
    MdpData d;
    d.state_names = {"a", "b", "c"};
    d.action_names = {"x"};
    d.state_rows = {0, 2, 1, 2};
    d.row_action = {0, 0};
    d.row_nonzeros = {0, 1, 2};
    d.next_state = {0, 1};
    d.probability = {1.0, 1.0};
    d.reward = {0.0, 0.0};
    d.discount = 0.9;
    return d;
  };
  CHECK_THROWS_WITH(Mdp(data()), Catch::Contains("state row offsets decrease at state 'b'"));
  // Row offsets [0, 2, 1]: they end at NNZ = 1, but row 0 would claim nonzeros 0 and 1.
  MdpData d = data();
  d.state_rows = {0, 1, 2, 2};
  d.row_nonzeros = {0, 2, 1};
  d.next_state = {0};
  d.probability = {1.0};
  d.reward = {0.0};
  CHECK_THROWS_WITH(Mdp(d), Catch::Contains("row nonzero offsets decrease at row 1"));
}
