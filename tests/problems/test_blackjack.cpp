// Blackjack (Sutton & Barto Example 5.1) against Figure 5.2's optimal policy and an
// independent enumeration of the dealer's hands.

#include <array>
#include <catch2/catch.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "mdp/problems/blackjack.hpp"
#include "mdp/problems/registry.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;
using mdptest::state_named;

namespace {

double card_p(int v) {
  return v == 10 ? 4.0 / 13.0 : 1.0 / 13.0;
}

// The dealer's final distribution by brute-force enumeration of card sequences, scoring each
// hand from its list of cards (aces as 11 while that does not bust): index 0..4 = 17..21,
// 5 = bust. No memo and no (total, ace) state: a different computation from the model's.
void enumerate_dealer(std::vector<int>& cards, double p, std::array<double, 6>& out) {
  int total = 0, aces = 0;
  for (int c : cards) total += c, aces += c == 1;
  int best = total;
  if (aces > 0 && total + 10 <= 21) best = total + 10;
  if (total > 21) {
    out[5] += p;
    return;
  }
  if (best >= 17) {
    out[best - 17] += p;
    return;
  }
  for (int v = 1; v <= 10; ++v) {
    cards.push_back(v);
    enumerate_dealer(cards, p * card_p(v), out);
    cards.pop_back();
  }
}

std::string card(int d) {
  return d == 1 ? "A" : std::to_string(d);
}

}  // namespace

TEST_CASE("blackjack: the dealer's outcome distribution is exact", "[problems][blackjack]") {
  for (int d = 1; d <= 10; ++d) {
    INFO("dealer shows " << card(d));
    std::array<double, 6> expected{};
    std::vector<int> cards{d};
    enumerate_dealer(cards, 1.0, expected);
    const auto got = problems::blackjack_dealer_outcome(d);
    CHECK(std::accumulate(got.begin(), got.end(), 0.0) == Approx(1.0).margin(1e-14));
    for (int i = 0; i < 6; ++i) CHECK(got[i] == Approx(expected[i]).margin(1e-14));
  }
  // The dealer busts most often showing 5 or 6 and least often showing an ace.
  const auto six = problems::blackjack_dealer_outcome(6),
             ace = problems::blackjack_dealer_outcome(1);
  CHECK(six[5] > 0.42);
  CHECK(six[5] < 0.43);
  CHECK(ace[5] < 0.12);
  CHECK_THROWS(problems::blackjack_dealer_outcome(11));
}

TEST_CASE("blackjack: states, start distribution and rewards", "[problems][blackjack]") {
  const auto p = problems::make_problem("blackjack");
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 200 + 10 + 3);
  CHECK(m.num_terminal_states() == 3);
  CHECK(m.discount() == 1.0);
  const auto& start = m.start_distribution();
  CHECK(std::accumulate(start.begin(), start.end(), 0.0) == Approx(1.0).margin(1e-14));
  // A natural is an ace and a ten-valued card: 2 · (1/13) · (4/13).
  double natural = 0.0;
  for (int d = 1; d <= 10; ++d) natural += start[state_named(m, "natural_d" + card(d))];
  CHECK(natural == Approx(8.0 / 169.0).margin(1e-15));
  // Soft 12 is dealt only as A + A; the auto-hits below 12 never produce it, but they do
  // produce soft hands (e.g. 5 + 2, then an ace: soft 18).
  double soft12 = 0.0;
  for (int d = 1; d <= 10; ++d) soft12 += start[state_named(m, "p12_d" + card(d) + "_soft")];
  CHECK(soft12 == Approx(1.0 / 169.0).margin(1e-15));
  // Sticking on 20 against a 10: win if the dealer busts or ends on 17–19.
  const auto ten = problems::blackjack_dealer_outcome(10);
  const StateIndex s = state_named(m, "p20_d10_hard");
  const auto k = *m.find_row(s, *m.find_action("stick"));
  CHECK(m.expected_rewards()[k] ==
        Approx(ten[5] + ten[0] + ten[1] + ten[2] - ten[4]).margin(1e-14));
  // Natural against an ace: a draw when the hidden card is ten-valued (4/13).
  const auto nat = *m.find_row(state_named(m, "natural_dA"), *m.find_action("stick"));
  CHECK(m.expected_rewards()[nat] == Approx(9.0 / 13.0).margin(1e-15));
}

TEST_CASE("blackjack: the optimal policy is Figure 5.2's pi*", "[problems][blackjack]") {
  const auto p = problems::make_problem("blackjack");
  const Mdp& m = p.mdp;
  const auto v = mdptest::value_iteration_reference(m, 1e-15);
  // Sutton & Barto (2nd ed.), Figure 5.2, π*: S stick, H hit, for dealer A, 2, ..., 10.
  // (It is also Thorp's hit/stand basic strategy for a dealer who stands on soft 17.)
  const std::vector<std::pair<std::string, std::string>> usable{
      {"21", "SSSSSSSSSS"}, {"20", "SSSSSSSSSS"}, {"19", "SSSSSSSSSS"}, {"18", "HSSSSSSSHH"},
      {"17", "HHHHHHHHHH"}, {"16", "HHHHHHHHHH"}, {"15", "HHHHHHHHHH"}, {"14", "HHHHHHHHHH"},
      {"13", "HHHHHHHHHH"}, {"12", "HHHHHHHHHH"}};
  const std::vector<std::pair<std::string, std::string>> no_usable{
      {"21", "SSSSSSSSSS"}, {"20", "SSSSSSSSSS"}, {"19", "SSSSSSSSSS"}, {"18", "SSSSSSSSSS"},
      {"17", "SSSSSSSSSS"}, {"16", "HSSSSSHHHH"}, {"15", "HSSSSSHHHH"}, {"14", "HSSSSSHHHH"},
      {"13", "HSSSSSHHHH"}, {"12", "HHHSSSHHHH"}};
  for (const auto& [panel, suffix] : {std::pair{&usable, "_soft"}, std::pair{&no_usable, "_hard"}})
    for (const auto& [sum, row] : *panel)
      for (int d = 1; d <= 10; ++d) {
        const std::string name = "p" + sum + "_d" + card(d) + suffix;
        INFO(name);
        const auto best = mdptest::best_actions(m, v, state_named(m, name), 1e-12);
        CHECK(best == std::vector<std::string>{row[d - 1] == 'S' ? "stick" : "hit"});
      }
}
