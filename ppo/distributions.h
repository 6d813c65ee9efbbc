#pragma once
// The policy distributions, with the derivatives PPO's loss needs written out by hand.
//   Diagonal Gaussian over an unbounded u: log p(u) = sum_j -((u_j - mu_j)^2 / (2 s_j^2)) - log s_j - log(2 pi)/2
//     d log p / d mu_j = (u_j - mu_j) / s_j^2,   d log p / d log s_j = (u_j - mu_j)^2 / s_j^2 - 1
//     entropy = sum_j log s_j + (1 + log 2 pi) / 2,   d H / d log s_j = 1
//   The env action is a = clip(u, -1, 1) ("gaussian": clipped outside the distribution, u is stored)
//   or a = tanh(u) ("tanh_gaussian"): log p(a) = log p(u) - sum_j log(1 - tanh(u_j)^2). The
//   correction depends only on the stored u, so the PPO ratio and its gradient are the Gaussian's.
//   The squashed entropy has no closed form; the Gaussian's is used as the bonus.
//   Categorical over logits z: log p(k) = z_k - logsumexp(z), d/dz_i = [i = k] - p_i,
//     H = -sum p log p, dH/dz_i = -p_i (log p_i + H).
#include <cmath>

namespace kerb::ppo {

inline constexpr double kLog2Pi = 1.8378770664093453;

inline double gaussian_log_prob(const float* u, const float* mean, const float* log_std, int d) {
  double lp = 0;
  for (int j = 0; j < d; ++j) {
    const double s = std::exp(double(log_std[j]));
    const double z = (double(u[j]) - mean[j]) / s;
    lp += -0.5 * z * z - log_std[j] - 0.5 * kLog2Pi;
  }
  return lp;
}

// Adds w * d log p / d mean and w * d log p / d log_std.
inline void gaussian_log_prob_grad(const float* u, const float* mean, const float* log_std, int d, double w,
                                   float* dmean, double* dlog_std) {
  for (int j = 0; j < d; ++j) {
    const double var = std::exp(2.0 * log_std[j]);
    const double diff = double(u[j]) - mean[j];
    dmean[j] += static_cast<float>(w * diff / var);
    dlog_std[j] += w * (diff * diff / var - 1.0);
  }
}

inline double gaussian_entropy(const float* log_std, int d) {
  double h = 0;
  for (int j = 0; j < d; ++j) h += log_std[j] + 0.5 * (1.0 + kLog2Pi);
  return h;
}

// sum_j log(1 - tanh(u_j)^2), computed stably as 2 (log 2 - u - softplus(-2u)).
inline double tanh_log_det(const float* u, int d) {
  double s = 0;
  for (int j = 0; j < d; ++j) {
    const double x = u[j];
    const double sp = x > -20 ? std::log1p(std::exp(-2 * x)) : -2 * x;
    s += 2 * (std::log(2.0) - x - sp);
  }
  return s;
}

inline double log_sum_exp(const float* z, int n) {
  double m = z[0];
  for (int i = 1; i < n; ++i) m = std::max(m, double(z[i]));
  double s = 0;
  for (int i = 0; i < n; ++i) s += std::exp(z[i] - m);
  return m + std::log(s);
}

inline double categorical_log_prob(const float* z, int n, int k) { return z[k] - log_sum_exp(z, n); }

inline double categorical_entropy(const float* z, int n) {
  const double lse = log_sum_exp(z, n);
  double h = 0;
  for (int i = 0; i < n; ++i) {
    const double lp = z[i] - lse;
    h -= std::exp(lp) * lp;
  }
  return h;
}

// Adds w_lp * d log p(k)/dz + w_h * dH/dz to dz.
inline void categorical_grads(const float* z, int n, int k, double w_lp, double w_h, float* dz) {
  const double lse = log_sum_exp(z, n);
  const double h = categorical_entropy(z, n);
  for (int i = 0; i < n; ++i) {
    const double lp = z[i] - lse, p = std::exp(lp);
    dz[i] += static_cast<float>(w_lp * ((i == k ? 1.0 : 0.0) - p) + w_h * (-p * (lp + h)));
  }
}

}  // namespace kerb::ppo
