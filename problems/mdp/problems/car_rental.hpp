#pragma once
/// @file
/// `car-rental`: Jack's car rental, Sutton & Barto (2nd ed.), Example 4.2 and Figure 4.2, with
/// the Exercise 4.7 variant.
///
/// Jack runs two locations with at most 20 cars each. The state `c<n1>_<n2>` is the number of
/// cars at the first and second location at the end of a day. Overnight he moves a cars
/// (action `move<a>`, a ∈ −5..5; positive moves from the first location to the second, as in
/// the figure), at most as many as the sending location has, at $2 a car. The next day,
/// rental requests at the two locations are Poisson with means 3 and 4; each car rented
/// earns $10; returns are Poisson with means 3 and 2 and become available the day after. Cars
/// beyond 20 at a location at the end of the day go back to the national company. γ 0.9.
///
/// Order of events (as in Sutton's own jacks.lisp, which made Figure 4.2): the m = n − a
/// (or n + a) cars at a location after the move are available to rent — up to 25 of them —
/// the rented min(requests, m) leave, the returns arrive, and the count is capped at 20.
///
/// Exact dynamics, no truncation error: the day's outcome at a location depends on the
/// requests only through min(requests, m) and on the returns only through the capped count,
/// so the Poisson tails P(requests ≥ m) and P(returns ≥ 20 − left) are folded into the last
/// outcome and every row sums to 1. (Sutton's code drops Poisson terms below 10⁻⁶ instead.)
/// The reward depends on the rentals, which the next state does not determine: each
/// transition carries E[reward | s, a, s′] = 10 (E[rented₁ | n₁′] + E[rented₂ | n₂′]) − cost(a)
/// (the two locations are independent), so r(s, a) is exact and a learner sampling
/// transitions sees the right mean reward.
///
/// `variant=ex4.7` (Exercise 4.7): one car a night moves from the first location to the
/// second for free (each further car, and every car the other way, still costs $2), and
/// each location with more than 10 cars overnight (after the move) pays $4 for a second
/// parking lot.
///
/// The start distribution is uniform over the 441 states (a continuing task; the book has
/// no start state). The layout draws the policy as Figure 4.2 does: the first location's
/// count increases upward, the second's to the right, each cell labelled with the net cars
/// moved.

#include <string>

#include "mdp/problems/registry.hpp"

namespace mdp::problems {

/// Parameters of Jack's car rental (defaults: Example 4.2).
struct CarRentalParams {
  bool exercise_4_7 = false;  ///< the Exercise 4.7 variant (free shuttle, parking cost)
  int max_cars = 20;          ///< cars a location can hold at the end of a day
  int max_move = 5;           ///< cars that can be moved in a night
  double request1 = 3.0;      ///< mean rental requests at the first location
  double request2 = 4.0;      ///< mean rental requests at the second location
  double return1 = 3.0;       ///< mean returns at the first location
  double return2 = 2.0;       ///< mean returns at the second location
  double rent = 10.0;         ///< credit per car rented
  double move_cost = 2.0;     ///< cost per car moved
  double gamma = 0.9;         ///< discount
};

/// Builds Jack's car rental and its 21×21 layout. Throws `InvalidArgument` naming the bad
/// parameter.
Problem car_rental(const CarRentalParams& p = {});

/// Registers `car-rental`.
void register_car_rental();

}  // namespace mdp::problems
