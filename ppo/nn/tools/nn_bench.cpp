// nn-bench: in one process, Eigen's float GEMM at 1024^3, then the Nature CNN on 4x84x84 input:
// forward (inference) at batch 1, 8, 64 and forward+backward+Adam at batch 256, each as GFLOP/s and
// as a ratio to the GEMM (absolute times drift on a shared machine); --layers adds each layer.
#include <algorithm>
#include <memory>
#include <random>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "optim/adam.h"
#include "ppo/nn/conv_onednn.h"
#include "ppo/nn/sequential.h"
#include "ppo/nn/threads.h"
#include "util/eigen.h"

using namespace kerb;
using clock_type = std::chrono::steady_clock;

namespace {

template <class F>
double seconds(F&& f) {
  const auto a = clock_type::now();
  f();
  return std::chrono::duration<double>(clock_type::now() - a).count();
}

template <class F>
double median_seconds(F&& f, int reps) {
  std::vector<double> t;
  f();  // warm-up: sizes buffers, faults pages
  for (int i = 0; i < reps; ++i) t.push_back(seconds(f));
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The GEMM every figure is compared with, run right before each timed repetition of the figure: on
// a shared machine the speed drifts by tens of percent within seconds, and a ratio of two timings
// taken together drifts much less than either.
struct GemmBaseline {
  static constexpr int kN = 1024;
  nn::Mat<float> a = nn::Mat<float>::Random(kN, kN), b = nn::Mat<float>::Random(kN, kN), c{kN, kN};
  double flops() const { return 2.0 * kN * kN * kN; }
  void run() { c.noalias() = a * b; }
};

struct Timing {
  double seconds;  // median
  double ratio;    // median over repetitions of (figure's GFLOP/s) / (adjacent GEMM's GFLOP/s)
};

template <class F>
Timing timed_against_gemm(GemmBaseline& g, double flops, F&& f, int reps) {
  std::vector<double> t, r;
  f();
  for (int i = 0; i < reps; ++i) {
    const double tg = seconds([&] { g.run(); });
    const double tf = seconds(f);
    t.push_back(tf);
    r.push_back((flops / tf) / (g.flops() / tg));
  }
  std::sort(t.begin(), t.end());
  std::sort(r.begin(), r.end());
  return {t[t.size() / 2], r[r.size() / 2]};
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

// Per layer of the Nature CNN at the given batch: forward and backward (the first layer without an input
// gradient, as in training), each with its GFLOP/s, so a reader sees which layer misses the GEMM rate.
// A conv that can run either algorithm is timed both ways (an A/B in one process); the sum counts
// the one the network picks (pick_conv_algorithm).
void layer_breakdown(GemmBaseline& g, int reps, int batch, double width, int hidden) {
  auto ch = [&](int c) { return std::max(1, static_cast<int>(c * width + 0.5)); };  // as nature_cnn rounds
  struct Entry {
    std::unique_ptr<nn::Layer<float>> layer;
    nn::Shape in;
    bool first, counted;
    const char* label;
  };
  std::vector<Entry> entries;
  nn::Shape s{4, 84, 84};
  auto conv = [&](int out, int k, int stride) {
    const bool first = entries.empty();
    const nn::ConvAlgorithm picked = nn::onednn_available() ? nn::ConvAlgorithm::kOneDnn : nn::pick_conv_algorithm(s, k, stride);
    const nn::Shape in = s;
    auto add = [&](nn::ConvAlgorithm a, const char* label) {
      entries.push_back({nn::make_conv2d<float>(in, out, k, stride, a), in, first, a == picked, label});
    };
    add(nn::ConvAlgorithm::kIm2col, picked == nn::ConvAlgorithm::kIm2col ? "im2col (picked)" : "im2col");
    if (k % stride == 0) add(nn::ConvAlgorithm::kShifted, picked == nn::ConvAlgorithm::kShifted ? "shifted (picked)" : "shifted");
    if (nn::onednn_available()) add(nn::ConvAlgorithm::kOneDnn, picked == nn::ConvAlgorithm::kOneDnn ? "oneDNN (picked)" : "oneDNN");
    s = entries.back().layer->output_shape();
  };
  auto other = [&](std::unique_ptr<nn::Layer<float>> l) {
    const nn::Shape in = s;
    s = l->output_shape();
    entries.push_back({std::move(l), in, false, true, ""});
  };
  conv(ch(32), 8, 4);
  other(nn::make_activation<float>(s, "relu"));
  conv(ch(64), 4, 2);
  other(nn::make_activation<float>(s, "relu"));
  conv(ch(64), 3, 1);
  other(nn::make_activation<float>(s, "relu"));
  other(nn::make_linear<float>(s, hidden));
  std::mt19937_64 rng(1);
  double total = 0;
  fmt::print("  per layer, batch {} (forward | backward):\n", batch);
  for (Entry& e : entries) {
    nn::Layer<float>& l = *e.layer;
    std::vector<float> params(l.num_params()), grads(l.num_params());
    l.bind(params.data(), grads.data());
    l.init(nn::InitKind::kOrthogonal, 1.4142, rng);
    const nn::Shape out = l.output_shape();
    const nn::Mat<float> x = nn::Mat<float>::Random(batch, e.in.size());
    nn::Mat<float> y(batch, out.size()), dx(batch, e.in.size());
    const nn::Mat<float> dy = nn::Mat<float>::Random(batch, out.size());
    const double macs = l.num_params() > 0 ? static_cast<double>(l.num_params() - out.c) * out.h * out.w * batch : 0;
    const Timing tf = timed_against_gemm(g, 2 * macs, [&] { l.forward(x, y); }, reps);
    const Timing tb =
        timed_against_gemm(g, 2 * macs * (e.first ? 1 : 2), [&] { l.backward(x, y, dy, e.first ? nullptr : &dx); }, reps);
    if (e.counted) total += tf.seconds + tb.seconds;
    const std::string name = l.name() + (*e.label ? std::string(" ") + e.label : "");
    if (macs > 0)
      fmt::print("    {:40s} {:7.2f} ms {:4.0f}% | {:7.2f} ms {:4.0f}% of GEMM\n", name, 1e3 * tf.seconds,
                 100 * tf.ratio, 1e3 * tb.seconds, 100 * tb.ratio);
    else
      fmt::print("    {:40s} {:7.2f} ms      | {:7.2f} ms\n", name, 1e3 * tf.seconds, 1e3 * tb.seconds);
  }
  fmt::print("    sum of the picked layers {:7.1f} ms\n", 1e3 * total);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nn-bench: Eigen GEMM against the Nature CNN, in one process"};
  int threads = 1, reps = 5, layer_batch = 256, hidden = 512;
  double width = 1.0;
  bool layers = false;
  app.add_option("--threads", threads, "Eigen threads (OpenMP)")->check(CLI::Range(1, 64));
  app.add_option("--reps", reps, "timed repetitions per figure (median)")->check(CLI::PositiveNumber);
  app.add_flag("--layers", layers, "also time each layer's forward and backward");
  app.add_option("--batch", layer_batch, "--layers: the batch (PPO's update runs 128-sample halves)")
      ->check(CLI::PositiveNumber);
  app.add_option("--width", width, "--layers: the CNN's channel multiplier (ppo-train's cnn_width)")
      ->check(CLI::Range(0.05, 4.0));
  app.add_option("--hidden", hidden, "--layers: the linear layer's width (ppo-train's hidden)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  nn::set_compute_threads(threads);

  GemmBaseline g;
  const double t_gemm = median_seconds([&] { g.run(); }, reps);
  fmt::print("nn-bench: {} thread(s), Eigen {}.{}.{}; each figure's ratio is to a GEMM run just before it\n",
             Eigen::nbThreads(), EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  fmt::print("  GEMM 1024^3 float                 {:8.2f} ms  {:7.1f} GFLOP/s\n", 1e3 * t_gemm, g.flops() / t_gemm / 1e9);
  auto net = nn::nature_cnn<float>(nn::Shape{4, 84, 84}, 512);
  net.init(nn::InitKind::kOrthogonal, 1.4142, 1.4142, 1);
  const Flops f = count_flops(net);
  net.set_training(false);
  for (int batch : {1, 8, 64}) {
    const nn::Mat<float> x = nn::Mat<float>::Random(batch, 4 * 84 * 84).cwiseAbs();
    const Timing t = timed_against_gemm(g, f.fwd * batch, [&] { net.forward(x); }, reps * 4);
    fmt::print("  Nature CNN forward, batch {:3d}     {:8.2f} ms  {:7.1f} GFLOP/s  ({:4.0f}% of GEMM)\n", batch,
               1e3 * t.seconds, f.fwd * batch / t.seconds / 1e9, 100 * t.ratio);
  }
  net.set_training(true);
  const int batch = 256;
  const nn::Mat<float> x = nn::Mat<float>::Random(batch, 4 * 84 * 84).cwiseAbs();
  const nn::Mat<float> dy = nn::Mat<float>::Random(batch, 512);
  optim::Adam adam(net.params().size(), optim::adam_preset("adam_ppo"));
  const Timing t = timed_against_gemm(
      g, (f.fwd + f.bwd) * batch,
      [&] {
        net.zero_grad();
        net.forward(x);
        net.backward(dy);
        adam.step(net.params(), net.grads());
      },
      reps);
  fmt::print("  Nature CNN fwd+bwd+Adam, batch 256 {:7.1f} ms  {:7.1f} GFLOP/s  ({:4.0f}% of GEMM)\n", 1e3 * t.seconds,
             (f.fwd + f.bwd) * batch / t.seconds / 1e9, 100 * t.ratio);
  if (layers) layer_breakdown(g, reps, layer_batch, width, hidden);
  return 0;
}
