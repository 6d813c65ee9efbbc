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
// The formulas take float or double inputs and compute in double; the double instances are what
// the gradient checks run on.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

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

enum class PolicyKind { kCategorical, kGaussian, kTanhGaussian };

// One head over one row of the network's policy output (logits, or the Gaussian's means) and,
// for the Gaussians, the state-independent log std. A stored action u is what the loss re-scores:
// the index for categorical, the unsquashed sample for the Gaussians.
class PolicyHead {
 public:
  // distribution: "gaussian" or "tanh_gaussian" for a continuous env; ignored for a discrete one.
  PolicyHead(const env::EnvSpec& spec, const std::string& distribution);

  PolicyKind kind() const { return kind_; }
  bool discrete() const { return kind_ == PolicyKind::kCategorical; }
  int dim() const { return dim_; }                       // floats per output row
  int action_width() const { return discrete() ? 1 : dim_; }  // floats per stored action

  void sample(const float* row, const float* log_std, SamplingRng& rng, float* u) const;
  void mode(const float* row, float* u) const;  // argmax, or the mean
  // The env's action for a stored u: the index, or the squashed (clipped or tanh) u scaled from
  // [-1, 1] to the env's bounds. out holds action_width() floats.
  void env_action(const float* u, float* out) const;

  template <class T>
  double log_prob(const T* row, const T* log_std, const float* u) const {
    if (discrete()) return categorical_log_prob(row, dim_, static_cast<int>(u[0]));
    return gaussian_log_prob(u, row, log_std, dim_);
  }
  template <class T>
  double entropy(const T* row, const T* log_std) const {
    return discrete() ? categorical_entropy(row, dim_) : gaussian_entropy(log_std, dim_);
  }
  // Adds w_lp * d log p(u) / d row to drow (and / d log std to dlog_std), and, for categorical,
  // w_h * dH / d row. The Gaussians' dH / d log std = 1 is the same for every sample, so the loss
  // adds it once per minibatch.
  template <class T>
  void grads(const T* row, const T* log_std, const float* u, double w_lp, double w_h, T* drow, double* dlog_std) const {
    if (discrete()) return categorical_grads(row, dim_, static_cast<int>(u[0]), w_lp, w_h, drow);
    gaussian_log_prob_grad(u, row, log_std, dim_, w_lp, drow, dlog_std);
  }

 private:
  PolicyKind kind_;
  int dim_;
  std::vector<float> low_, high_;
};

}  // namespace kerb::ppo
