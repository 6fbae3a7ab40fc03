#include "mdp/solve/solver.hpp"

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
