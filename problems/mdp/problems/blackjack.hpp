#pragma once
/// @file
/// `blackjack`: Sutton & Barto (2nd ed.), Example 5.1 (Figure 5.2), as an exact MDP with an
/// infinite deck.
///
/// Rules (the book's): cards are drawn with replacement — A, 2, ..., 9 with probability 1/13
/// each, ten-valued cards (10, J, Q, K) with 4/13. An ace counts 11 when that does not bust
/// the hand ("usable"), else 1. The player hits or sticks; going over 21 loses. The dealer
/// then plays a fixed strategy: hit below 17, stick on any 17 or more (including a soft 17).
/// Win +1, draw 0, lose −1; a player's natural (an ace and a ten-valued card as the first two
/// cards) wins unless the dealer also has one, which is a draw. γ 1.
///
/// States:
/// - `p<sum>_d<card>_<soft|hard>` — the book's 200 decision states: player sum 12–21, the
///   dealer's showing card (`dA`, `d2` .. `d10`), and whether the player holds a usable ace
///   (`soft`). Actions `hit` and `stick`.
/// - `natural_d<card>` — the player was dealt a natural; the one action `stick` settles it.
/// - `win`, `draw`, `lose` — terminal; the reward is paid on entering them (+1, 0, −1), so a
///   learner sampling transitions sees the game's random outcome, not its mean.
///
/// Sums below 12 are not states: with them the player should always hit, since no card can
/// bust the hand and a hand of 11 or less sticks no better than 12 (both win only if the dealer
/// busts). The start distribution folds those automatic hits in: it is the exact
/// distribution of the first decision state reached from the deal (or of the natural state).
///
/// Sticking moves to `win`/`draw`/`lose` with the exact probabilities of the dealer's final
/// total given the showing card, computed by recursion over the dealer's (hard total, holds an
/// ace) hands — the hidden card is the dealer's first draw, so a dealer natural counts as 21.

#include <array>

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// The dealer's final outcome given the showing card (1 = ace .. 10): probabilities of
/// ending on 17, 18, 19, 20, 21, and of busting (index 5). Computed exactly (infinite deck,
/// dealer sticks on soft 17).
std::array<double, 6> blackjack_dealer_outcome(int showing);

/// Builds the blackjack MDP and its layout (Figure 5.2's two panels: usable ace above, no
/// usable ace below; rows are player sums 21 .. 12, columns the dealer's card A .. 10; the
/// policy is drawn as H (hit) and S (stick)). Throws `InvalidArgument` for γ outside (0, 1].
Problem blackjack(double gamma = 1.0);

/// Registers `blackjack`.
void register_blackjack();

}  // namespace mdp::problems
