// The dense network, its losses and optimisers, checked against independent references: a
// forward pass written as per-sample loops, central finite differences of the loss, the closed
// forms of one SGD / Adam / Rprop step, and Huber's and the squared error's definitions.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mdp/approx/loss.hpp"
#include "mdp/approx/mlp.hpp"
#include "mdp/approx/optimizer.hpp"
#include "mdp/model/error.hpp"

namespace {

Eigen::MatrixXd mlp_test_inputs(int rows, int cols, std::uint64_t seed) {
  mdp::Rng rng(seed);
  Eigen::MatrixXd x(rows, cols);
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i) x(i, j) = rng.uniform(-2.0, 2.0);
  return x;
}

double mlp_test_activation(mdp::Activation a, double z) {
  switch (a) {
    case mdp::Activation::identity:
      return z;
    case mdp::Activation::relu:
      return z > 0 ? z : 0;
    case mdp::Activation::tanh:
      return std::tanh(z);
    case mdp::Activation::sigmoid:
      return 1 / (1 + std::exp(-z));
  }
  return 0;
}

}  // namespace

TEST_CASE("mlp forward pass equals per-sample loops over its weights", "[approx][mlp]") {
  for (const auto act : {mdp::Activation::relu, mdp::Activation::tanh, mdp::Activation::sigmoid}) {
    mdp::Rng init(7);
    mdp::Mlp net({3, {5, 4}, 2, act, mdp::Activation::identity}, init);
    REQUIRE(net.num_parameters() == 5 * 4 + 4 * 6 + 2 * 5);
    const Eigen::MatrixXd x = mlp_test_inputs(3, 6, 1);
    const Eigen::MatrixXd y = net.forward(x);
    const Eigen::MatrixXd p = net.predict(x);
    for (int j = 0; j < 6; ++j) {
      std::vector<double> h(x.col(j).data(), x.col(j).data() + 3);
      for (int l = 0; l < net.num_layers(); ++l) {
        const auto w = net.weights(l);
        const auto b = net.bias(l);
        std::vector<double> next(static_cast<std::size_t>(w.rows()));
        for (int r = 0; r < w.rows(); ++r) {
          double z = b[r];
          for (int c = 0; c < w.cols(); ++c) z += w(r, c) * h[static_cast<std::size_t>(c)];
          next[static_cast<std::size_t>(r)] =
              mlp_test_activation(l + 1 < net.num_layers() ? act : mdp::Activation::identity, z);
        }
        h = next;
      }
      for (int i = 0; i < 2; ++i) {
        CHECK(y(i, j) == Approx(h[static_cast<std::size_t>(i)]).epsilon(1e-12));
        CHECK(p(i, j) == y(i, j));
      }
      std::vector<double> one(2);
      net.predict_one(std::span<const double>(x.col(j).data(), 3), one);
      CHECK(one[0] == Approx(y(0, j)).epsilon(1e-12));
    }
  }
}

TEST_CASE("mlp weights are a function of the seed alone", "[approx][mlp]") {
  mdp::Rng a(3), b(3), c(4);
  const mdp::MlpShape shape{4, {8}, 2};
  const mdp::Mlp na(shape, a), nb(shape, b), nc(shape, c);
  CHECK(na.parameters() == nb.parameters());
  CHECK(na.parameters() != nc.parameters());
  // PyTorch's nn.Linear default: every weight and bias within ±1/√fan_in.
  CHECK(na.weights(0).cwiseAbs().maxCoeff() <= 0.5);
  CHECK(na.weights(1).cwiseAbs().maxCoeff() <= 1.0 / std::sqrt(8.0));
  CHECK_THROWS_AS(mdp::Mlp(mdp::MlpShape{0, {}, 1}, a), mdp::InvalidArgument);
  CHECK(mdp::parse_layer_sizes("256,256") == std::vector<int>{256, 256});
  CHECK(mdp::parse_layer_sizes("").empty());
  CHECK_THROWS_WITH(mdp::parse_layer_sizes("256,x"), Catch::Contains("bad layer width 'x'"));
  CHECK_THROWS_AS(mdp::parse_layer_sizes("0"), mdp::InvalidArgument);
  CHECK(mdp::parse_activation("tanh") == mdp::Activation::tanh);
  CHECK_THROWS_WITH(mdp::parse_activation("gelu"), Catch::Contains("relu, tanh or sigmoid"));
}

TEST_CASE("mlp back-propagation matches central finite differences", "[approx][mlp]") {
  // For every activation and both losses (Huber with a mask that keeps one output per column,
  // as a DQN minibatch does), ∂loss/∂θ from backward against (L(θ+h) − L(θ−h)) / 2h. With
  // h = 1e-5 the truncation error is O(h²) ≈ 1e-10 times the third derivative and the rounding
  // error about 1e-16·L/h ≈ 1e-11, so 1e-6 relative (with a 1e-8 floor) is far above both and
  // far below any real error (a wrong sign or a missing term is O(1)). ReLU's kinks are never
  // within h of a pre-activation for these random inputs (checked by the tolerance itself:
  // a crossing would show as an O(1) discrepancy).
  const Eigen::MatrixXd x = mlp_test_inputs(3, 7, 11);
  Eigen::MatrixXd t = mlp_test_inputs(2, 7, 12);
  t *= 2.0;  // errors beyond Huber's δ = 1 as well as inside it
  Eigen::MatrixXd mask = Eigen::MatrixXd::Zero(2, 7);
  for (int j = 0; j < 7; ++j) mask(j % 2, j) = 1.0;
  for (const auto act : {mdp::Activation::relu, mdp::Activation::tanh, mdp::Activation::sigmoid})
    for (const auto out : {mdp::Activation::identity, mdp::Activation::tanh})
      for (const auto loss : {mdp::Loss::mse, mdp::Loss::huber}) {
        CAPTURE(mdp::to_string(act), mdp::to_string(out), mdp::to_string(loss));
        mdp::Rng init(21);
        mdp::Mlp net({3, {6, 5}, 2, act, out}, init);
        const Eigen::MatrixXd* m = loss == mdp::Loss::huber ? &mask : nullptr;
        Eigen::MatrixXd dy;
        mdp::loss_and_gradient(loss, net.forward(x), t, m, dy);
        net.backward(dy);
        const Eigen::VectorXd analytic = net.gradient();
        const double h = 1e-5;
        for (Eigen::Index k = 0; k < net.num_parameters(); ++k) {
          const double keep = net.parameters()[k];
          Eigen::MatrixXd unused;
          net.parameters()[k] = keep + h;
          const double up = mdp::loss_and_gradient(loss, net.predict(x), t, m, unused);
          net.parameters()[k] = keep - h;
          const double down = mdp::loss_and_gradient(loss, net.predict(x), t, m, unused);
          net.parameters()[k] = keep;
          const double numeric = (up - down) / (2 * h);
          CAPTURE(k);
          CHECK(analytic[k] == Approx(numeric).epsilon(1e-6).margin(1e-8));
        }
      }
}

TEST_CASE("losses are the squared error and Huber's function", "[approx][loss]") {
  Eigen::MatrixXd y(1, 4), t(1, 4), g;
  y << 0.5, -3.0, 2.0, 1.0;
  t << 0.0, 0.0, 0.0, 1.0;
  // mse: (0.25 + 9 + 4 + 0) / 4; gradient 2e/4.
  CHECK(mdp::loss_and_gradient(mdp::Loss::mse, y, t, nullptr, g) == Approx(13.25 / 4));
  CHECK(g(0, 1) == Approx(-1.5));
  // Huber δ = 1: 0.125 (inside), 3 − 0.5 = 2.5, 2 − 0.5 = 1.5, 0; gradient clip(e, ±1)/4.
  CHECK(mdp::loss_and_gradient(mdp::Loss::huber, y, t, nullptr, g) == Approx(4.125 / 4));
  CHECK(g(0, 0) == Approx(0.125));
  CHECK(g(0, 1) == Approx(-0.25));
  Eigen::MatrixXd m(1, 4);
  m << 0, 1, 0, 0;
  CHECK(mdp::loss_and_gradient(mdp::Loss::huber, y, t, &m, g) == Approx(2.5));
  CHECK(g(0, 0) == 0.0);
  CHECK(mdp::parse_loss("huber") == mdp::Loss::huber);
  CHECK_THROWS_AS(mdp::loss_and_gradient(mdp::Loss::mse, y, Eigen::MatrixXd(2, 2), nullptr, g),
                  mdp::InvalidArgument);
}

TEST_CASE("optimiser steps follow their closed forms", "[approx][optimizer]") {
  Eigen::VectorXd p(3), g(3);
  p << 1.0, -2.0, 0.5;
  g << 0.4, -0.1, 0.0;
  SECTION("sgd with momentum") {
    mdp::OptimizerSettings s;
    s.kind = mdp::OptimizerKind::sgd;
    s.learning_rate = 0.5;
    s.momentum = 0.9;
    auto opt = mdp::make_optimizer(s, 3);
    opt->step(p, g);  // v = g, p − 0.5 g
    CHECK(p[0] == Approx(0.8));
    opt->step(p, g);  // v = 0.9 g + g = 1.9 g
    CHECK(p[0] == Approx(0.8 - 0.5 * 1.9 * 0.4));
    CHECK(p[2] == 0.5);
  }
  SECTION("adam") {
    mdp::OptimizerSettings s;
    s.learning_rate = 0.01;
    auto opt = mdp::make_optimizer(s, 3);
    opt->step(p, g);  // m̂ = g, v̂ = g², so the first step is −α·g/(|g| + ε)
    CHECK(p[0] == Approx(1.0 - 0.01 * 0.4 / (0.4 + 1e-8)));
    CHECK(p[1] == Approx(-2.0 + 0.01 * 0.1 / (0.1 + 1e-8)));
    CHECK(p[2] == 0.5);
    // Second step with gradient g/2: m = 0.9·0.1·g + 0.1·g/2 … written out from Algorithm 1.
    const double m = 0.9 * 0.1 * 0.4 + 0.1 * 0.2, v = 0.999 * 0.001 * 0.16 + 0.001 * 0.04;
    const double step = 0.01 * (m / (1 - 0.81)) / (std::sqrt(v / (1 - 0.998001)) + 1e-8);
    const double before = p[0];
    opt->step(p, Eigen::VectorXd(g / 2));
    CHECK(p[0] == Approx(before - step));
  }
  SECTION("rprop") {
    mdp::OptimizerSettings s;
    s.kind = mdp::OptimizerKind::rprop;
    auto opt = mdp::make_optimizer(s, 3);
    opt->step(p, g);  // Δ₀ = 0.1 against the sign
    CHECK(p[0] == Approx(0.9));
    CHECK(p[1] == Approx(-1.9));
    opt->step(p, g);  // same sign: Δ = 0.12
    CHECK(p[0] == Approx(0.78));
    Eigen::VectorXd flipped = -g;
    opt->step(p, flipped);  // flip: Δ = 0.06, no move, gradient forgotten
    CHECK(p[0] == Approx(0.78));
    opt->step(p, flipped);  // no remembered sign: step Δ = 0.06 with the new sign
    CHECK(p[0] == Approx(0.84));
  }
  CHECK(mdp::parse_optimizer("rprop") == mdp::OptimizerKind::rprop);
  CHECK_THROWS_WITH(mdp::parse_optimizer("lbfgs"), Catch::Contains("sgd, adam or rprop"));
  mdp::OptimizerSettings bad;
  bad.learning_rate = -1;
  CHECK_THROWS_AS(mdp::make_optimizer(bad, 3), mdp::InvalidArgument);
}

TEST_CASE("gradient clipping scales to the maximum norm", "[approx][optimizer]") {
  Eigen::VectorXd g(2);
  g << 3.0, 4.0;
  CHECK(mdp::clip_gradient_norm(g, 10.0) == Approx(5.0));
  CHECK(g[0] == 3.0);
  CHECK(mdp::clip_gradient_norm(g, 1.0) == Approx(5.0));
  CHECK(g.norm() == Approx(1.0).epsilon(1e-5));
  CHECK(g[0] / g[1] == Approx(0.75));
}

TEST_CASE("a small network fits a smooth function with each optimiser", "[approx][mlp]") {
  // y = sin(x₁) + x₂²/2 on 64 points of [−2, 2]²: a 2-16-1 tanh network. Each optimiser must
  // bring the mean squared error from its initial value (≈ 1) below 0.05 within its budget
  // (full batch, a few thousand GEMMs of 16 × 64: milliseconds). The thresholds are loose on
  // purpose: this checks that the pieces descend together, not how fast.
  const Eigen::MatrixXd x = mlp_test_inputs(2, 64, 5);
  Eigen::MatrixXd t(1, 64);
  for (int j = 0; j < 64; ++j) t(0, j) = std::sin(x(0, j)) + 0.5 * x(1, j) * x(1, j);
  struct Case {
    mdp::OptimizerKind kind;
    double rate;
    int steps;
  };
  for (const Case c :
       {Case{mdp::OptimizerKind::adam, 0.01, 2000}, Case{mdp::OptimizerKind::rprop, 0.0, 1000},
        Case{mdp::OptimizerKind::sgd, 0.05, 4000}}) {
    CAPTURE(mdp::to_string(c.kind));
    mdp::Rng init(2);
    mdp::Mlp net({2, {16}, 1, mdp::Activation::tanh}, init);
    mdp::OptimizerSettings s;
    s.kind = c.kind;
    if (c.rate > 0) s.learning_rate = c.rate;
    s.momentum = c.kind == mdp::OptimizerKind::sgd ? 0.9 : 0.0;
    auto opt = mdp::make_optimizer(s, net.num_parameters());
    Eigen::MatrixXd dy;
    double first = 0, last = 0;
    for (int k = 0; k < c.steps; ++k) {
      last = mdp::loss_and_gradient(mdp::Loss::mse, net.forward(x), t, nullptr, dy);
      if (k == 0) first = last;
      net.backward(dy);
      Eigen::VectorXd grad = net.gradient();
      mdp::clip_gradient_norm(grad, 10.0);
      opt->step(net.parameters(), grad);
    }
    CHECK(first > 0.3);
    CHECK(last < 0.05);
  }
}
