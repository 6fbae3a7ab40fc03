// The forest-management problem against pymdptoolbox's documented example, the
// maximisation-bias MDP's reward distribution, and the random generator's guarantees.

#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "mdp/model/error.hpp"
#include "mdp/problems/forest.hpp"
#include "mdp/problems/max_bias.hpp"
#include "mdp/problems/random_mdp.hpp"
#include "mdp/problems/registry.hpp"
#include "problems/dp_reference.hpp"

using namespace mdp;

namespace {

// P(s' | s, a) and R(s, a) of a model as dense tables, the toolbox's layout.
double prob(const Mdp& m, StateIndex s, ActionIndex a, StateIndex t) {
  const auto k = *m.find_row(s, a);
  for (auto j = m.nz_begin(k); j < m.nz_end(k); ++j)
    if (m.next_states()[j] == t) return m.probabilities()[j];
  return 0.0;
}

}  // namespace

TEST_CASE("forest: P and R are pymdptoolbox's forest() entry by entry", "[problems][forest]") {
  const Mdp m = problems::forest();
  // mdptoolbox.example.forest() documentation (S=3, r1=4, r2=2, p=0.1):
  //   P[0] = [[0.1, 0.9, 0], [0.1, 0, 0.9], [0.1, 0, 0.9]],  P[1] = [[1, 0, 0]] * 3,
  //   R = [[0, 0], [0, 1], [4, 2]].
  const double P[2][3][3] = {{{0.1, 0.9, 0}, {0.1, 0, 0.9}, {0.1, 0, 0.9}},
                             {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}}};
  const double R[3][2] = {{0, 0}, {0, 1}, {4, 2}};
  REQUIRE(m.num_states() == 3);
  CHECK(m.action_names() == std::vector<std::string>{"wait", "cut"});
  for (ActionIndex a = 0; a < 2; ++a)
    for (StateIndex s = 0; s < 3; ++s) {
      for (StateIndex t = 0; t < 3; ++t)
        CHECK(prob(m, s, a, t) == Approx(P[a][s][t]).margin(1e-15));
      CHECK(m.expected_rewards()[*m.find_row(s, a)] == R[s][a]);
    }
}

TEST_CASE("forest: the toolbox's documented value iteration and policy iteration results",
          "[problems][forest]") {
  // ValueIteration(P, R, 0.96) stops after 4 iterations with V = (5.93215488, 9.38815488,
  // 13.38815488) and policy (0, 0, 0): four Bellman sweeps from zero.
  problems::ForestParams fp;
  fp.gamma = 0.96;
  const Mdp m96 = problems::forest(fp);
  std::vector<double> v(3, 0.0);
  for (int i = 0; i < 4; ++i) {
    std::vector<double> next(3);
    for (StateIndex s = 0; s < 3; ++s)
      next[s] = std::max(mdptest::q_value(m96, v, *m96.find_row(s, 0)),
                         mdptest::q_value(m96, v, *m96.find_row(s, 1)));
    v = next;
  }
  CHECK(v[0] == Approx(5.93215488).margin(1e-8));
  CHECK(v[1] == Approx(9.38815488).margin(1e-8));
  CHECK(v[2] == Approx(13.38815488).margin(1e-8));
  for (StateIndex s = 0; s < 3; ++s) CHECK(mdptest::best_actions(m96, v, s, 0.0).front() == "wait");
  // PolicyIteration(P, R, 0.9) gives V = (26.244, 29.484, 33.484) and policy (0, 0, 0); that
  // is V* (mdplab's default discount is 0.9).
  const Mdp m = problems::forest();
  const auto vstar = mdptest::value_iteration_reference(m, 1e-13);
  CHECK(vstar[0] == Approx(26.244).margin(1e-9));
  CHECK(vstar[1] == Approx(29.484).margin(1e-9));
  CHECK(vstar[2] == Approx(33.484).margin(1e-9));
  for (StateIndex s = 0; s < 3; ++s)
    CHECK(mdptest::best_actions(m, vstar, s, 1e-9) == std::vector<std::string>{"wait"});
}

TEST_CASE("forest: large instances and parameter checks", "[problems][forest]") {
  const auto p = problems::make_problem("forest:states=1000000,p=0.05");
  const Mdp& m = p.mdp;
  CHECK(m.num_states() == 1'000'000);
  CHECK(m.num_rows() == 2'000'000);
  CHECK(m.num_nonzeros() == 3'000'000);
  CHECK(m.state_name(999'999) == "age999999");
  // p = 0 and p = 1 drop the zero entries rather than storing them.
  CHECK(problems::make_problem("forest:p=0").mdp.num_nonzeros() == 6);
  CHECK(problems::make_problem("forest:p=1").mdp.num_nonzeros() == 6);
  CHECK_THROWS_WITH(problems::make_problem("forest:states=1"),
                    Catch::Contains("states must be between 2 and"));
  CHECK_THROWS_WITH(problems::make_problem("forest:r1=0"), Catch::Contains("r1 must be positive"));
  CHECK_THROWS_WITH(problems::make_problem("forest:p=1.1"),
                    Catch::Contains("p must be a probability"));
}

TEST_CASE("max-bias: B's rewards have the normal's mean, variance and higher moments",
          "[problems][max-bias]") {
  const auto p = problems::make_problem("max-bias");
  const Mdp& m = p.mdp;
  CHECK(m.start_distribution()[0] == 1.0);
  const StateIndex B = mdptest::state_named(m, "B");
  CHECK(m.num_actions_in(B) == 10);
  for (auto k = m.row_begin(B); k < m.row_end(B); ++k) {
    // Moments of the reward distribution against N(-0.1, 1): E[(X-μ)^n] = 0, 1, 0, 3, 0, 15.
    double moment[7] = {};
    for (auto j = m.nz_begin(k); j < m.nz_end(k); ++j) {
      REQUIRE(m.is_terminal(m.next_states()[j]));
      const double z = m.rewards()[j] + 0.1;
      for (int n = 0; n < 7; ++n) moment[n] += m.probabilities()[j] * std::pow(z, n);
    }
    CHECK(m.expected_rewards()[k] == Approx(-0.1).margin(1e-14));
    const double normal[7] = {1, 0, 1, 0, 3, 0, 15};
    for (int n = 0; n < 7; ++n) CHECK(moment[n] == Approx(normal[n]).margin(1e-12));
  }
  // Q*(A, left) = -0.1 < Q*(A, right) = 0: going right is optimal, by exactly 0.1.
  const auto v = mdptest::value_iteration_reference(m, 1e-15);
  CHECK(v[B] == Approx(-0.1).margin(1e-14));
  CHECK(mdptest::best_actions(m, v, 0, 1e-12) == std::vector<std::string>{"right"});
  // The Gauss–Hermite rule integrates polynomials below degree 2n exactly.
  const auto [x, w] = problems::gauss_hermite_normal(3);
  CHECK(x[2] == Approx(std::sqrt(3.0)));
  CHECK(w[1] == Approx(2.0 / 3.0));
  CHECK_THROWS_WITH(problems::make_problem("max-bias:nodes=0"),
                    Catch::Contains("nodes must be between 1 and 20"));
  CHECK(problems::make_problem("max-bias:stddev=0").mdp.num_states() == 4);
}

TEST_CASE("random: reproducible, independent of the thread count, rows sum to 1",
          "[problems][random]") {
  problems::RandomMdpParams rp;
  rp.states = 5000;  // five blocks of random streams
  rp.actions = 3;
  rp.branching = 6;
  rp.seed = 42;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Mdp one = problems::random_mdp(rp);
  omp_set_num_threads(std::max(2, threads));
  const Mdp many = problems::random_mdp(rp);
  omp_set_num_threads(threads);
  CHECK(one.data().next_state == many.data().next_state);
  CHECK(one.data().probability == many.data().probability);
  CHECK(one.data().reward == many.data().reward);
  CHECK(one.num_rows() == 15000);
  CHECK(one.num_nonzeros() == 90000);
  for (RowIndex k = 0; k < one.num_rows(); ++k) {
    double sum = 0.0;
    std::set<StateIndex> successors;
    for (auto j = one.nz_begin(k); j < one.nz_end(k); ++j) {
      sum += one.probabilities()[j];
      successors.insert(one.next_states()[j]);
      REQUIRE(one.probabilities()[j] > 0.0);
      REQUIRE(one.rewards()[j] >= 0.0);
      REQUIRE(one.rewards()[j] < 1.0);
    }
    REQUIRE(successors.size() == 6);
    REQUIRE(sum == Approx(1.0).margin(1e-14));
  }
  // Another seed gives another model; the same seed through the registry the same one.
  rp.seed = 43;
  CHECK(problems::random_mdp(rp).data().next_state != one.data().next_state);
  const auto reg = problems::make_problem("random:states=5000,actions=3,branching=6,seed=42");
  CHECK(reg.mdp.data().probability == one.data().probability);
  // Successors are spread over the whole state space (a uniform draw: the mean index is near
  // S/2; its standard error is S/sqrt(12 · 90000) ≈ 5).
  double mean = 0.0;
  for (StateIndex t : one.next_states()) mean += t;
  mean /= static_cast<double>(one.num_nonzeros());
  CHECK(std::abs(mean - 2499.5) < 30.0);
  // branching = states: every row lists every state.
  CHECK(problems::make_problem("random:states=7,branching=7").mdp.num_nonzeros() == 7 * 4 * 7);
}

TEST_CASE("random: parameters are validated", "[problems][random][errors]") {
  CHECK_THROWS_WITH(problems::make_problem("random:states=0"),
                    Catch::Contains("states must be between 1 and"));
  CHECK_THROWS_WITH(problems::make_problem("random:states=5,branching=6"),
                    Catch::Contains("branching must be between 1 and 5"));
  CHECK_THROWS_WITH(problems::make_problem("random:gamma=1"),
                    Catch::Contains("gamma must be in (0, 1)"));
  CHECK_THROWS_WITH(problems::make_problem("random:seed=-3"),
                    Catch::Contains("seed must be non-negative"));
  CHECK_THROWS_WITH(problems::make_problem("random:states=3000000000"),
                    Catch::Contains("states must be between 1 and 2147483647"));
}
