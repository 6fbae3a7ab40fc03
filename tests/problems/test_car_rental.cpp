// Jack's car rental (Sutton & Barto Example 4.2) against an independent policy iteration
// written as the book's §4.3 and Sutton's own jacks.lisp do it.

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "mdp/model/mdp.hpp"
#include "mdp/problems/car_rental.hpp"
#include "mdp/problems/registry.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;

namespace {

double poisson(int n, double lambda) {
  return std::exp(-lambda + n * std::log(lambda) - std::lgamma(n + 1.0));
}

// The reference: per location, P[m][j] = P(end of day j | m cars in the morning) and R[m] =
// expected rental income, by brute-force sums over requests and returns 0..39 (tails beyond
// 39 are below 1e-20 for means ≤ 4) — the way jacks.lisp builds its tables, with no folding.
struct Location {
  std::vector<std::vector<double>> P;
  std::vector<double> R;
  Location(double requests, double returns) : P(26, std::vector<double>(21, 0.0)), R(26, 0.0) {
    for (int m = 0; m <= 25; ++m)
      for (int q = 0; q < 40; ++q) {
        const double pq = poisson(q, requests);
        const int rented = std::min(q, m);
        R[m] += 10.0 * pq * rented;
        for (int r = 0; r < 40; ++r) P[m][std::min(20, m - rented + r)] += pq * poisson(r, returns);
      }
  }
};

struct Reference {
  Location first{3, 3}, second{4, 2};
  double q(const std::vector<double>& v, int n1, int n2, int a) const {
    const int m1 = n1 - a, m2 = n2 + a;
    double total = -2.0 * std::abs(a) + first.R[m1] + second.R[m2];
    for (int j1 = 0; j1 <= 20; ++j1)
      for (int j2 = 0; j2 <= 20; ++j2)
        total += 0.9 * first.P[m1][j1] * second.P[m2][j2] * v[j1 * 21 + j2];
    return total;
  }
};

}  // namespace

TEST_CASE("car-rental: the model's rows are exact distributions", "[problems][car-rental]") {
  const auto p = problems::make_problem("car-rental");
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 441);
  CHECK(m.num_actions() == 11);
  CHECK(m.discount() == 0.9);
  for (RowIndex k = 0; k < m.num_rows(); ++k) {
    double sum = 0.0;
    for (auto j = m.nz_begin(k); j < m.nz_end(k); ++j) sum += m.probabilities()[j];
    REQUIRE(sum == Approx(1.0).margin(1e-12));
  }
  // Actions are limited by the cars on hand: c2_0 can send at most 2 and receive none.
  const StateIndex s = mdptest::state_named(m, "c2_0");
  std::vector<std::string> actions;
  for (auto k = m.row_begin(s); k < m.row_end(s); ++k) actions.push_back(m.row_action_name(k));
  CHECK(actions == std::vector<std::string>{"move0", "move1", "move2"});
  // The expected reward of a row against the brute-force sums.
  const Reference ref;
  for (const auto& [n1, n2, a] : std::vector<std::tuple<int, int, int>>{
           {20, 20, -5}, {20, 0, 5}, {3, 7, 0}, {0, 20, -4}, {12, 12, 2}}) {
    const StateIndex st =
        mdptest::state_named(m, "c" + std::to_string(n1) + "_" + std::to_string(n2));
    const auto k = *m.find_row(st, *m.find_action("move" + std::to_string(a)));
    INFO(n1 << "," << n2 << " move " << a);
    CHECK(m.expected_rewards()[k] ==
          Approx(-2.0 * std::abs(a) + ref.first.R[n1 - a] + ref.second.R[n2 + a]).margin(1e-9));
    for (auto j = m.nz_begin(k); j < m.nz_end(k); ++j) {
      const StateIndex t = m.next_states()[j];
      CHECK(m.probabilities()[j] ==
            Approx(ref.first.P[n1 - a][t / 21] * ref.second.P[n2 + a][t % 21]).margin(1e-12));
    }
  }
}

TEST_CASE("car-rental: policy iteration from 'never move' reaches Figure 4.2's pi4",
          "[problems][car-rental]") {
  // The book's procedure (§4.3): start from the policy that never moves a car, evaluate,
  // improve; Figure 4.2 shows π0 .. π4, π4 being optimal.
  const Reference ref;
  std::vector<int> policy(441, 0);
  std::vector<double> v(441, 0.0);
  int improvements = 0;
  for (;;) {
    for (int sweep = 0; sweep < 100000; ++sweep) {  // iterative policy evaluation, in place
      double change = 0.0;
      for (int n1 = 0; n1 <= 20; ++n1)
        for (int n2 = 0; n2 <= 20; ++n2) {
          const double x = ref.q(v, n1, n2, policy[n1 * 21 + n2]);
          change = std::max(change, std::abs(x - v[n1 * 21 + n2]));
          v[n1 * 21 + n2] = x;
        }
      if (change < 1e-10) break;
    }
    bool stable = true;
    for (int n1 = 0; n1 <= 20; ++n1)
      for (int n2 = 0; n2 <= 20; ++n2) {
        int best = policy[n1 * 21 + n2];
        double best_q = ref.q(v, n1, n2, best);
        for (int a = std::max(-5, -n2); a <= std::min(5, n1); ++a)
          if (const double qa = ref.q(v, n1, n2, a); qa > best_q + 1e-9) best = a, best_q = qa;
        if (best != policy[n1 * 21 + n2]) stable = false, policy[n1 * 21 + n2] = best;
      }
    if (stable) break;
    ++improvements;
    REQUIRE(improvements < 20);
  }
  CHECK(improvements == 4);  // π1 .. π4 differ; π4 is stable
  // π4's regions in Figure 4.2 run from -4 (bottom right) to 5 (top left).
  CHECK(*std::min_element(policy.begin(), policy.end()) == -4);
  CHECK(*std::max_element(policy.begin(), policy.end()) == 5);
  CHECK(policy[20 * 21 + 0] == 5);
  CHECK(policy[0 * 21 + 20] == -4);
  CHECK(policy[10 * 21 + 10] == 0);

  // The model's optimal policy is the same, state by state (its optimal actions include the
  // reference's, and at this tolerance there is just one).
  const auto p = problems::make_problem("car-rental");
  const Mdp& m = p.mdp;
  const auto vm = mdptest::value_iteration_reference(m, 1e-10);
  for (int n1 = 0; n1 <= 20; ++n1)
    for (int n2 = 0; n2 <= 20; ++n2) {
      INFO("state " << n1 << "," << n2);
      const StateIndex s =
          mdptest::state_named(m, "c" + std::to_string(n1) + "_" + std::to_string(n2));
      CHECK(mdptest::best_actions(m, vm, s, 1e-6) ==
            std::vector<std::string>{"move" + std::to_string(policy[n1 * 21 + n2])});
      CHECK(vm[s] == Approx(v[n1 * 21 + n2]).margin(1e-6));
    }
  // Figure 4.2's v4 starts at about 420 (no cars anywhere) and rises with the cars on hand.
  CHECK(vm[0] == Approx(421.4).margin(0.1));
}

TEST_CASE("car-rental variant=ex4.7: the free shuttle and the parking cost",
          "[problems][car-rental]") {
  const auto book = problems::make_problem("car-rental");
  const auto ex = problems::make_problem("car-rental:variant=ex4.7");
  auto reward = [](const Mdp& m, const std::string& s, const std::string& a) {
    return m.expected_rewards()[*m.find_row(mdptest::state_named(m, s), *m.find_action(a))];
  };
  // Moving one car from the first location is free: c5_5 → 4 and 6 cars, no parking fee.
  CHECK(reward(ex.mdp, "c5_5", "move1") == Approx(reward(book.mdp, "c5_5", "move1") + 2.0));
  // Moving the other way still costs $2 a car.
  CHECK(reward(ex.mdp, "c5_5", "move-2") == Approx(reward(book.mdp, "c5_5", "move-2")));
  // More than 10 cars overnight at a location costs $4 there: c12_3, no move → one lot.
  CHECK(reward(ex.mdp, "c12_3", "move0") == Approx(reward(book.mdp, "c12_3", "move0") - 4.0));
  CHECK(reward(ex.mdp, "c12_12", "move0") == Approx(reward(book.mdp, "c12_12", "move0") - 8.0));
  // c12_3 moving 2: 10 and 5 cars, no fee; one car free, one at $2.
  CHECK(reward(ex.mdp, "c12_3", "move2") == Approx(reward(book.mdp, "c12_3", "move2") + 2.0));
}

TEST_CASE("car-rental: parameters are validated", "[problems][car-rental][errors]") {
  CHECK_THROWS_WITH(problems::make_problem("car-rental:variant=ex4.5"),
                    Catch::Contains("variant must be book or ex4.7"));
  CHECK_THROWS_WITH(problems::make_problem("car-rental:gamma=1"),
                    Catch::Contains("gamma must be in (0, 1)"));
  CHECK_THROWS_WITH(problems::make_problem("car-rental:request1=-1"),
                    Catch::Contains("request1 must be a Poisson mean"));
  CHECK_THROWS_WITH(problems::make_problem("car-rental:max_move=30"),
                    Catch::Contains("max_move must be between 0 and max_cars"));
  // Exercise 4.7's hint: halve every number; the model still builds and its rows sum to 1.
  const auto half = problems::make_problem("car-rental:max_cars=10,max_move=3");
  CHECK(half.mdp.num_states() == 121);
}
