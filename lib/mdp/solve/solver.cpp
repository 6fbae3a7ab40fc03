#include "mdp/solve/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mdp/model/error.hpp"
#include "mdp/solve/gauss_seidel.hpp"
#include "mdp/solve/linear_programming.hpp"
#include "mdp/solve/modified_policy_iteration.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/ssp.hpp"
#include "mdp/solve/value_iteration.hpp"

namespace mdp {

std::vector<SolveMethod> solver_methods() {
  return {SolveMethod::value_iteration, SolveMethod::gauss_seidel, SolveMethod::policy_iteration,
          SolveMethod::modified_policy_iteration, SolveMethod::linear_programming};
}

std::string to_string(SolveMethod method) {
  switch (method) {
    case SolveMethod::value_iteration:
      return "vi";
    case SolveMethod::gauss_seidel:
      return "gs";
    case SolveMethod::policy_iteration:
      return "pi";
    case SolveMethod::modified_policy_iteration:
      return "mpi";
    case SolveMethod::linear_programming:
      return "lp";
  }
  return "?";
}

SolveMethod parse_solve_method(std::string_view name) {
  std::string known;
  for (const SolveMethod method : solver_methods()) {
    if (name == to_string(method)) return method;
    known += (known.empty() ? "" : ", ") + to_string(method);
  }
  throw InvalidArgument("unknown method '" + std::string(name) + "' (use one of " + known + ")");
}

std::string describe_method(SolveMethod method) {
  switch (method) {
    case SolveMethod::value_iteration:
      return "value iteration (Jacobi), certified by the MacQueen bounds";
    case SolveMethod::gauss_seidel:
      return "Gauss-Seidel value iteration, certified by a Jacobi backup";
    case SolveMethod::policy_iteration:
      return "policy iteration (Howard) with exact policy evaluation";
    case SolveMethod::modified_policy_iteration:
      return "modified policy iteration (m partial-evaluation sweeps)";
    case SolveMethod::linear_programming:
      return "linear programming (COIN-OR Clp), certified by exact evaluation";
  }
  return "?";
}

MethodChoice choose_method(const Mdp& m, const SolveOptions& options) {
  const StateIndex S = m.num_states();
  const double gamma = m.discount();
  double lo = 0.0, hi = 0.0;
  const auto r = m.expected_rewards();
  if (!r.empty()) {
    const auto [a, b] = std::minmax_element(r.begin(), r.end());
    lo = *a;
    hi = *b;
  }
  const double span = hi - lo;
  // A priori sweeps of value iteration: the span of v_{n+1} − v_n is at most γⁿ·span(r), and
  // the stopping rule needs γ/(1−γ)·span ≤ ε (the bound's width 2·γ/(1−γ)·span/2).
  double vi_sweeps = std::numeric_limits<double>::infinity();
  if (gamma < 1.0) {
    if (span <= 0.0) {
      vi_sweeps = 1.0;
    } else {
      const double need = options.epsilon * (1.0 - gamma) / (gamma * span);
      vi_sweeps = need >= 1.0 ? 1.0 : std::ceil(std::log(need) / std::log(gamma)) + 1.0;
    }
  }
  MethodChoice c;
  const std::string size = std::to_string(S) + " states, discount " + [&] {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", gamma);
    return std::string(buf);
  }();
  if (vi_sweeps <= options.mpi_sweeps + 1) {
    c.method = SolveMethod::value_iteration;
    c.reason = size + ": value iteration needs at most " +
               std::to_string(static_cast<long long>(vi_sweeps)) +
               " sweeps for this epsilon, no more than one modified-policy-iteration step";
  } else if (S <= 10'000) {
    c.method = SolveMethod::policy_iteration;
    c.reason = size +
               ": small enough for exact policy evaluation, so policy iteration's few "
               "improvement steps are the cheapest certified answer";
  } else {
    c.method = SolveMethod::modified_policy_iteration;
    c.reason = size +
               ": too large for cheap exact evaluations; modified policy iteration needs "
               "no factorisation and the fewest sweeps";
  }
  return c;
}

Solution solve(const Mdp& m, SolveMethod method, const SolveOptions& options) {
  Solution sol;
  if (m.discount() == 1.0) {
    sol = solve_total_reward(m, method, options);
  } else {
    switch (method) {
      case SolveMethod::value_iteration:
        sol = value_iteration(m, options);
        break;
      case SolveMethod::gauss_seidel:
        sol = gauss_seidel(m, options);
        break;
      case SolveMethod::policy_iteration:
        sol = policy_iteration(m, options);
        break;
      case SolveMethod::modified_policy_iteration:
        sol = modified_policy_iteration(m, options);
        break;
      case SolveMethod::linear_programming:
        sol = linear_programming(m, options);
        break;
    }
  }
  if (options.compute_q) sol.q = q_values(m, sol.value);
  return sol;
}

}  // namespace mdp
