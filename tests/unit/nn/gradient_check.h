#pragma once
// The one gradient-check harness for every hand-derived gradient: central finite differences in
// double precision against the analytic derivatives. For layers and networks the function is the
// loss L = sum(G * f(x)) for a fixed random G; PPO's loss is checked through FiniteDifferences.
// Relative error |a - n| / max(|a| + |n|, 1e-8). Kink rule: where the function has kinks (ReLU), a
// coordinate whose estimates at steps h and h/2 disagree straddles one and is skipped (and counted).
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ppo/nn/sequential.h"

namespace kerb::test {

struct GradCheck {
  double max_rel_error = 0;
  int checked = 0, skipped = 0;
};

// Compares analytic derivatives with central differences of a scalar function f() in the
// variables it reads; with kinks, the kink rule above.
class FiniteDifferences {
 public:
  explicit FiniteDifferences(bool kinks, double h = 1e-6) : kinks_(kinks), h_(h) {}
  template <class F>
  void compare(double analytic, double& variable, F&& f) {
    const double n1 = central(variable, f, h_);
    if (kinks_) {
      const double n2 = central(variable, f, h_ / 2);
      if (std::abs(n1 - n2) > 1e-5 * std::max(1.0, std::abs(n1))) {
        ++result_.skipped;
        return;
      }
    }
    result_.max_rel_error =
        std::max(result_.max_rel_error, std::abs(analytic - n1) / std::max(std::abs(analytic) + std::abs(n1), 1e-8));
    ++result_.checked;
  }
  const GradCheck& result() const { return result_; }

 private:
  template <class F>
  static double central(double& v, F&& f, double step) {
    const double keep = v;
    v = keep + step;
    const double up = f();
    v = keep - step;
    const double down = f();
    v = keep;
    return (up - down) / (2 * step);
  }
  bool kinks_;
  double h_;
  GradCheck result_;
};

inline GradCheck check_gradients(nn::Sequential<double>& net, int batch, std::uint64_t seed,
                                 int max_params = 400, int max_inputs = 200) {
  using M = nn::Mat<double>;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  M x(batch, net.input_shape().size());
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = nd(rng);
  const auto out = net.output_shape().size();
  M g(batch, out);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = nd(rng);
  auto loss = [&](const M& in) { return (net.forward(in).array() * g.array()).sum(); };

  net.zero_grad();
  net.forward(x);
  const M dx = net.backward(g, true);
  const std::vector<double> analytic(net.grads().begin(), net.grads().end());

  FiniteDifferences fd(net.has_kinks());
  auto params = net.params();
  std::vector<std::size_t> idx(params.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  for (std::size_t k = 0; k < idx.size() && static_cast<int>(k) < max_params; ++k)
    fd.compare(analytic[idx[k]], params[idx[k]], [&] { return loss(x); });
  M xv = x;
  std::vector<Eigen::Index> xi(static_cast<std::size_t>(x.size()));
  for (std::size_t i = 0; i < xi.size(); ++i) xi[i] = static_cast<Eigen::Index>(i);
  std::shuffle(xi.begin(), xi.end(), rng);
  for (std::size_t k = 0; k < xi.size() && static_cast<int>(k) < max_inputs; ++k)
    fd.compare(dx.data()[xi[k]], xv.data()[xi[k]], [&] { return loss(xv); });
  return fd.result();
}

}  // namespace kerb::test
