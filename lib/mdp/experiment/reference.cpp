#include "mdp/experiment/reference.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/model/error.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"

namespace mdp {

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

ExactReference prediction_reference(const Mdp& m, const StochasticPolicy& pi,
                                    std::vector<double> start) {
  validate_policy(m, pi);
  Evaluation e = evaluate_policy(m, pi);
  ExactReference ref;
  ref.kind = LearnerKind::prediction;
  ref.v = std::move(e.value);
  ref.q = q_values(m, ref.v);
  ref.start = std::move(start);
  ref.start_value = dot(ref.start, ref.v);
  ref.method = "policy evaluation (" + to_string(e.method) + ")";
  ref.error_bound = e.error_bound;
  return ref;
}

ExactReference control_reference(const Mdp& m, std::vector<double> start) {
  SolveOptions options;
  options.epsilon = 1e-10;
  options.record_trace = false;
  options.compute_q = true;
  Solution sol = solve(m, SolveMethod::policy_iteration, options);
  ExactReference ref;
  ref.kind = LearnerKind::control;
  ref.optimal_rows =
      optimal_actions(m, sol.value, optimal_action_tolerance(sol.value, sol.error_bound));
  ref.v = std::move(sol.value);
  ref.q = sol.q.empty() ? q_values(m, ref.v) : std::move(sol.q);
  ref.start = std::move(start);
  ref.start_value = dot(ref.start, ref.v);
  ref.method = "policy iteration (" + std::to_string(sol.iterations) +
               (sol.iterations == 1 ? " iteration" : " iterations") +
               (sol.evaluation_method ? ", " + to_string(*sol.evaluation_method) : "") + ")";
  ref.error_bound = sol.error_bound;
  return ref;
}

std::optional<double> policy_start_value(const Mdp& m, const Policy& policy,
                                         const std::vector<double>& start) {
  try {
    return dot(start, evaluate_policy(m, policy).value);
  } catch (const SolverError&) {
    // Undiscounted and not terminating from some state: the value is undefined.
    return std::nullopt;
  }
}

}  // namespace mdp
