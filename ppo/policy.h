#pragma once
// The policy heads, one place for each operation on them: sample, mode, log-prob, entropy and
// their derivatives, and the map from a stored action to the env's action. Rollout, evaluation and
// PPO's loss all go through a PolicyHead, so a head is written once.
//
//   Diagonal Gaussian over an unbounded u: log p(u) = sum_j -((u_j - mu_j)^2 / (2 s_j^2)) - log s_j - log(2 pi)/2
//     d log p / d mu_j = (u_j - mu_j) / s_j^2,   d log p / d log s_j = (u_j - mu_j)^2 / s_j^2 - 1
//     entropy = sum_j log s_j + (1 + log 2 pi) / 2,   d H / d log s_j = 1
//   The env action is a = clip(u, -1, 1) ("gaussian": clipped outside the distribution, u is stored)
//   or a = tanh(u) ("tanh_gaussian"): log p(a) = log p(u) - sum_j log(1 - tanh(u_j)^2). The
//   correction depends only on the stored u, so the PPO ratio and its gradient are the Gaussian's.
//   The squashed entropy has no closed form; the Gaussian's is used as the bonus.
//   Categorical over logits z: log p(k) = z_k - logsumexp(z), d/dz_i = [i = k] - p_i,
//     H = -sum p log p, dH/dz_i = -p_i (log p_i + H).
//   Beta (Chou et al. 2017; xtma's CarRacing PPO): per action dimension j the row holds (r_a, r_b)
//   and a = 1 + softplus(r_a), b = 1 + softplus(r_b), so the density is unimodal and zero at the
//   ends; x in (0, 1) is stored and the env action is low + x (high - low), no clipping.
//     log p(x) = (a-1) log x + (b-1) log(1-x) - log B(a, b)
//     d/da = log x - psi(a) + psi(a+b),   d/db = log(1-x) - psi(b) + psi(a+b)
//     H = log B(a, b) - (a-1) psi(a) - (b-1) psi(b) + (a+b-2) psi(a+b)
//     dH/da = (a+b-2) psi'(a+b) - (a-1) psi'(a),   dH/db = (a+b-2) psi'(a+b) - (b-1) psi'(b)
//     and da/dr_a = sigmoid(r_a). The deterministic action is the mean a / (a+b), which lies strictly
//   inside (0, 1) for a, b > 1 (a car never gives full throttle), or the mode (a-1) / (a+b-2).
// The formulas take float or double inputs and compute in double; the double instances are what
// the gradient checks run on.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>

#include "env/core/env.h"

namespace kerb::ppo {

inline constexpr double kLog2Pi = 1.8378770664093453;

template <class T, class U = T>
double gaussian_log_prob(const U* u, const T* mean, const T* log_std, int d) {
  double lp = 0;
  for (int j = 0; j < d; ++j) {
    const double s = std::exp(double(log_std[j]));
    const double z = (double(u[j]) - mean[j]) / s;
    lp += -0.5 * z * z - log_std[j] - 0.5 * kLog2Pi;
  }
  return lp;
}

// Adds w * d log p / d mean and w * d log p / d log_std.
template <class T, class U = T>
void gaussian_log_prob_grad(const U* u, const T* mean, const T* log_std, int d, double w, T* dmean, double* dlog_std) {
  for (int j = 0; j < d; ++j) {
    const double var = std::exp(2.0 * log_std[j]);
    const double diff = double(u[j]) - mean[j];
    dmean[j] += static_cast<T>(w * diff / var);
    dlog_std[j] += w * (diff * diff / var - 1.0);
  }
}

template <class T>
double gaussian_entropy(const T* log_std, int d) {
  double h = 0;
  for (int j = 0; j < d; ++j) h += log_std[j] + 0.5 * (1.0 + kLog2Pi);
  return h;
}

// sum_j log(1 - tanh(u_j)^2), computed stably as 2 (log 2 - u - softplus(-2u)).
template <class T>
double tanh_log_det(const T* u, int d) {
  double s = 0;
  for (int j = 0; j < d; ++j) {
    const double x = u[j];
    const double sp = x > -20 ? std::log1p(std::exp(-2 * x)) : -2 * x;
    s += 2 * (std::log(2.0) - x - sp);
  }
  return s;
}

template <class T>
double log_sum_exp(const T* z, int n) {
  double m = z[0];
  for (int i = 1; i < n; ++i) m = std::max(m, double(z[i]));
  double s = 0;
  for (int i = 0; i < n; ++i) s += std::exp(z[i] - m);
  return m + std::log(s);
}

template <class T>
double categorical_log_prob(const T* z, int n, int k) {
  return z[k] - log_sum_exp(z, n);
}

template <class T>
double categorical_entropy(const T* z, int n) {
  const double lse = log_sum_exp(z, n);
  double h = 0;
  for (int i = 0; i < n; ++i) {
    const double lp = z[i] - lse;
    h -= std::exp(lp) * lp;
  }
  return h;
}

// Adds w_lp * d log p(k)/dz + w_h * dH/dz to dz.
template <class T>
void categorical_grads(const T* z, int n, int k, double w_lp, double w_h, T* dz) {
  const double lse = log_sum_exp(z, n);
  const double h = categorical_entropy(z, n);
  for (int i = 0; i < n; ++i) {
    const double lp = z[i] - lse, p = std::exp(lp);
    dz[i] += static_cast<T>(w_lp * ((i == k ? 1.0 : 0.0) - p) + w_h * (-p * (lp + h)));
  }
}

// A stored Beta sample is kept this far inside (0, 1): float cannot hold 1 - x much closer to 1.
inline constexpr double kBetaEdge = 1e-6;

inline double softplus(double r) { return r > 20 ? r : std::log1p(std::exp(r)); }
inline double sigmoid(double r) { return 1 / (1 + std::exp(-r)); }

// (a, b) of dimension j from its two raw outputs.
template <class T>
void beta_params(const T* row, int j, double& a, double& b) {
  a = 1 + softplus(double(row[2 * j]));
  b = 1 + softplus(double(row[2 * j + 1]));
}

template <class T, class U = T>
double beta_log_prob(const U* x, const T* row, int d) {
  double lp = 0;
  for (int j = 0; j < d; ++j) {
    double a, b;
    beta_params(row, j, a, b);
    const double v = std::clamp(double(x[j]), kBetaEdge, 1 - kBetaEdge);
    lp += (a - 1) * std::log(v) + (b - 1) * std::log1p(-v) - boost::math::lgamma(a) - boost::math::lgamma(b) +
          boost::math::lgamma(a + b);
  }
  return lp;
}

template <class T>
double beta_entropy(const T* row, int d) {
  double h = 0;
  for (int j = 0; j < d; ++j) {
    double a, b;
    beta_params(row, j, a, b);
    using boost::math::digamma;
    h += boost::math::lgamma(a) + boost::math::lgamma(b) - boost::math::lgamma(a + b) - (a - 1) * digamma(a) -
         (b - 1) * digamma(b) + (a + b - 2) * digamma(a + b);
  }
  return h;
}

// Adds w_lp * d log p(x) / d row + w_h * dH / d row to drow.
template <class T, class U = T>
void beta_grads(const U* x, const T* row, int d, double w_lp, double w_h, T* drow) {
  using boost::math::digamma;
  using boost::math::trigamma;
  for (int j = 0; j < d; ++j) {
    double a, b;
    beta_params(row, j, a, b);
    const double v = std::clamp(double(x[j]), kBetaEdge, 1 - kBetaEdge);
    const double psi_ab = digamma(a + b), tri_ab = trigamma(a + b);
    const double dlp_a = std::log(v) - digamma(a) + psi_ab, dlp_b = std::log1p(-v) - digamma(b) + psi_ab;
    const double dh_a = (a + b - 2) * tri_ab - (a - 1) * trigamma(a);
    const double dh_b = (a + b - 2) * tri_ab - (b - 1) * trigamma(b);
    drow[2 * j] += static_cast<T>((w_lp * dlp_a + w_h * dh_a) * sigmoid(double(row[2 * j])));
    drow[2 * j + 1] += static_cast<T>((w_lp * dlp_b + w_h * dh_b) * sigmoid(double(row[2 * j + 1])));
  }
}

// The random streams of action sampling (and of the learner's minibatch shuffles, which share
// the engine). Its text form is part of a checkpoint, so a resumed run draws the same numbers.
struct SamplingRng {
  std::mt19937_64 engine;
  std::normal_distribution<float> normal{0.f, 1.f};
  std::uniform_real_distribution<double> uniform{0.0, 1.0};

  explicit SamplingRng(std::uint64_t seed = 0) : engine(seed) {}
  std::string save() const;
  void load(const std::string& text);
};

enum class PolicyKind { kCategorical, kGaussian, kTanhGaussian, kBeta };

// One head over one row of the network's policy output (logits, the Gaussian's means, or the
// Beta's raw (a, b) pairs) and, for the Gaussians, the state-independent log std. A stored action
// u is what the loss re-scores: the index for categorical, the unsquashed sample for the
// Gaussians, the sample in (0, 1) for the Beta.
class PolicyHead {
 public:
  // distribution: "gaussian", "tanh_gaussian" or "beta" for a continuous env; ignored for a
  // discrete one. beta_action: what mode() gives for a Beta, "mean" or "mode".
  PolicyHead(const env::EnvSpec& spec, const std::string& distribution, const std::string& beta_action = "mean");

  PolicyKind kind() const { return kind_; }
  bool discrete() const { return kind_ == PolicyKind::kCategorical; }
  bool gaussian() const { return kind_ == PolicyKind::kGaussian || kind_ == PolicyKind::kTanhGaussian; }
  int dim() const { return kind_ == PolicyKind::kBeta ? 2 * dim_ : dim_; }  // floats per output row
  int action_width() const { return discrete() ? 1 : dim_; }               // floats per stored action
  int log_std_size() const { return gaussian() ? dim_ : 0; }

  void sample(const float* row, const float* log_std, SamplingRng& rng, float* u) const;
  // Sampling in two halves, for a rollout whose envs are stepped on several threads: the random
  // draws of one sample (noise_width() of them, taken from rng in the order sample() takes them),
  // then the sample they make with a row. draw_noise then sample_from_noise is sample(), bit for
  // bit. The Beta's draws depend on its row (rejection sampling), so it has none (width 0).
  int noise_width() const { return kind_ == PolicyKind::kBeta ? 0 : discrete() ? 1 : dim_; }
  void draw_noise(SamplingRng& rng, double* noise) const;
  void sample_from_noise(const float* row, const float* log_std, const double* noise, float* u) const;
  void mode(const float* row, float* u) const;  // the deterministic action: argmax, the mean, or the Beta's mode
  // The env's action for a stored u: the index, or the squashed (clipped or tanh) u scaled from
  // [-1, 1] to the env's bounds. out holds action_width() floats.
  void env_action(const float* u, float* out) const;

  template <class T>
  double log_prob(const T* row, const T* log_std, const float* u) const {
    if (discrete()) return categorical_log_prob(row, dim_, static_cast<int>(u[0]));
    if (kind_ == PolicyKind::kBeta) return beta_log_prob(u, row, dim_);
    return gaussian_log_prob(u, row, log_std, dim_);
  }
  template <class T>
  double entropy(const T* row, const T* log_std) const {
    if (discrete()) return categorical_entropy(row, dim_);
    return kind_ == PolicyKind::kBeta ? beta_entropy(row, dim_) : gaussian_entropy(log_std, dim_);
  }
  // Adds w_lp * d log p(u) / d row to drow (and / d log std to dlog_std), and, for categorical and
  // Beta, w_h * dH / d row. The Gaussians' dH / d log std = 1 is the same for every sample, so the
  // loss adds it once per minibatch.
  template <class T>
  void grads(const T* row, const T* log_std, const float* u, double w_lp, double w_h, T* drow, double* dlog_std) const {
    if (discrete()) return categorical_grads(row, dim_, static_cast<int>(u[0]), w_lp, w_h, drow);
    if (kind_ == PolicyKind::kBeta) return beta_grads(u, row, dim_, w_lp, w_h, drow);
    gaussian_log_prob_grad(u, row, log_std, dim_, w_lp, drow, dlog_std);
  }

 private:
  void draw_noise_one(SamplingRng& rng, double& z) const;
  void sample_one(const float* row, const float* log_std, int j, double z, float* u) const;

  PolicyKind kind_;
  bool beta_mode_;
  int dim_;
  std::vector<float> low_, high_;
};

}  // namespace kerb::ppo
