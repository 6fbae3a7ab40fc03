#include "mdp/problems/car_rental.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "mdp/model/error.hpp"

namespace mdp::problems {

namespace {

// Poisson pmf for 0..n_max and the upper tails P(X >= k) = 1 − P(X < k) (clamped at 0; the
// absolute error, about 1e-16, is all the rows need).
struct Poisson {
  std::vector<double> pmf, tail;
  Poisson(double lambda, int n_max) : pmf(n_max + 1), tail(n_max + 2, 0.0) {
    // pmf(k) by the recurrence p(k) = p(k-1) λ / k.
    pmf[0] = std::exp(-lambda);
    for (int k = 1; k <= n_max; ++k) pmf[k] = pmf[k - 1] * lambda / k;
    double below = 0.0;
    for (int k = 0; k <= n_max; ++k) {
      tail[k] = std::max(0.0, 1.0 - below);
      below += pmf[k];
    }
    tail[n_max + 1] = std::max(0.0, 1.0 - below);
  }
};

// One location's day: with m cars available in the morning, the distribution of the end-of-
// day count j ∈ 0..max_cars, and E[rented · 1{end = j}].
struct DayOutcome {
  std::vector<double> prob;           // P(end = j)
  std::vector<double> rented_weight;  // E[rented · 1{end = j}]
};

DayOutcome day_outcome(int m, int max_cars, const Poisson& req, const Poisson& ret) {
  DayOutcome o{std::vector<double>(max_cars + 1, 0.0), std::vector<double>(max_cars + 1, 0.0)};
  for (int k = 0; k <= m; ++k) {
    // k cars rented: exactly k requests, or (k = m) at least m requests.
    const double p_rent = k < m ? req.pmf[k] : req.tail[m];
    if (p_rent <= 0.0) continue;
    const int left = m - k;
    for (int j = 0; j <= max_cars; ++j) {
      double p_ret;
      if (j < max_cars)
        p_ret = j >= left ? ret.pmf[j - left] : 0.0;
      else  // the cap: every return count that reaches or passes max_cars
        p_ret = left >= max_cars ? 1.0 : ret.tail[max_cars - left];
      const double p = p_rent * p_ret;
      o.prob[j] += p;
      o.rented_weight[j] += p * k;
    }
  }
  return o;
}

}  // namespace

Problem car_rental(const CarRentalParams& p) {
  if (p.max_cars < 1 || p.max_cars > 100)
    throw InvalidArgument("car-rental: max_cars must be between 1 and 100, got " +
                          std::to_string(p.max_cars));
  if (p.max_move < 0 || p.max_move > p.max_cars)
    throw InvalidArgument("car-rental: max_move must be between 0 and max_cars, got " +
                          std::to_string(p.max_move));
  for (auto [name, v] : {std::pair{"request1", p.request1}, std::pair{"request2", p.request2},
                         std::pair{"return1", p.return1}, std::pair{"return2", p.return2}})
    if (!(v >= 0.0 && v <= 100.0))
      throw InvalidArgument(std::string("car-rental: ") + name +
                            " must be a Poisson mean in [0, 100], got " + to_text(v));
  if (!(p.gamma > 0.0 && p.gamma < 1.0))
    throw InvalidArgument("car-rental: gamma must be in (0, 1) (a continuing task), got " +
                          to_text(p.gamma));
  const int N = p.max_cars, M = p.max_move;
  const int morning_max = N + M;
  // Poisson tables long enough for every index used: requests up to the morning count,
  // returns up to the cap.
  const Poisson req1(p.request1, morning_max), req2(p.request2, morning_max);
  const Poisson ret1(p.return1, N), ret2(p.return2, N);
  std::vector<DayOutcome> day1, day2;
  for (int m = 0; m <= morning_max; ++m) {
    day1.push_back(day_outcome(m, N, req1, ret1));
    day2.push_back(day_outcome(m, N, req2, ret2));
  }

  MdpData d;
  for (int a = -M; a <= M; ++a) d.action_names.push_back("move" + std::to_string(a));
  const auto S = static_cast<StateIndex>((N + 1) * (N + 1));
  auto state = [&](int n1, int n2) { return static_cast<StateIndex>(n1 * (N + 1) + n2); };
  for (int n1 = 0; n1 <= N; ++n1)
    for (int n2 = 0; n2 <= N; ++n2)
      d.state_names.push_back("c" + std::to_string(n1) + "_" + std::to_string(n2));
  d.state_rows.push_back(0);
  d.row_nonzeros.push_back(0);
  for (int n1 = 0; n1 <= N; ++n1)
    for (int n2 = 0; n2 <= N; ++n2) {
      for (int a = std::max(-M, -n2); a <= std::min(M, n1); ++a) {
        const int m1 = n1 - a, m2 = n2 + a;
        double cost = p.move_cost * std::abs(a);
        if (p.exercise_4_7) {
          if (a > 0) cost = p.move_cost * (a - 1);                // the employee's free shuttle
          cost += (m1 > 10 ? 4.0 : 0.0) + (m2 > 10 ? 4.0 : 0.0);  // second parking lot
        }
        const DayOutcome& o1 = day1[m1];
        const DayOutcome& o2 = day2[m2];
        for (int j1 = 0; j1 <= N; ++j1) {
          if (o1.prob[j1] <= 0.0) continue;
          const double rented1 = o1.rented_weight[j1] / o1.prob[j1];
          for (int j2 = 0; j2 <= N; ++j2) {
            const double pr = o1.prob[j1] * o2.prob[j2];
            if (pr <= 0.0) continue;
            const double rented2 = o2.rented_weight[j2] / o2.prob[j2];
            d.next_state.push_back(state(j1, j2));
            d.probability.push_back(pr);
            d.reward.push_back(p.rent * (rented1 + rented2) - cost);
          }
        }
        d.row_action.push_back(static_cast<ActionIndex>(a + M));
        d.row_nonzeros.push_back(static_cast<NonzeroIndex>(d.next_state.size()));
      }
      d.state_rows.push_back(static_cast<RowIndex>(d.row_action.size()));
    }
  d.discount = p.gamma;
  d.start.assign(static_cast<std::size_t>(S), 1.0 / S);
  d.name = p.exercise_4_7 ? "car-rental ex4.7" : "car-rental";

  GridLayout layout;
  layout.rows = N + 1;
  layout.cols = N + 1;
  for (int r = 0; r <= N; ++r) {
    const int n1 = N - r;  // the first location's count grows upward, as in Figure 4.2
    layout.row_labels.push_back(std::to_string(n1));
    for (int n2 = 0; n2 <= N; ++n2) {
      layout.cell_state.push_back(state(n1, n2));
      layout.cell_kind.push_back('.');
    }
  }
  for (int n2 = 0; n2 <= N; ++n2) layout.column_labels.push_back(std::to_string(n2));
  layout.row_caption = "cars at the first location";
  layout.column_caption = "cars at the second location";
  for (int a = -M; a <= M; ++a)
    layout.action_labels["move" + std::to_string(a)] = std::to_string(a);
  return Problem{Mdp(std::move(d)), std::move(layout)};
}

void register_car_rental() {
  CarRentalParams d;
  register_problem(
      {"car-rental",
       "Sutton & Barto Example 4.2: Jack's car rental (move cars overnight between two "
       "locations), with the Exercise 4.7 variant",
       {{"variant", "book", "book (Example 4.2) or ex4.7 (free shuttle, parking cost)"},
        {"max_cars", std::to_string(d.max_cars), "cars a location holds at the end of a day"},
        {"max_move", std::to_string(d.max_move), "cars that can be moved in a night"},
        {"request1", to_text(d.request1), "mean rental requests, first location"},
        {"request2", to_text(d.request2), "mean rental requests, second location"},
        {"return1", to_text(d.return1), "mean returns, first location"},
        {"return2", to_text(d.return2), "mean returns, second location"},
        {"rent", to_text(d.rent), "credit per car rented"},
        {"move_cost", to_text(d.move_cost), "cost per car moved"},
        {"gamma", to_text(d.gamma), "discount"}}},
      [](const Parameters& q) {
        CarRentalParams p;
        const std::string variant = q.text("variant");
        if (variant != "book" && variant != "ex4.7")
          throw InvalidArgument("car-rental: variant must be book or ex4.7, got '" + variant + "'");
        p.exercise_4_7 = variant == "ex4.7";
        auto count = [&](const char* key) {
          const long long v = q.integer(key);
          if (v < 0 || v > 100)
            throw InvalidArgument(std::string("car-rental: ") + key +
                                  " must be between 0 and 100, got " + std::to_string(v));
          return static_cast<int>(v);
        };
        p.max_cars = count("max_cars");
        p.max_move = count("max_move");
        p.request1 = q.real("request1");
        p.request2 = q.real("request2");
        p.return1 = q.real("return1");
        p.return2 = q.real("return2");
        p.rent = q.real("rent");
        p.move_cost = q.real("move_cost");
        p.gamma = q.real("gamma");
        return car_rental(p);
      });
}

}  // namespace mdp::problems
