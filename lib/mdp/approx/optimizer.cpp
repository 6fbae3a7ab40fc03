#include "mdp/approx/optimizer.hpp"

#include <cmath>
#include <string>

#include "mdp/model/error.hpp"

namespace mdp {

const char* to_string(OptimizerKind kind) noexcept {
  switch (kind) {
    case OptimizerKind::sgd:
      return "sgd";
    case OptimizerKind::adam:
      return "adam";
    case OptimizerKind::rprop:
      return "rprop";
  }
  return "?";
}

OptimizerKind parse_optimizer(std::string_view text) {
  for (const OptimizerKind k : {OptimizerKind::sgd, OptimizerKind::adam, OptimizerKind::rprop})
    if (text == to_string(k)) return k;
  throw InvalidArgument("unknown optimiser '" + std::string(text) +
                        "' (expected sgd, adam or rprop)");
}

namespace {

class SgdOptimizer final : public Optimizer {
 public:
  SgdOptimizer(const OptimizerSettings& s, Eigen::Index n)
      : rate_(s.learning_rate), momentum_(s.momentum), velocity_(Eigen::VectorXd::Zero(n)) {}
  void step(Eigen::VectorXd& p, const Eigen::VectorXd& g) override {
    if (momentum_ == 0.0) {
      p.noalias() -= rate_ * g;
      return;
    }
    velocity_ = momentum_ * velocity_ + g;
    p.noalias() -= rate_ * velocity_;
  }
  void reset() override { velocity_.setZero(); }

 private:
  double rate_, momentum_;
  Eigen::VectorXd velocity_;
};

// Kingma & Ba (2015), Algorithm 1: m ← β₁m + (1−β₁)g, v ← β₂v + (1−β₂)g²,
// θ ← θ − α m̂ / (√v̂ + ε) with m̂ = m/(1−β₁ᵗ), v̂ = v/(1−β₂ᵗ).
class AdamOptimizer final : public Optimizer {
 public:
  AdamOptimizer(const OptimizerSettings& s, Eigen::Index n)
      : s_(s), m_(Eigen::VectorXd::Zero(n)), v_(Eigen::VectorXd::Zero(n)) {}
  void step(Eigen::VectorXd& p, const Eigen::VectorXd& g) override {
    ++t_;
    m_ = s_.beta1 * m_ + (1.0 - s_.beta1) * g;
    v_ = s_.beta2 * v_ + (1.0 - s_.beta2) * g.cwiseAbs2();
    const double c1 = 1.0 - std::pow(s_.beta1, static_cast<double>(t_));
    const double c2 = 1.0 - std::pow(s_.beta2, static_cast<double>(t_));
    p.array() -= s_.learning_rate * (m_.array() / c1) / ((v_.array() / c2).sqrt() + s_.epsilon);
  }
  void reset() override {
    m_.setZero();
    v_.setZero();
    t_ = 0;
  }

 private:
  OptimizerSettings s_;
  Eigen::VectorXd m_, v_;
  long long t_ = 0;
};

// iRprop− (Igel & Hüsken 2000, Fig. 2): per weight, the step Δ grows by η⁺ while the gradient
// keeps its sign and shrinks by η⁻ when it flips; on a flip the weight is not moved and the
// remembered gradient is set to 0, so that the next step is not shrunk again. Only the sign of
// the gradient is used, which is why Rprop needs no learning rate.
class RpropOptimizer final : public Optimizer {
 public:
  RpropOptimizer(const OptimizerSettings& s, Eigen::Index n)
      : s_(s),
        previous_(Eigen::VectorXd::Zero(n)),
        delta_(Eigen::VectorXd::Constant(n, s.rprop_initial)) {}
  void step(Eigen::VectorXd& p, const Eigen::VectorXd& g) override {
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      double gi = g[i];
      const double product = previous_[i] * gi;
      if (product > 0.0) {
        delta_[i] = std::min(delta_[i] * s_.rprop_increase, s_.rprop_max);
      } else if (product < 0.0) {
        delta_[i] = std::max(delta_[i] * s_.rprop_decrease, s_.rprop_min);
        gi = 0.0;
      }
      if (gi > 0.0)
        p[i] -= delta_[i];
      else if (gi < 0.0)
        p[i] += delta_[i];
      previous_[i] = gi;
    }
  }
  void reset() override {
    previous_.setZero();
    delta_.setConstant(s_.rprop_initial);
  }

 private:
  OptimizerSettings s_;
  Eigen::VectorXd previous_, delta_;
};

}  // namespace

std::unique_ptr<Optimizer> make_optimizer(const OptimizerSettings& s, Eigen::Index size) {
  if (size < 0) throw InvalidArgument("optimiser: negative parameter count");
  switch (s.kind) {
    case OptimizerKind::sgd:
      if (!(s.learning_rate > 0.0) || !(s.momentum >= 0.0 && s.momentum < 1.0))
        throw InvalidArgument("sgd: learning rate must be > 0 and momentum in [0, 1)");
      return std::make_unique<SgdOptimizer>(s, size);
    case OptimizerKind::adam:
      if (!(s.learning_rate > 0.0) || !(s.beta1 >= 0.0 && s.beta1 < 1.0) ||
          !(s.beta2 >= 0.0 && s.beta2 < 1.0) || !(s.epsilon > 0.0))
        throw InvalidArgument(
            "adam: learning rate must be > 0, beta1 and beta2 in [0, 1), epsilon > 0");
      return std::make_unique<AdamOptimizer>(s, size);
    case OptimizerKind::rprop:
      if (!(s.rprop_increase > 1.0) || !(s.rprop_decrease > 0.0 && s.rprop_decrease < 1.0) ||
          !(s.rprop_min > 0.0 && s.rprop_min <= s.rprop_initial && s.rprop_initial <= s.rprop_max))
        throw InvalidArgument(
            "rprop: need increase > 1, decrease in (0, 1) and min <= initial <= max");
      return std::make_unique<RpropOptimizer>(s, size);
  }
  throw InvalidArgument("unknown optimiser");
}

double clip_gradient_norm(Eigen::VectorXd& gradient, double max_norm) {
  const double norm = gradient.norm();
  if (max_norm > 0.0 && std::isfinite(max_norm) && norm > max_norm)
    gradient *= max_norm / (norm + 1e-6);  // PyTorch's guard against a zero norm
  return norm;
}

}  // namespace mdp
