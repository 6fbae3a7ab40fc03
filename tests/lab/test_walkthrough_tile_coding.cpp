// mdplab walkthrough tile-coding: the numbers against a hand computation.

#include <catch2/catch.hpp>

#include "mdp/lab/walkthrough_tile_coding.hpp"

TEST_CASE("tile-coding walkthrough: coordinates and one update by hand", "[lab][walkthrough]") {
  // s = (−0.5, 0): f = (0.7/1.7·8, 0.07/0.14·8) = (3.294, 4), q = ⌊8f⌋ = (26, 32); tiling t's
  // tile is (t, ⌊(26 + t)/8⌋, ⌊(32 + 3t)/8⌋): t = 0 → (0, 3, 4), t = 3 → (3, 3, 5),
  // t = 6 → (6, 4, 6). With q0 = 0, R = −1 and α = 0.5: δ = −1, each active weight
  // −0.5/8 = −0.0625, q(S, a) afterwards −0.5.
  mdp::lab::TileCodingWalkthroughOptions o;
  const auto n = mdp::lab::narrate_tile_coding(o);
  REQUIRE(n.sections.size() == 2);
  const auto& f = n.sections[0].steps;
  REQUIRE(f.size() == 8);
  CHECK(f[0].data["coordinates"] == nlohmann::json::array({0, 3, 4}));
  CHECK(f[3].data["coordinates"] == nlohmann::json::array({3, 3, 5}));
  CHECK(f[6].data["coordinates"] == nlohmann::json::array({6, 4, 6}));
  CHECK(n.result["delta"].get<double>() == -1.0);
  CHECK(n.result["q_after"].get<double>() == Approx(-0.5));
  o.action = 3;
  CHECK_THROWS(mdp::lab::narrate_tile_coding(o));
}
