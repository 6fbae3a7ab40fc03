#include "mdp/approx/mlp.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "mdp/model/error.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace mdp {

const char* to_string(Activation activation) noexcept {
  switch (activation) {
    case Activation::identity:
      return "identity";
    case Activation::relu:
      return "relu";
    case Activation::tanh:
      return "tanh";
    case Activation::sigmoid:
      return "sigmoid";
  }
  return "?";
}

Activation parse_activation(std::string_view text) {
  for (const Activation a :
       {Activation::identity, Activation::relu, Activation::tanh, Activation::sigmoid})
    if (text == to_string(a)) return a;
  throw InvalidArgument("unknown activation '" + std::string(text) +
                        "' (expected identity, relu, tanh or sigmoid)");
}

std::vector<int> parse_layer_sizes(std::string_view text) {
  std::vector<int> sizes;
  if (text.empty()) return sizes;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string_view item = text.substr(begin, end - begin);
    int width = 0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), width);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() || width <= 0 ||
        width > 65536)
      throw InvalidArgument("bad layer width '" + std::string(item) + "' in network '" +
                            std::string(text) +
                            "' (expected positive integers separated by commas, e.g. 256,256)");
    sizes.push_back(width);
    if (end == text.size()) break;
    begin = end + 1;
  }
  return sizes;
}

namespace {

// Keeps Eigen's matrix products on the calling thread for the scope. The library is built with
// OpenMP, and Eigen then splits every large GEMM over all cores; mdplab parallelises across
// independent runs instead, and on a shared machine the split made a 2×256 training step 7×
// slower in wall time (bench_network). omp_set_num_threads changes only the calling thread's
// setting, which is restored on exit, so nothing outside the network is affected.
class MlpSerialScope {
 public:
#ifdef _OPENMP
  MlpSerialScope() : saved_(omp_get_max_threads()) {
    omp_set_num_threads(1);
  }
  ~MlpSerialScope() {
    omp_set_num_threads(saved_);
  }

 private:
  int saved_;
#endif
};

// f(z) in place, element-wise.
void mlp_activate(Activation a, Mlp::Matrix& z) {
  switch (a) {
    case Activation::identity:
      break;
    case Activation::relu:
      z = z.cwiseMax(0.0);
      break;
    case Activation::tanh:
      z = z.array().tanh().matrix();
      break;
    case Activation::sigmoid:
      z = (1.0 / (1.0 + (-z.array()).exp())).matrix();
      break;
  }
}

// delta ⊙= f'(z), written through the activation y = f(z) where that is cheaper.
void mlp_multiply_derivative(Activation a, const Mlp::Matrix& z, const Mlp::Matrix& y,
                             Mlp::Matrix& delta) {
  switch (a) {
    case Activation::identity:
      break;
    case Activation::relu:
      delta = (z.array() > 0.0).select(delta, 0.0);
      break;
    case Activation::tanh:
      delta.array() *= 1.0 - y.array().square();
      break;
    case Activation::sigmoid:
      delta.array() *= y.array() * (1.0 - y.array());
      break;
  }
}

}  // namespace

Mlp::Mlp(MlpShape shape, Rng& init) : shape_(std::move(shape)) {
  if (shape_.inputs <= 0 || shape_.outputs <= 0)
    throw InvalidArgument("a network needs at least one input and one output");
  std::vector<int> widths{shape_.inputs};
  for (const int h : shape_.hidden) {
    if (h <= 0) throw InvalidArgument("a hidden layer needs a positive width");
    widths.push_back(h);
  }
  widths.push_back(shape_.outputs);
  Eigen::Index offset = 0;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    const bool last = l + 2 == widths.size();
    layers_.push_back({widths[l], widths[l + 1], offset,
                       last ? shape_.output_activation : shape_.hidden_activation});
    offset += static_cast<Eigen::Index>(widths[l + 1]) * (widths[l] + 1);
  }
  parameters_.resize(offset);
  gradient_.setZero(offset);
  // Draw layer by layer, weights then biases, in storage order: the weights depend only on the
  // shape and the generator's state.
  for (const Layer& layer : layers_) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(layer.in));
    const Eigen::Index n = static_cast<Eigen::Index>(layer.out) * (layer.in + 1);
    for (Eigen::Index i = 0; i < n; ++i)
      parameters_[layer.offset + i] = init.uniform(-bound, bound);
  }
  activations_.resize(layers_.size() + 1);
  pre_.resize(layers_.size());
}

Eigen::Map<Mlp::Matrix> Mlp::weights(int l) {
  const Layer& y = layers_.at(static_cast<std::size_t>(l));
  return {parameters_.data() + y.offset, y.out, y.in};
}
Eigen::Map<const Mlp::Matrix> Mlp::weights(int l) const {
  const Layer& y = layers_.at(static_cast<std::size_t>(l));
  return {parameters_.data() + y.offset, y.out, y.in};
}
Eigen::Map<Mlp::Vector> Mlp::bias(int l) {
  const Layer& y = layers_.at(static_cast<std::size_t>(l));
  return {parameters_.data() + y.offset + static_cast<Eigen::Index>(y.out) * y.in, y.out};
}
Eigen::Map<const Mlp::Vector> Mlp::bias(int l) const {
  const Layer& y = layers_.at(static_cast<std::size_t>(l));
  return {parameters_.data() + y.offset + static_cast<Eigen::Index>(y.out) * y.in, y.out};
}

const Mlp::Matrix& Mlp::forward(const Matrix& inputs) {
  if (inputs.rows() != shape_.inputs)
    throw InvalidArgument("network input has " + std::to_string(inputs.rows()) +
                          " rows, expected " + std::to_string(shape_.inputs));
  const MlpSerialScope serial;
  activations_[0] = inputs;
  for (int l = 0; l < num_layers(); ++l) {
    Matrix& z = pre_[static_cast<std::size_t>(l)];
    z.noalias() = weights(l) * activations_[static_cast<std::size_t>(l)];  // the GEMM
    z.colwise() += bias(l);
    Matrix& y = activations_[static_cast<std::size_t>(l) + 1];
    y = z;
    mlp_activate(layers_[static_cast<std::size_t>(l)].activation, y);
  }
  return activations_.back();
}

void Mlp::backward(const Matrix& output_gradient) {
  const Matrix& out = activations_.back();
  if (output_gradient.rows() != out.rows() || output_gradient.cols() != out.cols())
    throw InvalidArgument("output gradient shape does not match the last forward pass");
  const MlpSerialScope serial;
  delta_ = output_gradient;
  for (int l = num_layers() - 1; l >= 0; --l) {
    const auto ul = static_cast<std::size_t>(l);
    const Layer& layer = layers_[ul];
    // δ_l = ∂loss/∂z_l = ∂loss/∂y_l ⊙ f'(z_l)
    mlp_multiply_derivative(layer.activation, pre_[ul], activations_[ul + 1], delta_);
    Eigen::Map<Matrix> g_w(gradient_.data() + layer.offset, layer.out, layer.in);
    Eigen::Map<Vector> g_b(
        gradient_.data() + layer.offset + static_cast<Eigen::Index>(layer.out) * layer.in,
        layer.out);
    g_w.noalias() = delta_ * activations_[ul].transpose();  // ∂loss/∂W_l = δ_l y_{l−1}ᵀ
    g_b.noalias() = delta_.rowwise().sum();
    if (l > 0) {
      delta_next_.noalias() = weights(l).transpose() * delta_;  // ∂loss/∂y_{l−1} = W_lᵀ δ_l
      std::swap(delta_, delta_next_);
    }
  }
}

Mlp::Matrix Mlp::predict(const Matrix& inputs) const {
  if (inputs.rows() != shape_.inputs)
    throw InvalidArgument("network input has " + std::to_string(inputs.rows()) +
                          " rows, expected " + std::to_string(shape_.inputs));
  const MlpSerialScope serial;
  Matrix y = inputs, z;
  for (int l = 0; l < num_layers(); ++l) {
    z.noalias() = weights(l) * y;
    z.colwise() += bias(l);
    mlp_activate(layers_[static_cast<std::size_t>(l)].activation, z);
    std::swap(y, z);
  }
  return y;
}

void Mlp::predict_one(std::span<const double> input, std::span<double> out) const {
  if (static_cast<int>(input.size()) != shape_.inputs ||
      static_cast<int>(out.size()) != shape_.outputs)
    throw InvalidArgument("network input or output has the wrong size");
  const Matrix x = Eigen::Map<const Matrix>(input.data(), shape_.inputs, 1);
  const Matrix y = predict(x);
  for (int i = 0; i < shape_.outputs; ++i) out[static_cast<std::size_t>(i)] = y(i, 0);
}

}  // namespace mdp
