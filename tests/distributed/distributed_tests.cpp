// The distributed solvers against the serial ones, run under mpiexec on 1, 2 and 3 ranks
// (tests/distributed/CMakeLists.txt). Every rank runs every test case in the same order, since
// the solvers are collective; assertions are CHECKs (never REQUIRE), so that a failure on one
// rank cannot leave the others waiting in a collective call. Rank 0 holds the gathered result
// and does the comparisons; the other ranks' output is discarded.
//
// The references are independent of the distributed code: the serial solvers of lib/mdp/solve
// (policy iteration with an exact linear solve for the values), and closed forms for the
// two-state cycle and the single state.
//
// The properties, for every state s:
//  * |v_dist(s) − v_serial(s)| ≤ e_dist + e_serial (both are within their bound of V*);
//  * where the serial Q-gap g(s) = Q(s, a*) − max_{a≠a*} Q(s, a) exceeds 2(e_dist + e_serial),
//    both policies take a*: a policy π with V* − v_π ≤ δ cannot take an action whose Q* is
//    more than δ below the best (v_π(s) = Q^π(s, a) ≤ Q*(s, a)), the greedy policies of both
//    solvers have δ ≤ 2e (bounds.hpp), and the computed gap is within 2γ e_serial of Q*'s.

#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <iostream>
#include <streambuf>

#include <cstdio>
#include <filesystem>

#include "mdp/distributed/block.hpp"
#include "mdp/distributed/generate.hpp"
#include "mdp/distributed/mdpb_parallel.hpp"
#include "mdp/distributed/session.hpp"
#include "mdp/distributed/solver.hpp"
#include "mdp/io/mdpb.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/problems/forest.hpp"
#include "mdp/problems/gridworld.hpp"
#include "mdp/problems/random_mdp.hpp"
#include "mdp/problems/state_ranges.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/util/random.hpp"

namespace dist = mdp::distributed;

namespace {

int world_rank = 0;
int world_size = 1;

mdp::Solution serial_reference(const mdp::Mdp& m) {
  mdp::SolveOptions so;
  so.epsilon = 1e-9;
  so.record_trace = false;
  return mdp::solve(m, mdp::SolveMethod::policy_iteration, so);
}

dist::DistributedSolution solve_distributed(const mdp::Mdp& m, mdp::SolveMethod method,
                                            double epsilon) {
  const dist::StateBlock block = dist::scatter_model(world_rank == 0 ? &m : nullptr);
  dist::DistributedOptions o;
  o.method = method;
  o.solve.epsilon = epsilon;
  o.solve.record_trace = false;
  return dist::solve(block, o);
}

// The two properties of the header comment, checked on rank 0.
void check_against_serial(const mdp::Mdp& m, const mdp::Solution& ref,
                          const dist::DistributedSolution& ds) {
  if (world_rank != 0) return;
  const mdp::Solution& sol = ds.solution;
  CHECK(sol.value.size() == static_cast<std::size_t>(m.num_states()));
  CHECK(sol.policy.size() == static_cast<std::size_t>(m.num_states()));
  if (sol.value.size() != static_cast<std::size_t>(m.num_states())) return;
  const double both = ref.error_bound + sol.error_bound;
  const auto q = mdp::q_values(m, ref.value);
  int within = 0, gaps = 0, agree = 0;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const double diff = std::abs(sol.value[s] - ref.value[s]);
    if (diff <= both)
      ++within;
    else
      INFO("state " << s << ": |" << sol.value[s] << " - " << ref.value[s] << "| = " << diff
                    << " > " << both);
    CHECK(sol.lower[s] <= sol.value[s]);
    CHECK(sol.value[s] <= sol.upper[s]);
    if (m.is_terminal(s)) {
      CHECK(sol.policy[s] == mdp::kNoRow);
      continue;
    }
    CHECK(sol.policy[s] >= m.row_begin(s));
    CHECK(sol.policy[s] < m.row_end(s));
    mdp::RowIndex best = m.row_begin(s);
    for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
      if (q[k] > q[best]) best = k;
    double second = -std::numeric_limits<double>::infinity();
    for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k)
      if (k != best) second = std::max(second, q[k]);
    if (q[best] - second > 2.0 * both) {
      ++gaps;
      if (sol.policy[s] == best && ref.policy[s] == best) ++agree;
    }
    // The optimal-action sets contain every action the serial reference calls optimal.
    if (ds.optimal.size() == static_cast<std::size_t>(m.num_states()))
      CHECK(std::find(ds.optimal[s].begin(), ds.optimal[s].end(), best) != ds.optimal[s].end());
  }
  CHECK(within == m.num_states());
  CHECK(agree == gaps);
}

// A random model with 1 to 3 actions per state (a random subset of 4 names) and some terminal
// states: per-state action sets as the serial model allows them.
mdp::Mdp ragged_model(double gamma) {
  mdp::MdpBuilder b;
  const mdp::StateIndex S = 40;
  b.add_states(S);
  for (int a = 0; a < 4; ++a) b.add_action("a" + std::to_string(a));
  mdp::Rng rng(7, 0);
  for (mdp::StateIndex s = 0; s < S; ++s) {
    if (s % 7 == 3) {
      b.set_terminal(s);
      continue;
    }
    const int first = static_cast<int>(rng.uniform() * 4), count = 1 + s % 3;
    for (int i = 0; i < count; ++i) {
      const int a = (first + i) % 4;
      // Three successors (distinct), one of them far away so that blocks exchange values.
      const mdp::StateIndex t[3] = {static_cast<mdp::StateIndex>((s + 1 + a) % S),
                                    static_cast<mdp::StateIndex>((s + S / 2 + a) % S),
                                    static_cast<mdp::StateIndex>((s * 7 + 3 + a) % S)};
      double w[3] = {0.2 + rng.uniform(), 0.2 + rng.uniform(), 0.2 + rng.uniform()};
      if (t[2] == t[0] || t[2] == t[1]) w[2] = 0.0;
      if (t[1] == t[0]) w[1] = 0.0;
      const double total = w[0] + w[1] + w[2];
      for (int j = 0; j < 3; ++j)
        if (w[j] > 0.0) b.add_transition(s, a, t[j], w[j] / total, rng.uniform() - 0.3);
    }
  }
  b.set_discount(gamma);
  return b.build();
}

// Two states, one action each, each leading to the other: with two ranks every successor of a
// rank's state lives on the other rank. V(0) = (r0 + γ r1)/(1 − γ²).
mdp::Mdp two_state_cycle(double gamma) {
  mdp::MdpBuilder b;
  b.add_states(2);
  const auto go = b.add_action("go");
  b.add_transition(0, go, 1, 1.0, 1.0);
  b.add_transition(1, go, 0, 1.0, 3.0);
  b.set_discount(gamma);
  return b.build();
}

const mdp::SolveMethod kMethods[] = {mdp::SolveMethod::value_iteration,
                                     mdp::SolveMethod::modified_policy_iteration,
                                     mdp::SolveMethod::policy_iteration};

}  // namespace

TEST_CASE("distributed: random models at discount 0.99 and 0.999, every method") {
  for (const double gamma : {0.99, 0.999}) {
    mdp::problems::RandomMdpParams p;
    p.states = 150;
    p.actions = 3;
    p.branching = 5;
    p.seed = 11;
    p.gamma = gamma;
    const mdp::Mdp m = mdp::problems::random_mdp(p);
    const mdp::Solution ref = serial_reference(m);
    for (const auto method : kMethods) {
      INFO("gamma " << gamma << ", method " << mdp::to_string(method));
      const auto ds = solve_distributed(m, method, 1e-6);
      CHECK(ds.solution.error_bound <= 1e-6);
      check_against_serial(m, ref, ds);
    }
  }
}

TEST_CASE("distributed: per-state action sets and terminal states") {
  const mdp::Mdp m = ragged_model(0.95);
  REQUIRE(m.num_terminal_states() > 0);  // the same on every rank: no hang
  const mdp::Solution ref = serial_reference(m);
  for (const auto method : kMethods) {
    INFO("method " << mdp::to_string(method));
    const auto ds = solve_distributed(m, method, 1e-7);
    check_against_serial(m, ref, ds);
    if (world_rank == 0 && ds.solution.value.size() == 40) {
      for (mdp::StateIndex s = 3; s < 40; s += 7) CHECK(ds.solution.value[s] == 0.0);
    }
  }
}

TEST_CASE("distributed: a two-state cycle whose successors live on the other rank") {
  const double gamma = 0.9;
  const mdp::Mdp m = two_state_cycle(gamma);
  const double v0 = (1.0 + gamma * 3.0) / (1.0 - gamma * gamma),
               v1 = (3.0 + gamma * 1.0) / (1.0 - gamma * gamma);
  const mdp::Solution ref = serial_reference(m);
  for (const auto method : kMethods) {
    INFO("method " << mdp::to_string(method));
    const auto ds = solve_distributed(m, method, 1e-8);
    check_against_serial(m, ref, ds);
    if (world_rank == 0 && ds.solution.value.size() == 2) {
      CHECK(std::abs(ds.solution.value[0] - v0) <= ds.solution.error_bound);
      CHECK(std::abs(ds.solution.value[1] - v1) <= ds.solution.error_bound);
      CHECK(ds.report.first_state == (world_size == 1 ? std::vector<mdp::StateIndex>{0, 2}
                                      : world_size == 2
                                          ? std::vector<mdp::StateIndex>{0, 1, 2}
                                          : std::vector<mdp::StateIndex>{0, 1, 2, 2}));
      // With two ranks or more each state is alone on its rank: every successor is remote.
      if (world_size >= 2) {
        CHECK(ds.report.halo[0] == 1);
        CHECK(ds.report.halo[1] == 1);
      }
    }
  }
}

TEST_CASE("distributed: more ranks than states") {
  mdp::MdpBuilder b;
  b.add_states(1);
  const auto a = b.add_action("loop");
  const auto c = b.add_action("worse");
  b.add_transition(0, a, 0, 1.0, 2.0);
  b.add_transition(0, c, 0, 1.0, 1.0);
  b.set_discount(0.8);
  const mdp::Mdp m = b.build();
  const mdp::Solution ref = serial_reference(m);
  for (const auto method : kMethods) {
    INFO("method " << mdp::to_string(method));
    const auto ds = solve_distributed(m, method, 1e-9);
    check_against_serial(m, ref, ds);
    if (world_rank == 0 && ds.solution.value.size() == 1) {
      CHECK(std::abs(ds.solution.value[0] - 10.0) <= ds.solution.error_bound + 1e-12);
      CHECK(ds.report.first_state.size() == static_cast<std::size_t>(world_size) + 1);
    }
  }
}

TEST_CASE("distributed: policy evaluation agrees with the serial evaluation") {
  mdp::problems::RandomMdpParams p;
  p.states = 200;
  p.actions = 2;
  p.branching = 4;
  p.seed = 5;
  p.gamma = 0.99;
  const mdp::Mdp m = mdp::problems::random_mdp(p);
  mdp::Policy policy(static_cast<std::size_t>(m.num_states()));
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) policy[s] = m.row_begin(s) + s % 2;
  const mdp::Evaluation ref = mdp::evaluate_policy(m, policy);
  const dist::StateBlock block = dist::scatter_model(world_rank == 0 ? &m : nullptr);
  const auto rows = dist::scatter_policy(block, world_rank == 0 ? &policy : nullptr);
  const auto de = dist::evaluate(block, rows, 1e-9, 10000);
  CHECK(de.error_bound <= 1e-9);
  // A row that is not its state's, on the last rank only: an error on every rank, no hang.
  std::vector<mdp::RowIndex> bad = rows;
  if (world_rank == world_size - 1 && !bad.empty()) bad.back() = -7;
  CHECK_THROWS_WITH(dist::evaluate(block, bad, 1e-9, 10000),
                    Catch::Contains("not one of its rows"));
  if (world_rank == 0) {
    CHECK(de.value.size() == ref.value.size());
    if (de.value.size() == ref.value.size())
      for (std::size_t s = 0; s < ref.value.size(); ++s)
        CHECK(std::abs(de.value[s] - ref.value[s]) <= de.error_bound + ref.error_bound);
  }
}

namespace {

// A random stochastic policy (what a policy file with probabilities gives): in each state a
// random subset of its actions (at least one) with random weights, normalised; the rest 0.
mdp::StochasticPolicy random_stochastic_policy(const mdp::Mdp& m, std::uint64_t seed) {
  mdp::Rng rng(seed, 0);
  mdp::StochasticPolicy pi(static_cast<std::size_t>(m.num_rows()), 0.0);
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    double total = 0.0;
    for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) {
      pi[k] = (k == m.row_begin(s) || rng.uniform() < 0.6) ? 0.1 + rng.uniform() : 0.0;
      total += pi[k];
    }
    for (mdp::RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) pi[k] /= total;
  }
  return pi;
}

// The uniform policy of a block, computed by each rank for its own rows as the CLI does for a
// generated problem (the serial uniform_policy's formula, 1/n per row).
std::vector<double> uniform_rows(const dist::StateBlock& b) {
  std::vector<double> w(static_cast<std::size_t>(b.num_local_rows()));
  for (mdp::StateIndex i = 0; i < b.num_local_states(); ++i)
    for (mdp::RowIndex k = b.state_rows[i]; k < b.state_rows[i + 1]; ++k)
      w[static_cast<std::size_t>(k)] =
          1.0 / static_cast<double>(b.state_rows[i + 1] - b.state_rows[i]);
  return w;
}

// The distributed evaluation of `pi` against the serial evaluate_policy (UMFPACK with
// refinement for these sizes: an independent solver): within the sum of both certified
// bounds in every state, and 0 in terminal states.
void check_stochastic_evaluation(const mdp::Mdp& m, const mdp::StochasticPolicy& pi,
                                 const dist::StateBlock& block, const std::vector<double>& rows) {
  const mdp::Evaluation ref = mdp::evaluate_policy(m, pi);
  const auto de = dist::evaluate_stochastic(block, rows, 1e-9, 10000);
  CHECK(de.error_bound <= 1e-9);
  CHECK(de.error_bound > 0.0);
  CHECK(de.inverse_norm >= 1.0 / (1.0 - m.discount()));
  if (world_rank != 0) return;
  CHECK(de.value.size() == ref.value.size());
  if (de.value.size() != ref.value.size()) return;
  int within = 0;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
    const double diff = std::abs(de.value[s] - ref.value[s]);
    if (diff <= de.error_bound + ref.error_bound)
      ++within;
    else
      INFO("state " << s << ": |" << de.value[s] << " - " << ref.value[s] << "| = " << diff);
    if (m.is_terminal(s)) CHECK(de.value[s] == 0.0);
  }
  CHECK(within == m.num_states());
}

}  // namespace

TEST_CASE("distributed: stochastic policies are evaluated as the serial evaluation does") {
  mdp::problems::RandomMdpParams p;
  p.states = 300;
  p.actions = 3;
  p.branching = 5;
  p.seed = 11;
  p.gamma = 0.99;
  const mdp::Mdp random = mdp::problems::random_mdp(p);
  const mdp::Mdp ragged = ragged_model(0.95);
  REQUIRE(ragged.num_terminal_states() > 0);
  for (const mdp::Mdp* m : {&random, &ragged}) {
    INFO(m->num_states() << " states");
    const dist::StateBlock block = dist::scatter_model(world_rank == 0 ? m : nullptr);
    // uniform, each rank its own rows
    check_stochastic_evaluation(*m, mdp::uniform_policy(*m), block, uniform_rows(block));
    // a random policy, read on rank 0 and scattered row by row
    const mdp::StochasticPolicy pi = random_stochastic_policy(*m, 3);
    check_stochastic_evaluation(*m, pi, block,
                                dist::scatter_row_values(block, world_rank == 0 ? &pi : nullptr));
  }
  // A generated gridworld (slip, walls, holes and goals: terminal states), never whole on a rank.
  const std::string spec = "gridworld:map=frozenlake-8x8";
  const auto gen = mdp::problems::state_range_builder(spec);
  REQUIRE(gen.has_value());
  const mdp::Mdp grid = mdp::problems::make_problem(spec).mdp;
  REQUIRE(grid.num_terminal_states() > 0);
  const dist::StateBlock gb = dist::generate_block(gen->states, gen->nonzeros, gen->rows);
  check_stochastic_evaluation(grid, mdp::uniform_policy(grid), gb, uniform_rows(gb));
  const mdp::StochasticPolicy gpi = random_stochastic_policy(grid, 4);
  check_stochastic_evaluation(grid, gpi, gb,
                              dist::scatter_row_values(gb, world_rank == 0 ? &gpi : nullptr));
  // A Krylov budget too small for the tolerance is an error naming max_iterations, not a bound
  // quietly above the tolerance (the rounding floor of γ 0.99 is far below 1e-9 here).
  CHECK_THROWS_WITH(dist::evaluate_stochastic(gb, uniform_rows(gb), 1e-9, 1),
                    Catch::Contains("raise the tolerance or max_iterations"));
  // A bad probability on one rank is an error on every rank (no hang).
  std::vector<double> bad = uniform_rows(gb);
  if (world_rank == world_size - 1 && !bad.empty()) bad.back() = 2.0;
  CHECK_THROWS_WITH(dist::evaluate_stochastic(gb, bad, 1e-9, 10000),
                    Catch::Contains("sum to") || Catch::Contains("not a probability"));
}

TEST_CASE("distributed: blocks balanced by nonzeros") {
  // Weights 1+nz: 10 states of 9 nonzeros then 10 of 0 → total 110; two parts split at 55,
  // which the first five and a half heavy states reach: the second block starts at state 6.
  std::vector<mdp::NonzeroIndex> nz(20, 0);
  for (int s = 0; s < 10; ++s) nz[s] = 9;
  const auto first = dist::balance_by_nonzeros(nz, 2);
  CHECK(first == std::vector<mdp::StateIndex>{0, 6, 20});
  const auto many = dist::balance_by_nonzeros(std::vector<mdp::NonzeroIndex>{3}, 3);
  CHECK(many.front() == 0);
  CHECK(many.back() == 1);
  // Every rank but one is empty, and the blocks still cover the single state.
  int nonempty = 0;
  for (std::size_t r = 0; r + 1 < many.size(); ++r) nonempty += many[r + 1] > many[r] ? 1 : 0;
  CHECK(nonempty == 1);
}

TEST_CASE("distributed: a binary file is read in parallel into the blocks rank 0 would send") {
  // One file per rank count: ctest runs the 1-, 2- and 3-rank tests side by side.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("mdplab_parallel_read_" + std::to_string(world_size) + ".mdpb"))
                               .string();
  const mdp::Mdp m = ragged_model(0.9);
  dist::collective([&] {
    if (world_rank == 0) mdp::write_mdpb(m, path);
  });  // also the barrier: the file is complete before anyone reads it
  const dist::StateBlock sent = dist::scatter_model(world_rank == 0 ? &m : nullptr);
  const dist::StateBlock read = dist::read_mdpb_block(path);
  CHECK(read.first_state == sent.first_state);
  CHECK(read.first_row == sent.first_row);
  CHECK(read.global_states == sent.global_states);
  CHECK(read.global_rows == sent.global_rows);
  CHECK(read.global_nonzeros == sent.global_nonzeros);
  CHECK(read.state_rows == sent.state_rows);
  CHECK(read.row_action == sent.row_action);
  CHECK(read.row_nonzeros == sent.row_nonzeros);
  CHECK(read.next_state == sent.next_state);
  CHECK(read.probability == sent.probability);
  CHECK(read.reward == sent.reward);
  CHECK(read.state_names == sent.state_names);
  CHECK(read.action_names == sent.action_names);
  CHECK(read.discount == sent.discount);
  // The blocks tile the model: their sizes add up to the whole.
  long long states = read.num_local_states(), nonzeros = read.num_local_nonzeros();
  states = dist::gather_partition(read).back();
  CHECK(states == m.num_states());
  (void)nonzeros;
  // And a truncated file gives the same error on every rank instead of a hang.
  dist::collective([&] {
    if (world_rank == 0) std::filesystem::resize_file(path, std::filesystem::file_size(path) - 8);
  });
  CHECK_THROWS_WITH(dist::read_mdpb_block(path), Catch::Contains("truncated"));
  dist::collective([&] {
    if (world_rank == 0) std::remove(path.c_str());
  });
}

namespace {

// The serial model's nonzeros per state, for the reference partition.
std::vector<mdp::NonzeroIndex> serial_nonzeros(const mdp::Mdp& m) {
  std::vector<mdp::NonzeroIndex> nz;
  for (mdp::StateIndex s = 0; s < m.num_states(); ++s)
    nz.push_back(m.nz_begin(m.row_end(s)) - m.nz_begin(m.row_begin(s)));
  return nz;
}

// Array for array (bitwise: == on doubles), a generated block against the same states of the
// serial model.
void check_same_block(const dist::StateBlock& got, const dist::StateBlock& want) {
  CHECK(got.global_states == want.global_states);
  CHECK(got.global_rows == want.global_rows);
  CHECK(got.global_nonzeros == want.global_nonzeros);
  CHECK(got.first_state == want.first_state);
  CHECK(got.first_row == want.first_row);
  CHECK(got.state_rows == want.state_rows);
  CHECK(got.row_action == want.row_action);
  CHECK(got.row_nonzeros == want.row_nonzeros);
  CHECK(got.next_state == want.next_state);
  CHECK(got.probability == want.probability);
  CHECK(got.reward == want.reward);
  CHECK(got.state_names == want.state_names);
  CHECK(got.action_names == want.action_names);
  CHECK(got.discount == want.discount);
  CHECK(got.name == want.name);
}

// Generates this rank's block from `gen`, recording every range the generator is asked for,
// and checks it against the serial model `m`: the partition is `balance_by_nonzeros` of the
// serial counts, the block is `block_of(m, first, last)`, and no rank asks the generator for
// more than its own rows (the whole model is never built on this path when there are 2 ranks
// or more) or counts more than its even share of the states.
dist::StateBlock check_generated(const mdp::Mdp& m, mdp::StateIndex states,
                                 const dist::NonzeroCounter& nonzeros,
                                 const dist::RangeBuilder& rows) {
  std::vector<std::pair<mdp::StateIndex, mdp::StateIndex>> built, counted;
  const dist::StateBlock b = dist::generate_block(
      states,
      [&](mdp::StateIndex f, mdp::StateIndex l) {
        counted.emplace_back(f, l);
        return nonzeros(f, l);
      },
      [&](mdp::StateIndex f, mdp::StateIndex l) {
        built.emplace_back(f, l);
        return rows(f, l);
      });
  const std::vector<mdp::StateIndex> partition = dist::gather_partition(b);
  CHECK(partition == dist::balance_by_nonzeros(serial_nonzeros(m), world_size));
  const auto r = static_cast<std::size_t>(world_rank);
  check_same_block(b, dist::block_of(m, partition[r], partition[r + 1]));
  CHECK(built.size() == 1);
  if (!built.empty()) CHECK(built[0] == std::make_pair(partition[r], partition[r + 1]));
  CHECK(counted.size() == 1);
  const long long S = states;
  if (!counted.empty())
    CHECK(counted[0] ==
          std::make_pair(static_cast<mdp::StateIndex>(S * world_rank / world_size),
                         static_cast<mdp::StateIndex>(S * (world_rank + 1) / world_size)));
  return b;
}

// A map with everything a gridworld can have: walls, slip, a cliff back to the uniform start,
// a teleport, goal, hole and terminal cells, and a bump reward.
constexpr const char* kEveryCellMap = R"(gamma = 0.93
step = -0.5
bump = -2
slip = 0.3
cliff = -20
goal = 5
hole = -3
teleport = A a 4
start = uniform
..#..A...
.#...#.a.
..CC..H..
T...#...G
)";

}  // namespace

TEST_CASE("distributed: random blocks are generated in place, bit for bit the serial rows") {
  // 2500 states: not a multiple of 1024, and the 2- and 3-rank partitions (equal weights: cuts
  // near 1250, 833 and 1667) split streams' blocks of 1024 states.
  const std::string spec = "random:states=2500,actions=3,branching=4,seed=9,gamma=0.95";
  const auto gen = mdp::problems::state_range_builder(spec);
  REQUIRE(gen.has_value());
  const mdp::Mdp m = mdp::problems::make_problem(spec).mdp;
  const dist::StateBlock b = check_generated(m, gen->states, gen->nonzeros, gen->rows);
  // On every rank count: ranges inside one stream block, across two, and at the very end.
  for (const auto& [f, l] : std::vector<std::pair<int, int>>{
           {0, 0}, {1000, 2100}, {1025, 1030}, {2047, 2049}, {2400, 2500}, {0, 2500}})
    check_same_block(gen->rows(f, l), mdp::slice_of(m, f, l));
  // And a solve through the generated blocks agrees with the serial solve.
  const mdp::Solution ref = serial_reference(m);
  dist::DistributedOptions o;
  o.method = mdp::SolveMethod::policy_iteration;
  o.solve.epsilon = 1e-7;
  o.solve.record_trace = false;
  const auto ds = dist::solve(b, o);
  CHECK(ds.solution.error_bound <= 1e-7);
  check_against_serial(m, ref, ds);
}

TEST_CASE("distributed: forest blocks are generated in place") {
  for (const std::string spec : {"forest:states=1000,p=0.05,gamma=0.97", "forest:states=7,p=0"}) {
    INFO(spec);
    const auto gen = mdp::problems::state_range_builder(spec);
    REQUIRE(gen.has_value());
    const mdp::Mdp m = mdp::problems::make_problem(spec).mdp;
    const dist::StateBlock b = check_generated(m, gen->states, gen->nonzeros, gen->rows);
    dist::DistributedOptions o;
    o.method = mdp::SolveMethod::value_iteration;
    o.solve.epsilon = 1e-6;
    o.solve.record_trace = false;
    check_against_serial(m, serial_reference(m), dist::solve(b, o));
  }
}

TEST_CASE("distributed: gridworld blocks are generated in place, every kind of cell") {
  // The serial gridworld goes through MdpBuilder; the ranges merge duplicates themselves.
  for (const std::string spec : {"gridworld:map=frozenlake-8x8", "gridworld:map=sb-3.5",
                                 "gridworld:map=dyna-maze,slip=0.2"}) {
    INFO(spec);
    const auto gen = mdp::problems::state_range_builder(spec);
    REQUIRE(gen.has_value());
    CHECK(gen->grid.has_value());
    const mdp::Mdp m = mdp::problems::make_problem(spec).mdp;
    check_generated(m, gen->states, gen->nonzeros, gen->rows);
  }
  const mdp::problems::GridMap map = mdp::problems::parse_grid_map(kEveryCellMap, "every-cell");
  const mdp::Mdp m = mdp::problems::gridworld(map).mdp;
  const mdp::problems::GridworldRows grid(map);
  const dist::StateBlock b = check_generated(
      m, grid.num_states(), [&](auto f, auto l) { return grid.nonzeros(f, l); },
      [&](auto f, auto l) { return grid.rows(f, l); });
  dist::DistributedOptions o;
  o.method = mdp::SolveMethod::modified_policy_iteration;
  o.solve.epsilon = 1e-7;
  o.solve.record_trace = false;
  check_against_serial(m, serial_reference(m), dist::solve(b, o));
}

TEST_CASE("distributed: the problems without range builders say so") {
  CHECK_FALSE(mdp::problems::state_range_builder("recycling-robot").has_value());
  CHECK_THROWS_WITH(mdp::problems::state_range_builder("random:states=0"),
                    Catch::Contains("states must be between 1"));
}

int main(int argc, char** argv) {
  dist::Session session({});
  world_rank = session.rank();
  world_size = session.size();
  static struct : std::streambuf {
    int overflow(int c) override { return c; }
  } discard;
  if (world_rank != 0) {
    std::cout.rdbuf(&discard);
    std::cerr.rdbuf(&discard);
  }
  const int failed = Catch::Session().run(argc, argv);
  // Every rank's verdict counts: mpiexec fails when any rank fails.
  return failed == 0 ? 0 : 1;
}

TEST_CASE("distributed: gathering to rank 0 in int-sized messages gives the same entries") {
  // Rank r holds 2r + 1 entries (r·100 + i). With the limit lowered to 3 entries, the gathered
  // total exceeds it on 2 and 3 ranks and the entries arrive in messages of at most 3, the path
  // a value vector of more than 2³¹ states takes; the concatenation written out here is what
  // both paths must give.
  std::vector<double> mine;
  for (int i = 0; i < 2 * world_rank + 1; ++i) mine.push_back(world_rank * 100.0 + i);
  std::vector<double> expected;
  for (int r = 0; r < world_size; ++r)
    for (int i = 0; i < 2 * r + 1; ++i) expected.push_back(r * 100.0 + i);
  for (const std::int64_t limit : {std::int64_t{3}, std::int64_t{1}, std::int64_t{1} << 31}) {
    INFO("limit " << limit);
    const std::vector<double> all = mdp::distributed::gather_values_to_root(mine, limit);
    if (world_rank == 0)
      CHECK(all == expected);
    else
      CHECK(all.empty());
  }
}
