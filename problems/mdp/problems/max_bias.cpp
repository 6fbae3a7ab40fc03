#include "mdp/problems/max_bias.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

std::pair<std::vector<double>, std::vector<double>> gauss_hermite_normal(int n) {
  if (n < 1 || n > 20)
    throw InvalidArgument("max-bias: nodes must be between 1 and 20, got " + std::to_string(n));
  // Golub–Welsch: the probabilists' Hermite polynomials satisfy x He_k = He_{k+1} + k He_{k-1},
  // so the nodes are the eigenvalues of the symmetric tridiagonal Jacobi matrix with zero
  // diagonal and off-diagonal √k, and each weight is the squared first component of the
  // normalised eigenvector (the normal's total mass being 1).
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) J(k, k - 1) = J(k - 1, k) = std::sqrt(static_cast<double>(k));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
  std::vector<double> x(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n));
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    x[i] = es.eigenvalues()(i);
    w[i] = es.eigenvectors()(0, i) * es.eigenvectors()(0, i);
    total += w[i];
  }
  // Symmetrise (the rule is symmetric about 0) and renormalise away rounding.
  for (int i = 0; i < n / 2; ++i) {
    const double xs = 0.5 * (x[n - 1 - i] - x[i]), ws = 0.5 * (w[i] + w[n - 1 - i]);
    x[i] = -xs, x[n - 1 - i] = xs;
    w[i] = w[n - 1 - i] = ws;
  }
  if (n % 2 == 1) x[n / 2] = 0.0;
  for (double& wi : w) wi /= total;
  return {x, w};
}

Mdp max_bias(const MaxBiasParams& p) {
  if (p.actions < 1 || p.actions > 10000)
    throw InvalidArgument("max-bias: actions must be between 1 and 10000, got " +
                          std::to_string(p.actions));
  if (!(p.stddev >= 0.0))
    throw InvalidArgument("max-bias: stddev must be non-negative, got " + to_text(p.stddev));
  if (!(p.gamma > 0.0 && p.gamma <= 1.0))
    throw InvalidArgument("max-bias: gamma must be in (0, 1], got " + to_text(p.gamma));
  auto [x, w] = gauss_hermite_normal(p.nodes);
  if (p.stddev == 0.0) x = {0.0}, w = {1.0};  // no noise: one outcome

  MdpBuilder b;
  const StateIndex A = b.add_state("A"), B = b.add_state("B"), end = b.add_state("end");
  std::vector<StateIndex> outcome;
  for (std::size_t i = 0; i < x.size(); ++i)
    outcome.push_back(b.add_state("B-end" + std::to_string(i + 1)));
  b.set_terminal(end);
  for (StateIndex t : outcome) b.set_terminal(t);
  const ActionIndex left = b.add_action("left"), right = b.add_action("right");
  b.add_transition(A, left, B, 1.0, 0.0);
  b.add_transition(A, right, end, 1.0, 0.0);
  for (int a = 1; a <= p.actions; ++a) {
    const ActionIndex act = b.add_action("b" + std::to_string(a));
    for (std::size_t i = 0; i < x.size(); ++i)
      b.add_transition(B, act, outcome[i], w[i], p.mean + p.stddev * x[i]);
  }
  b.set_start_state(A);
  b.set_discount(p.gamma);
  b.set_name("max-bias");
  return b.build();
}

MaxBiasNormalEnvironment::MaxBiasNormalEnvironment(const MaxBiasParams& p) : p_(p) {
  MaxBiasParams one = p;
  one.nodes = 1;  // B's actions pay their expected reward in the model
  model_ = std::make_shared<const Mdp>(max_bias(one));
  inner_ = std::make_unique<MdpEnvironment>(*model_);
  b_ = 1;  // the builder's second state
}

MaxBiasNormalEnvironment::MaxBiasNormalEnvironment(const MaxBiasNormalEnvironment& other)
    : Environment(other),
      p_(other.p_),
      model_(other.model_),
      inner_(other.inner_->clone()),
      b_(other.b_) {}

StepResult MaxBiasNormalEnvironment::step(int action, Rng& rng) {
  const bool from_b = inner_->observation() == b_;
  StepResult r = inner_->step(action, rng);
  if (from_b) r.reward = rng.normal(p_.mean, p_.stddev);
  return r;
}

void register_max_bias() {
  MaxBiasParams d;
  register_problem(
      {"max-bias",
       "Sutton & Barto Example 6.7: the maximisation-bias MDP (B's rewards ~ N(-0.1, 1), as a "
       "Gauss-Hermite discrete distribution)",
       {{"actions", std::to_string(d.actions), "number of actions in B"},
        {"mean", to_text(d.mean), "mean reward of B's actions"},
        {"stddev", to_text(d.stddev), "standard deviation of B's rewards"},
        {"nodes", std::to_string(d.nodes), "points of the discrete reward distribution (1..20)"},
        {"gamma", to_text(d.gamma), "discount"}}},
      [](const Parameters& q) {
        MaxBiasParams p;
        auto small_int = [&](const char* key, long long lo, long long hi) {
          const long long v = q.integer(key);
          if (v < lo || v > hi)
            throw InvalidArgument(std::string("max-bias: ") + key + " must be between " +
                                  std::to_string(lo) + " and " + std::to_string(hi) + ", got " +
                                  std::to_string(v));
          return static_cast<int>(v);
        };
        p.actions = small_int("actions", 1, 10000);
        p.nodes = small_int("nodes", 1, 20);
        p.mean = q.real("mean");
        p.stddev = q.real("stddev");
        p.gamma = q.real("gamma");
        return Problem{max_bias(p), std::nullopt};
      });
}

}  // namespace mdp::problems
