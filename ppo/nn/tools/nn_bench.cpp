// nn-bench: in one process, Eigen's float GEMM at 1024^3, then the Nature CNN on 4x84x84 input:
// forward (inference) at batch 1, 8, 64 and forward+backward+Adam at batch 256, each as GFLOP/s and
// as a ratio to the GEMM figure of the same run (absolute times drift on a shared machine).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <omp.h>
#include <fmt/format.h>

#include "optim/adam.h"
#include "ppo/nn/sequential.h"

using namespace kerb;
using clock_type = std::chrono::steady_clock;

namespace {

template <class F>
double median_seconds(F&& f, int reps) {
  std::vector<double> t;
  f();  // warm-up: sizes buffers, faults pages
  for (int i = 0; i < reps; ++i) {
    const auto a = clock_type::now();
    f();
    t.push_back(std::chrono::duration<double>(clock_type::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Multiply-adds x2 of one sample's forward pass, and of its backward (weight and input gradients;
// the first layer needs no input gradient).
struct Flops {
  double fwd = 0, bwd = 0;
};
Flops count_flops(const nn::Sequential<float>& net) {
  Flops f;
  nn::Shape in = net.input_shape();
  bool first = true;
  for (std::size_t i = 0; i < net.num_layers(); ++i) {
    const auto& l = net.layer(i);
    const nn::Shape out = l.output_shape();
    if (l.num_params() > 0) {
      const double macs = static_cast<double>(l.num_params() - out.c) * out.h * out.w;  // weights x positions
      f.fwd += 2 * macs;
      f.bwd += 2 * macs * (first ? 1 : 2);
      first = false;
    }
    in = out;
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nn-bench: Eigen GEMM against the Nature CNN, in one process"};
  int threads = 1, reps = 5;
  app.add_option("--threads", threads, "Eigen threads (OpenMP)")->check(CLI::Range(1, 64));
  app.add_option("--reps", reps, "timed repetitions per figure (median)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  Eigen::setNbThreads(threads);
  omp_set_num_threads(threads);

  const int n = 1024;
  nn::Mat<float> a = nn::Mat<float>::Random(n, n), b = nn::Mat<float>::Random(n, n), c(n, n);
  const double t_gemm = median_seconds([&] { c.noalias() = a * b; }, reps);
  const double gemm = 2.0 * n * n * n / t_gemm / 1e9;
  fmt::print("nn-bench: {} thread(s), Eigen {}.{}.{}\n", Eigen::nbThreads(), EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
             EIGEN_MINOR_VERSION);
  fmt::print("  GEMM 1024^3 float                 {:8.2f} ms  {:7.1f} GFLOP/s\n", 1e3 * t_gemm, gemm);

  auto net = nn::nature_cnn<float>(nn::Shape{4, 84, 84}, 512);
  net.init(nn::InitKind::kOrthogonal, 1.4142, 1.4142, 1);
  const Flops f = count_flops(net);
  net.set_training(false);
  for (int batch : {1, 8, 64}) {
    const nn::Mat<float> x = nn::Mat<float>::Random(batch, 4 * 84 * 84).cwiseAbs();
    const double t = median_seconds([&] { net.forward(x); }, reps * 4);
    const double gf = f.fwd * batch / t / 1e9;
    fmt::print("  Nature CNN forward, batch {:3d}     {:8.2f} ms  {:7.1f} GFLOP/s  ({:4.0f}% of GEMM)\n", batch, 1e3 * t,
               gf, 100 * gf / gemm);
  }
  net.set_training(true);
  const int batch = 256;
  const nn::Mat<float> x = nn::Mat<float>::Random(batch, 4 * 84 * 84).cwiseAbs();
  const nn::Mat<float> dy = nn::Mat<float>::Random(batch, 512);
  optim::Adam adam(net.params().size(), optim::adam_preset("adam_ppo"));
  const double t = median_seconds(
      [&] {
        net.zero_grad();
        net.forward(x);
        net.backward(dy);
        adam.step(net.params(), net.grads());
      },
      reps);
  const double gf = (f.fwd + f.bwd) * batch / t / 1e9;
  fmt::print("  Nature CNN fwd+bwd+Adam, batch 256 {:7.1f} ms  {:7.1f} GFLOP/s  ({:4.0f}% of GEMM)\n", 1e3 * t, gf,
             100 * gf / gemm);
  return 0;
}
