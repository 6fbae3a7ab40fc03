// Every real Cassandra model in ../shared/data/cassandra: all methods agree with each other to
// within their certified bounds. (Every problem of the library is covered the same way, with its
// presets and the optimality of each method's policy, in tests/problems/test_every_method.cpp.)

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>

#include "mdp/io/cassandra.hpp"
#include "mdp/model/error.hpp"
#include "mdp/solve/solver.hpp"
#include "support/shared_data.hpp"

using namespace mdp;

namespace {

// The tightest epsilon that can be certified depends on the model: every certified bound
// carries the rounding of a backup, about (n + 3) u (max|r| + max|V|) with u = 1.1e-16 and n
// the longest row, amplified by 1/(1 - gamma) (bounds.hpp), and value iteration needs its
// half-width, including that allowance, below epsilon / 2. 8 (n + 4) u (1 + max|V|)/(1 - gamma)
// covers it; it is 1e-10 or less for most models, 1.1e-8 for aloha-10max (gamma 0.999,
// V ~ 570) and 2.5e-9 for Jack's car rental (rows of 441 successors, V ~ 640).
double epsilon_for(const Mdp& m, const Solution& reference) {
  double vmax = 0;
  for (double v : reference.value) vmax = std::max(vmax, std::abs(v));
  NonzeroIndex longest = 0;
  for (RowIndex k = 0; k < m.num_rows(); ++k)
    longest = std::max(longest, m.nz_end(k) - m.nz_begin(k));
  const double horizon = m.discount() < 1.0 ? 1.0 / (1.0 - m.discount()) : 1.0;
  const double u = 1.1102230246251565e-16;
  return std::max(1e-10, 8.0 * static_cast<double>(longest + 4) * u * (1.0 + vmax) * horizon);
}

// Clp's simplex takes 20-75 s on Jack's car rental (4221 rows, 1.9e6 nonzeros) and on the
// default random problem (4000 rows): too long for the suite, so the LP is checked here only up
// to 3000 rows and 2e5 nonzeros (tests/problems/test_every_method.cpp runs smaller instances).
bool lp_in_budget(const Mdp& m) {
  return m.num_rows() <= 3000 && m.num_nonzeros() <= 200'000;
}

void all_methods_agree(const Mdp& m, const std::string& what) {
  SolveOptions ro;
  ro.epsilon = 1e-6;
  const Solution first = solve(m, SolveMethod::policy_iteration, ro);
  SolveOptions o;
  o.epsilon = epsilon_for(m, first);
  const Solution ref = solve(m, SolveMethod::policy_iteration, o);
  for (const auto& method : solver_methods()) {
    if (method == SolveMethod::linear_programming && !lp_in_budget(m)) continue;
    INFO(what << " method " << to_string(method) << " epsilon " << o.epsilon);
    const Solution s = solve(m, method, o);
    CHECK(s.error_bound <= o.epsilon);
    double d = 0;
    for (StateIndex x = 0; x < m.num_states(); ++x)
      d = std::max(d, std::abs(s.value[x] - ref.value[x]));
    CHECK(d <= s.error_bound + ref.error_bound);
  }
}

}  // namespace

TEST_CASE("every shared Cassandra model: all methods agree or all refuse with the reason",
          "[solve][shared]") {
  const auto dir = mdptest::shared_data_dir();
  if (!dir) {
    WARN("skipped: " MDPLAB_SHARED_DATA_DIR " is absent");
    return;
  }
  // Discount 1 with divergent total reward (see notes/cassandra-format.md): five have cycles
  // that gain forever; bridge-repair's costs are non-negative and it never terminates, so every
  // policy pays forever.
  const std::map<std::string, std::string> divergent = {
      {"ejs1.POMDP", "state 'two-bad' under action 'Manufacture' can collect reward forever"},
      {"ejs2.POMDP", "can collect reward forever without terminating"},
      {"ejs3.POMDP", "so the total cost is unbounded below"},
      {"cheng.D3-5.POMDP", "can collect reward forever without terminating"},
      {"manuel-hartman.2013-09-19.POMDP", "state 's1' under action 'b' can collect reward"},
      {"bridge-repair.POMDP", "its total cost is infinite"},
  };
  int solved = 0, refused = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*dir / "cassandra")) {
    const std::string name = entry.path().filename().string();
    if (name == "SOURCES.txt" || name == "ejs7.POMDP") continue;  // ejs7 does not parse
    INFO(name);
    CassandraReadOptions ro;
    if (name == "ejs4.POMDP" || name == "ejs5.POMDP" || name == "ejs6.POMDP")
      ro.discount = 0.95;  // they have no discount line
    const Mdp m = read_cassandra_file(entry.path().string(), ro).mdp;
    if (auto it = divergent.find(name); it != divergent.end()) {
      for (const auto& method : solver_methods())
        REQUIRE_THROWS_WITH(solve(m, method), Catch::Contains(it->second) &&
                                                  Catch::Contains("use a discount below 1"));
      ++refused;
      continue;
    }
    all_methods_agree(m, name);
    ++solved;
  }
  CHECK(solved == 16);
  CHECK(refused == 6);
}

TEST_CASE("concert.POMDP: the discount-1 file with finite total reward solves to V* = 0",
          "[solve][shared][ssp]") {
  const auto dir = mdptest::shared_data_dir();
  if (!dir) {
    WARN("skipped: " MDPLAB_SHARED_DATA_DIR " is absent");
    return;
  }
  const Mdp m = read_cassandra_file((*dir / "cassandra" / "concert.POMDP").string()).mdp;
  REQUIRE(m.discount() == 1.0);
  for (const auto& method : solver_methods()) {
    const Solution s = solve(m, method);
    INFO(to_string(method));
    CHECK(s.value == std::vector<double>{0.0, 0.0});
    CHECK(m.row_action_name(s.policy[1]) == "nothing");
  }
}
