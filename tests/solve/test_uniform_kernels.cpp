// The kernels that use a model's uniform shape (every state A rows, every row n nonzeros, as
// `random` has): the Jacobi sweep unrolled for n nonzeros, the compact copy of a policy's rows
// (`CompactRows`) in the policy system's products and residuals and in iterative policy
// evaluation, and the sampler's tables built on several threads. Each is
// checked bit for bit against arithmetic written out here or against the general path.

#include <omp.h>

#include <catch2/catch.hpp>
#include <limits>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/solve/gauss_seidel.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/policy_system.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

namespace {

Mdp uniform_model(StateIndex states, int actions, int successors, std::uint64_t seed) {
  mdptest::RandomMdpSpec spec;
  spec.states = states;
  spec.max_actions = actions;
  spec.vary_actions = false;
  spec.successors = successors;
  spec.discount = 0.95;
  spec.seed = seed;
  return mdptest::random_mdp(spec);
}

// The shapes the kernels must handle: rows and nonzeros uniform or not, terminal states.
struct Case {
  bool vary_actions;  // states have 1..max_actions actions (rows not uniform)
  int terminals;      // the last states are terminal (no rows)
  int successors;     // nonzeros per row
};

Mdp case_model(const Case& c, StateIndex states, int max_actions, double discount,
               std::uint64_t seed) {
  mdptest::RandomMdpSpec spec;
  spec.states = states;
  spec.max_actions = max_actions;
  spec.vary_actions = c.vary_actions;
  spec.terminals = c.terminals;
  spec.successors = c.successors;
  spec.discount = discount;
  spec.seed = seed;
  return mdptest::random_mdp(spec);
}

// One Jacobi backup of every state, in the model's order, in double precision: the sum the
// sweep must reproduce exactly (row terms added left to right, then r + γ·sum).
std::vector<double> backup_written_out(const Mdp& m, const std::vector<double>& v) {
  std::vector<double> out(v.size(), 0.0);
  for (StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    double best = -std::numeric_limits<double>::infinity();
    for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
      double sum = 0.0;
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
        sum += m.probabilities()[j] * v[m.next_states()[j]];
      best = std::max(best, m.expected_rewards()[k] + m.discount() * sum);
    }
    out[s] = best;
  }
  return out;
}

}  // namespace

TEST_CASE("the model reports whether its rows and nonzeros are uniform", "[solve][uniform]") {
  const Mdp u = uniform_model(50, 3, 4, 1);
  CHECK(u.uniform_rows() == 3);
  CHECK(u.uniform_row_nonzeros() == 4);

  mdptest::RandomMdpSpec varying;
  varying.states = 50;
  varying.max_actions = 3;  // 1..3 actions per state
  varying.successors = 4;
  const Mdp v = mdptest::random_mdp(varying);
  CHECK(v.uniform_rows() == 0);
  CHECK(v.uniform_row_nonzeros() == 4);

  mdptest::RandomMdpSpec terminal = varying;
  terminal.vary_actions = false;
  terminal.terminals = 1;  // a terminal state has no rows
  CHECK(mdptest::random_mdp(terminal).uniform_rows() == 0);

  MdpBuilder b;
  b.add_states(2);
  const auto a = b.add_action("a");
  b.add_transition(0, a, 0, 0.5, 1.0);
  b.add_transition(0, a, 1, 0.5, 1.0);
  b.add_transition(1, a, 0, 1.0, 0.0);
  const Mdp mixed = b.build();
  CHECK(mixed.uniform_rows() == 1);
  CHECK(mixed.uniform_row_nonzeros() == 0);  // rows of 2 and 1 nonzeros
}

TEST_CASE("the Jacobi sweep gives the written-out backup's bits for every row length",
          "[solve][uniform]") {
  // 2..16 use the unrolled kernels, 7 and 9 the general one; 40 states keep the last states
  // within the gather prefetch's distance of the model's end, so the clamped path runs too.
  // With the same number of actions everywhere the unrolled kernels compute the row offsets
  // (uniform_rows); with 1..3 actions per state they load them.
  for (const bool vary_actions : {false, true}) {
    for (int n : {2, 3, 4, 5, 6, 7, 8, 9, 12, 16}) {
      INFO("nonzeros per row: " << n << (vary_actions ? ", 1..3 actions" : ", 3 actions"));
      mdptest::RandomMdpSpec spec;
      spec.states = 40;
      spec.max_actions = 3;
      spec.vary_actions = vary_actions;
      spec.successors = n;
      spec.discount = 0.95;
      spec.seed = static_cast<std::uint64_t>(n) + (vary_actions ? 50 : 0);
      const Mdp m = mdptest::random_mdp(spec);
      REQUIRE(m.uniform_row_nonzeros() == n);
      REQUIRE((m.uniform_rows() == 3) == !vary_actions);
      std::vector<double> v(40);
      mdptest::Rng rng(static_cast<std::uint64_t>(n) + 100);
      for (double& x : v) x = 10.0 * (rng.uniform() - 0.5);
      const std::vector<double> expected = backup_written_out(m, v);
      // The greedy row: the first row of the state attaining the written-out maximum.
      Policy expected_greedy(v.size(), kNoRow);
      for (StateIndex s = 0; s < m.num_states(); ++s)
        for (RowIndex k = m.row_begin(s); k < m.row_end(s) && expected_greedy[s] == kNoRow; ++k) {
          double sum = 0.0;
          for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
            sum += m.probabilities()[j] * v[m.next_states()[j]];
          if (m.expected_rewards()[k] + m.discount() * sum == expected[s]) expected_greedy[s] = k;
        }
      for (const bool parallel : {false, true}) {
        std::vector<double> out(v.size(), 0.0);
        Policy greedy(v.size(), kNoRow);
        const std::int64_t changes = bellman_sweep(m, v, out, greedy, parallel);
        CHECK(out == expected);
        CHECK(greedy == expected_greedy);
        CHECK(changes == 40);
      }
    }
  }
}

TEST_CASE("the Gauss-Seidel sweep gives the written-out in-place backup's bits",
          "[solve][uniform]") {
  // Uniform rows and nonzeros (offsets computed), uniform nonzeros only (1..3 actions), a
  // terminal state (rows loaded), and a row length without an unrolled kernel (7).
  for (const Case c : {Case{false, 0, 8}, Case{true, 0, 8}, Case{false, 1, 4}, Case{false, 0, 7}}) {
    INFO("vary actions " << c.vary_actions << ", terminals " << c.terminals << ", nonzeros "
                         << c.successors);
    const Mdp m = case_model(c, 40, 3, 0.9, 7);
    std::vector<double> v(40);
    mdptest::Rng rng(3);
    for (double& x : v) x = 10.0 * (rng.uniform() - 0.5);
    // Written out: each state's backup reads the values already updated this sweep.
    std::vector<double> expected = v;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (StateIndex s = 0; s < m.num_states(); ++s) {
      double best = 0.0;
      if (!m.is_terminal(s)) {
        best = -std::numeric_limits<double>::infinity();
        for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
          double sum = 0.0;
          for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
            sum += m.probabilities()[j] * expected[m.next_states()[j]];
          best = std::max(best, m.expected_rewards()[k] + m.discount() * sum);
        }
      }
      lo = std::min(lo, best - expected[s]);
      hi = std::max(hi, best - expected[s]);
      expected[s] = best;
    }
    Policy greedy(v.size(), kNoRow);
    double min_change = 0.0, max_change = 0.0;
    gauss_seidel_sweep(m, v, greedy, min_change, max_change);
    CHECK(v == expected);
    CHECK(min_change == lo);
    CHECK(max_change == hi);
  }
}

TEST_CASE("iterative evaluation through the compact copy of the policy's rows gives the same bits",
          "[solve][uniform]") {
  // 4 actions: the policy's rows are a quarter of the model's, so the automatic layout copies
  // them; `unblocked` reads them from the model as before. Rows of 3, 6 and 8 nonzeros take the
  // unrolled products over the copy, 7 the general one.
  for (const int n : {3, 6, 7, 8}) {
    INFO("nonzeros per row: " << n);
    const Mdp m = uniform_model(500, 4, n, 11);
    Policy pi(static_cast<std::size_t>(m.num_states()), kNoRow);
    for (StateIndex s = 0; s < m.num_states(); ++s) pi[s] = m.row_begin(s) + s % 4;
    StochasticPolicy mixed(static_cast<std::size_t>(m.num_rows()), 0.0);
    for (StateIndex s = 0; s < m.num_states(); ++s) {
      mixed[m.row_begin(s)] = 0.75;  // two of four rows: half the model's nonzeros
      mixed[m.row_begin(s) + 2] = 0.25;
    }
    for (const bool stochastic : {false, true}) {
      INFO("stochastic: " << stochastic);
      EvaluationOptions eo;
      eo.method = EvaluationMethod::iterative;
      eo.sweep.layout = SweepLayout::unblocked;
      const Evaluation plain =
          stochastic ? evaluate_policy(m, mixed, eo) : evaluate_policy(m, pi, eo);
      eo.sweep.layout = SweepLayout::automatic;
      const Evaluation compact =
          stochastic ? evaluate_policy(m, mixed, eo) : evaluate_policy(m, pi, eo);
      CHECK(compact.value == plain.value);
      CHECK(compact.iterations == plain.iterations);
      CHECK(compact.error_bound == plain.error_bound);
      CHECK(compact.error_bound <= 1e-10);
      // And against the direct solve, within the two certified bounds.
      eo.method = EvaluationMethod::direct;
      const Evaluation direct =
          stochastic ? evaluate_policy(m, mixed, eo) : evaluate_policy(m, pi, eo);
      for (StateIndex s = 0; s < m.num_states(); ++s)
        CHECK(std::abs(compact.value[s] - direct.value[s]) <=
              compact.error_bound + direct.error_bound);
    }
  }
}

TEST_CASE("a policy system's products and residuals read from its compact rows give the same bits",
          "[solve][uniform]") {
  // PolicySystem::multiply and residual_bound, from the model and from a CompactRows copy,
  // against y = x − γ Σ_i w_i Σ_j p_j x[next_j] written out here (each row summed from zero,
  // left to right, then weighted in the policy's order). Uniform rows of 3 and 8 nonzeros (the
  // unrolled kernels), 7 (the general one), 1–3 actions per state, and terminal states.
  for (const Case c : {Case{false, 0, 3}, Case{false, 0, 8}, Case{false, 0, 7}, Case{true, 0, 4},
                       Case{false, 2, 8}}) {
    INFO("vary actions " << c.vary_actions << ", terminals " << c.terminals << ", nonzeros "
                         << c.successors);
    const Mdp m = case_model(c, 300, 4, 0.9, 23);
    Policy pi(static_cast<std::size_t>(m.num_states()), kNoRow);
    StochasticPolicy mixed(static_cast<std::size_t>(m.num_rows()), 0.0);
    for (StateIndex s = 0; s < m.num_states(); ++s) {
      if (m.is_terminal(s)) continue;
      const RowIndex n = m.row_end(s) - m.row_begin(s);
      pi[s] = m.row_begin(s) + s % n;
      mixed[m.row_begin(s)] = n > 1 ? 0.75 : 1.0;
      if (n > 1) mixed[m.row_end(s) - 1] = 0.25;
    }
    mdptest::Rng rng(5);
    std::vector<double> x(static_cast<std::size_t>(m.num_states()));
    for (double& v : x) v = 20.0 * rng.uniform() - 10.0;
    for (const bool stochastic : {false, true}) {
      INFO("stochastic: " << stochastic);
      const PolicySystem sys = stochastic ? PolicySystem(m, mixed) : PolicySystem(m, pi);
      const CompactRows rows(sys);
      std::vector<double> expected(x.size());
      for (StateIndex s = 0; s < m.num_states(); ++s) {
        double acc = 0.0;
        const auto [b, e] = sys.state_range(s);
        for (std::size_t i = b; i < e; ++i) {
          const RowIndex k = sys.rows()[i];
          double row = 0.0;
          for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
            row += m.probabilities()[j] * x[m.next_states()[j]];
          acc += sys.weights()[i] * row;
        }
        expected[s] = x[s] - m.discount() * acc;
      }
      std::vector<double> from_model(x.size()), from_copy(x.size());
      sys.multiply(x.data(), from_model.data());
      sys.multiply(x.data(), from_copy.data(), &rows);
      CHECK(from_model == expected);
      CHECK(from_copy == expected);

      std::vector<double> r_model(x.size()), r_copy(x.size());
      const double bound_model = sys.residual_bound(x, &r_model);
      const double bound_copy = sys.residual_bound(x, &r_copy, false, &rows);
      CHECK(bound_copy == bound_model);
      CHECK(r_copy == r_model);
      double largest = 0.0;
      for (StateIndex s = 0; s < m.num_states(); ++s) {
        // The residual r_π − (I − γP_π)x: the same subtraction of the same product.
        CHECK(r_model[s] == (m.is_terminal(s) ? -x[s] : sys.rhs()[s] - expected[s]));
        largest = std::max(largest, std::abs(r_model[s]));
      }
      CHECK(bound_model >= largest);  // the bound adds the rounding allowance to it
      CHECK(sys.residual_bound(x, nullptr, true, &rows) == sys.residual_bound(x, nullptr, true));
    }
  }
}

TEST_CASE("the sampler's tables are the same built on one thread or two", "[env][uniform]") {
  // 6000 × 4 × 8 = 192 000 nonzeros: above the size from which the rows are built in parallel.
  const Mdp m = uniform_model(6000, 4, 8, 5);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const MdpSampler one(m);
  omp_set_num_threads(2);
  const MdpSampler two(m);
  omp_set_num_threads(saved);
  bool same = true;
  for (RowIndex k = 0; k < m.num_rows() && same; ++k)
    for (NonzeroIndex i = 0; i < m.nz_end(k) - m.nz_begin(k); ++i)
      same = same && one.slot_probability(k, i) == two.slot_probability(k, i);
  CHECK(same);
  // The same draws give the same outcomes, row by row.
  Rng r1(3), r2(3);
  for (RowIndex k = 0; k < m.num_rows(); k += 7) {
    const auto a = one.sample(k, r1), b = two.sample(k, r2);
    REQUIRE(a.next == b.next);
    REQUIRE(a.reward == b.reward);
  }
  // And every row's table assigns the model's probabilities.
  for (RowIndex k = 0; k < m.num_rows(); k += 97)
    for (NonzeroIndex i = 0; i < m.nz_end(k) - m.nz_begin(k); ++i)
      CHECK(two.slot_probability(k, i) == Approx(m.probabilities()[m.nz_begin(k) + i]));
}
