#include "mdp/problems/blackjack.hpp"

#include <functional>
#include <map>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

namespace {

// P(card value v), v = 1 (ace) .. 10, for an infinite deck.
double card_probability(int v) {
  return v == 10 ? 4.0 / 13.0 : 1.0 / 13.0;
}

std::string card_name(int v) {
  return v == 1 ? "A" : std::to_string(v);
}

}  // namespace

std::array<double, 6> blackjack_dealer_outcome(int showing) {
  if (showing < 1 || showing > 10)
    throw InvalidArgument("blackjack: the dealer's card must be 1 (ace) .. 10, got " +
                          std::to_string(showing));
  // outcome(total, ace): the dealer's final distribution from a hand whose cards sum to
  // `total` counting aces as 1, holding at least one ace if `ace`. Memoised on (total, ace).
  std::map<std::pair<int, bool>, std::array<double, 6>> memo;
  std::function<std::array<double, 6>(int, bool)> outcome = [&](int total, bool ace) {
    std::array<double, 6> out{};
    if (total > 21) {
      out[5] = 1.0;
      return out;
    }
    const int best = ace && total + 10 <= 21 ? total + 10 : total;
    if (best >= 17) {  // the dealer sticks on 17 or more, soft 17 included
      out[best - 17] = 1.0;
      return out;
    }
    if (auto it = memo.find({total, ace}); it != memo.end()) return it->second;
    for (int v = 1; v <= 10; ++v) {
      const auto next = outcome(total + v, ace || v == 1);
      for (int i = 0; i < 6; ++i) out[i] += card_probability(v) * next[i];
    }
    memo[{total, ace}] = out;
    return out;
  };
  // The hidden card is the first card the dealer draws.
  return outcome(showing, showing == 1);
}

Problem blackjack(double gamma) {
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw InvalidArgument("blackjack: gamma must be in (0, 1], got " + to_text(gamma));
  MdpBuilder b;
  // state(sum, dealer, soft) for sum 12..21, dealer 1..10.
  StateIndex decision[22][11][2];
  for (int soft = 1; soft >= 0; --soft)
    for (int sum = 21; sum >= 12; --sum)
      for (int d = 1; d <= 10; ++d)
        decision[sum][d][soft] = b.add_state("p" + std::to_string(sum) + "_d" + card_name(d) +
                                             (soft ? "_soft" : "_hard"));
  StateIndex natural[11];
  for (int d = 1; d <= 10; ++d) natural[d] = b.add_state("natural_d" + card_name(d));
  const StateIndex win = b.add_state("win"), draw = b.add_state("draw"), lose = b.add_state("lose");
  b.set_terminal(win);
  b.set_terminal(draw);
  b.set_terminal(lose);
  const ActionIndex hit = b.add_action("hit"), stick = b.add_action("stick");

  std::array<std::array<double, 6>, 11> dealer{};
  for (int d = 1; d <= 10; ++d) dealer[d] = blackjack_dealer_outcome(d);

  for (int d = 1; d <= 10; ++d)
    for (int soft = 0; soft <= 1; ++soft)
      for (int sum = 12; sum <= 21; ++sum) {
        const StateIndex s = decision[sum][d][soft];
        // stick: compare with the dealer's final total.
        double p_win = dealer[d][5], p_draw = 0.0, p_lose = 0.0;
        for (int t = 17; t <= 21; ++t) {
          const double q = dealer[d][t - 17];
          if (sum > t)
            p_win += q;
          else if (sum == t)
            p_draw += q;
          else
            p_lose += q;
        }
        b.add_transition(s, stick, win, p_win, 1.0);
        b.add_transition(s, stick, draw, p_draw, 0.0);
        b.add_transition(s, stick, lose, p_lose, -1.0);
        // hit: draw one card. From 12 or more a new ace counts 1.
        for (int v = 1; v <= 10; ++v) {
          int next = sum + v;
          bool next_soft = soft != 0;
          if (next > 21 && next_soft) next -= 10, next_soft = false;
          if (next > 21)
            b.add_transition(s, hit, lose, card_probability(v), -1.0);
          else
            b.add_transition(s, hit, decision[next][d][next_soft ? 1 : 0], card_probability(v),
                             0.0);
        }
      }
  for (int d = 1; d <= 10; ++d) {
    // A dealer natural needs the hidden card to complete A + ten-valued card.
    const double p_dealer_natural = d == 1    ? card_probability(10)
                                    : d == 10 ? card_probability(1)
                                              : 0.0;
    b.add_transition(natural[d], stick, win, 1.0 - p_dealer_natural, 1.0);
    b.add_transition(natural[d], stick, draw, p_dealer_natural, 0.0);
  }

  // The start distribution: the deal, with the automatic hits below 12 folded in.
  std::vector<double> start(static_cast<std::size_t>(b.num_states()), 0.0);
  // Hard totals 4..11 hold no ace (an ace would be usable); auto-hit until 12 or more.
  std::function<void(int, int, double)> auto_hit = [&](int total, int d, double p) {
    for (int v = 1; v <= 10; ++v) {
      const double q = p * card_probability(v);
      if (v == 1 && total + 11 <= 21)
        start[decision[total + 11][d][1]] += q;
      else if (total + v >= 12)
        start[decision[total + v][d][0]] += q;
      else
        auto_hit(total + v, d, q);
    }
  };
  for (int d = 1; d <= 10; ++d)
    for (int c1 = 1; c1 <= 10; ++c1)
      for (int c2 = 1; c2 <= 10; ++c2) {
        const double p = card_probability(d) * card_probability(c1) * card_probability(c2);
        const int total = c1 + c2;
        const bool ace = c1 == 1 || c2 == 1;
        if (ace && total == 11)
          start[natural[d]] += p;
        else if (ace && total + 10 <= 21)
          start[decision[total + 10][d][1]] += p;
        else if (total >= 12)
          start[decision[total][d][0]] += p;
        else
          auto_hit(total, d, p);
      }
  b.set_start(std::move(start));
  b.set_discount(gamma);
  b.set_name("blackjack");

  // Figure 5.2's two panels, usable ace above, a blank row between them.
  GridLayout layout;
  layout.rows = 21;
  layout.cols = 10;
  for (int r = 0; r < 21; ++r) {
    if (r == 10) {
      layout.row_labels.push_back("");
      for (int d = 1; d <= 10; ++d) {
        layout.cell_state.push_back(-1);
        layout.cell_kind.push_back(' ');
      }
      continue;
    }
    const int soft = r < 10 ? 1 : 0;
    const int sum = r < 10 ? 21 - r : 21 - (r - 11);
    layout.row_labels.push_back((soft ? "soft " : "hard ") + std::to_string(sum));
    for (int d = 1; d <= 10; ++d) {
      layout.cell_state.push_back(decision[sum][d][soft]);
      layout.cell_kind.push_back('.');
    }
  }
  for (int d = 1; d <= 10; ++d) layout.column_labels.push_back(card_name(d));
  layout.column_caption = "dealer showing";
  layout.row_caption = "player sum (soft: usable ace)";
  layout.action_labels = {{"hit", "H"}, {"stick", "S"}};
  return Problem{b.build(), std::move(layout)};
}

void register_blackjack() {
  register_problem({"blackjack",
                    "Sutton & Barto Example 5.1: blackjack against the dealer's fixed strategy, "
                    "exact with an infinite deck",
                    {{"gamma", "1", "discount"}}},
                   [](const Parameters& q) { return blackjack(q.real("gamma")); });
}

}  // namespace mdp::problems
