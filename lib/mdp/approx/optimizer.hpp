#pragma once
/// @file
/// First-order optimisers of a flat parameter vector (the layout of `Mlp::parameters()`), and
/// gradient clipping by global norm.

#include <memory>
#include <string_view>

#include <Eigen/Core>

namespace mdp {

/// Which optimiser.
enum class OptimizerKind {
  sgd,   ///< stochastic gradient descent with optional (heavy-ball) momentum
  adam,  ///< Adam (Kingma & Ba 2015, Algorithm 1, with bias correction)
  rprop  ///< iRprop− (Igel & Hüsken 2000), the Rprop variant for full-batch fitting (Riedmiller
         ///< & Braun 1993; the optimiser of NFQ, Riedmiller 2005)
};

/// The short name ("sgd", "adam", "rprop").
const char* to_string(OptimizerKind kind) noexcept;
/// Parses "sgd", "adam" or "rprop"; throws `InvalidArgument` listing them.
OptimizerKind parse_optimizer(std::string_view text);

/// The settings of every optimiser (each reads its own).
struct OptimizerSettings {
  OptimizerKind kind = OptimizerKind::adam;  ///< which optimiser
  double learning_rate = 1e-3;               ///< α (SGD, Adam)
  double momentum = 0.0;  ///< SGD momentum μ: v ← μv + g, θ ← θ − αv (PyTorch's form)
  double beta1 = 0.9;     ///< Adam's first-moment decay
  double beta2 = 0.999;   ///< Adam's second-moment decay
  double epsilon = 1e-8;  ///< Adam's denominator guard
  double rprop_increase = 1.2;  ///< Rprop η⁺
  double rprop_decrease = 0.5;  ///< Rprop η⁻
  double rprop_initial = 0.1;   ///< Rprop's initial step Δ₀ (Riedmiller & Braun 1993)
  double rprop_min = 1e-6;      ///< smallest Rprop step
  double rprop_max = 50.0;      ///< largest Rprop step
};

/// An optimiser with its state (moments, step sizes) for one parameter vector.
class Optimizer {
 public:
  virtual ~Optimizer() = default;
  /// One update of `parameters` from the gradient of the loss (descent).
  virtual void step(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient) = 0;
  /// Forgets the state (moments, step sizes), as if new.
  virtual void reset() = 0;
};

/// An optimiser for `size` parameters; throws `InvalidArgument` for settings out of domain.
std::unique_ptr<Optimizer> make_optimizer(const OptimizerSettings& settings, Eigen::Index size);

/// Scales `gradient` so that its Euclidean norm is at most `max_norm` (PyTorch's
/// `clip_grad_norm_` over all parameters; `max_norm` ≤ 0 or ∞ leaves it). Returns the norm
/// before clipping.
double clip_gradient_norm(Eigen::VectorXd& gradient, double max_norm);

}  // namespace mdp
