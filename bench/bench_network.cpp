// A training step of the dense network against the GEMMs it is made of.
//
// BM_MlpTrainingStep times one step of a 4-256-256-2 ReLU network (the DQN size of the
// Stable-Baselines3 zoo's CartPole settings) on a batch of 64: forward pass, Huber loss on one
// output per column (a DQN minibatch), backward pass, gradient clipping and an Adam update. In
// the same benchmark it times Eigen's own GEMMs on the same matrices — the three of the forward
// pass (W₁X, W₂H₁, W₃H₂) and the five of the backward pass (δ₃H₂ᵀ, W₃ᵀδ₃, δ₂H₁ᵀ, W₂ᵀδ₂, δ₁Xᵀ)
// — and reports
//   step_us     microseconds per training step (thread CPU time);
//   gemm_us     microseconds for the eight GEMMs alone;
//   of_gemm     step_us ÷ gemm_us: what the element-wise work, the bias sums, the loss and the
//               optimiser add on top of the matrix products (1 would be the GEMM floor).
// BM_MlpPredictOne times the single-observation forward pass the greedy policy uses.

#include <benchmark/benchmark.h>

#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "mdp/approx/loss.hpp"
#include "mdp/approx/mlp.hpp"
#include "mdp/approx/optimizer.hpp"

namespace {

// This thread's CPU time in seconds: the machine is shared, and time descheduled is not ours.
double network_thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Eigen::MatrixXd network_bench_matrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  mdp::Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(-1.0, 1.0);
  return m;
}

void BM_MlpTrainingStep(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), batch = static_cast<int>(state.range(1));
  mdp::Rng init(1);
  mdp::Mlp net({4, {width, width}, 2, mdp::Activation::relu}, init);
  auto adam = mdp::make_optimizer(mdp::OptimizerSettings{}, net.num_parameters());
  const Eigen::MatrixXd x = network_bench_matrix(4, batch, 2);
  const Eigen::MatrixXd t = network_bench_matrix(2, batch, 3);
  Eigen::MatrixXd mask = Eigen::MatrixXd::Zero(2, batch), dy;
  for (int j = 0; j < batch; ++j) mask(j % 2, j) = 1.0;
  // The GEMM operands: the same shapes and the network's own weights.
  const Eigen::MatrixXd w1 = net.weights(0), w2 = net.weights(1), w3 = net.weights(2);
  const Eigen::MatrixXd h1 = network_bench_matrix(width, batch, 4),
                        h2 = network_bench_matrix(width, batch, 5),
                        d1 = network_bench_matrix(width, batch, 6),
                        d2 = network_bench_matrix(width, batch, 7),
                        d3 = network_bench_matrix(2, batch, 8);
  Eigen::MatrixXd z1(width, batch), z2(width, batch), z3(2, batch), g1(width, 4), g2(width, width),
      g3(2, width), e2(width, batch), e1(width, batch);
#ifdef _OPENMP
  omp_set_num_threads(1);  // the baseline GEMMs on one thread, as the network's are
#endif
  double step_s = 0, gemm_s = 0;
  for (auto _ : state) {
    const double t0 = network_thread_seconds();
    const double loss = mdp::loss_and_gradient(mdp::Loss::huber, net.forward(x), t, &mask, dy);
    net.backward(dy);
    Eigen::VectorXd grad = net.gradient();
    mdp::clip_gradient_norm(grad, 10.0);
    adam->step(net.parameters(), grad);
    const double t1 = network_thread_seconds();
    z1.noalias() = w1 * x;
    z2.noalias() = w2 * h1;
    z3.noalias() = w3 * h2;
    g3.noalias() = d3 * h2.transpose();
    e2.noalias() = w3.transpose() * d3;
    g2.noalias() = d2 * h1.transpose();
    e1.noalias() = w2.transpose() * d2;
    g1.noalias() = d1 * x.transpose();
    const double t2 = network_thread_seconds();
    benchmark::DoNotOptimize(loss);
    benchmark::DoNotOptimize(z1.data());
    benchmark::DoNotOptimize(z2.data());
    benchmark::DoNotOptimize(z3.data());
    benchmark::DoNotOptimize(g1.data());
    benchmark::DoNotOptimize(g2.data());
    benchmark::DoNotOptimize(g3.data());
    benchmark::DoNotOptimize(e1.data());
    benchmark::DoNotOptimize(e2.data());
    step_s += t1 - t0;
    gemm_s += t2 - t1;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["step_us"] = 1e6 * step_s / n;
  state.counters["gemm_us"] = 1e6 * gemm_s / n;
  state.counters["of_gemm"] = step_s / gemm_s;
}
BENCHMARK(BM_MlpTrainingStep)->Args({256, 64})->Args({64, 64})->Unit(benchmark::kMicrosecond);

void BM_MlpPredictOne(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  mdp::Rng init(1);
  const mdp::Mlp net({4, {width, width}, 2, mdp::Activation::relu}, init);
  const double s[4] = {0.01, -0.2, 0.03, 0.1};
  double q[2];
  for (auto _ : state) {
    net.predict_one(s, q);
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_MlpPredictOne)->Arg(256)->Arg(64)->Unit(benchmark::kMicrosecond);

}  // namespace
