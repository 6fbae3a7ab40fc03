#pragma once
/// @file
/// A small dense multi-layer perceptron on Eigen, for Q-functions of a few inputs (DQN, NFQ,
/// online MLP Q-learning, a distilled table). A batch is a matrix with one sample per column,
/// so a forward pass is one GEMM per layer and a backward pass two (Goodfellow, Bengio &
/// Courville, *Deep Learning*, §6.5, the back-propagation of Algorithm 6.4 written for a
/// mini-batch). All weights live in one flat vector: an optimiser step, gradient clipping and a
/// target-network copy are then single vector operations.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mdp/util/random.hpp"

namespace mdp {

/// The element-wise non-linearity of a layer.
enum class Activation {
  identity,  ///< f(z) = z (the output layer of a regression)
  relu,      ///< f(z) = max(0, z); f'(0) is taken as 0, as in PyTorch
  tanh,      ///< f(z) = tanh z
  sigmoid    ///< f(z) = 1 / (1 + e^{−z})
};

/// The short name of an activation ("relu", …).
const char* to_string(Activation activation) noexcept;
/// Parses "identity", "relu", "tanh" or "sigmoid"; throws `InvalidArgument` listing them.
Activation parse_activation(std::string_view text);

/// Parses a list of hidden-layer widths "256,256" (an empty text is no hidden layer); throws
/// `InvalidArgument` for a width that is not a positive integer.
std::vector<int> parse_layer_sizes(std::string_view text);

/// The shape of a network: inputs, hidden widths, outputs and the activations.
struct MlpShape {
  int inputs = 1;                                       ///< length of an input vector
  std::vector<int> hidden;                              ///< widths of the hidden layers
  int outputs = 1;                                      ///< length of an output vector
  Activation hidden_activation = Activation::relu;      ///< non-linearity of every hidden layer
  Activation output_activation = Activation::identity;  ///< of the output layer
};

/// A dense feed-forward network y = f_L(W_L · … f_1(W_1 x + b_1) … + b_L).
///
/// The weights of layer l are an out × in column-major matrix followed by its bias, all in one
/// flat `parameters()` vector; `gradient()` has the same layout. `forward` keeps what
/// `backward` needs (the pre-activations and activations of the last batch).
class Mlp {
 public:
  /// Column-major matrices of doubles: one sample per column.
  using Matrix = Eigen::MatrixXd;
  /// A flat parameter or gradient vector.
  using Vector = Eigen::VectorXd;

  /// A network of the given shape with weights drawn from `init`: each weight and bias of a
  /// layer with `fan_in` inputs uniform in ±1/√fan_in (PyTorch's default for `nn.Linear`, so
  /// that a preset taken from a PyTorch code base starts from the same distribution). Throws
  /// `InvalidArgument` for a non-positive size.
  Mlp(MlpShape shape, Rng& init);

  /// The shape.
  const MlpShape& shape() const noexcept { return shape_; }
  /// Number of layers with weights (hidden layers + 1).
  int num_layers() const noexcept { return static_cast<int>(layers_.size()); }
  /// Total number of weights and biases.
  Eigen::Index num_parameters() const noexcept { return parameters_.size(); }

  /// All weights and biases, layer by layer (W column-major, then b).
  Vector& parameters() noexcept { return parameters_; }
  /// All weights and biases (read-only).
  const Vector& parameters() const noexcept { return parameters_; }
  /// ∂loss/∂parameters of the last `backward`, same layout as `parameters()`.
  const Vector& gradient() const noexcept { return gradient_; }

  /// The weight matrix of layer `l` (out × in), a view into `parameters()`.
  Eigen::Map<Matrix> weights(int l);
  /// The weight matrix of layer `l` (read-only).
  Eigen::Map<const Matrix> weights(int l) const;
  /// The bias of layer `l`, a view into `parameters()`.
  Eigen::Map<Vector> bias(int l);
  /// The bias of layer `l` (read-only).
  Eigen::Map<const Vector> bias(int l) const;

  /// Forward pass of a batch (inputs × B); returns the outputs (outputs × B) and keeps the
  /// intermediate values for `backward`. The reference stays valid until the next `forward`.
  const Matrix& forward(const Matrix& inputs);
  /// Back-propagates ∂loss/∂outputs (outputs × B, of the last `forward`) and stores
  /// ∂loss/∂parameters in `gradient()` (overwritten, not accumulated).
  void backward(const Matrix& output_gradient);

  /// Outputs of a batch without touching the training cache (for targets and evaluation).
  Matrix predict(const Matrix& inputs) const;
  /// Outputs of one input vector into `out` (size `outputs`), without the training cache.
  void predict_one(std::span<const double> input, std::span<double> out) const;

 private:
  struct Layer {
    int in = 0, out = 0;
    Eigen::Index offset = 0;  // of W in parameters_; b follows W
    Activation activation = Activation::identity;
  };
  MlpShape shape_;
  std::vector<Layer> layers_;
  Vector parameters_, gradient_;
  // The cache of the last forward pass: activations_[0] is the input, activations_[l + 1] the
  // output of layer l; pre_[l] its pre-activation.
  std::vector<Matrix> activations_, pre_;
  Matrix delta_, delta_next_;
};

}  // namespace mdp
