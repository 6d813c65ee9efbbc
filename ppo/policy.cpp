#include "ppo/policy.h"

#include <sstream>
#include <stdexcept>

namespace kerb::ppo {

std::string SamplingRng::save() const {
  std::ostringstream s;
  s << engine << ' ' << normal << ' ' << uniform;
  return s.str();
}

void SamplingRng::load(const std::string& text) {
  std::istringstream s(text);
  s >> engine >> normal >> uniform;
  if (!s) throw std::runtime_error("the sampling state is unreadable");
}

namespace {

// Gamma(shape, 1) for shape >= 1 by Marsaglia and Tsang's squeeze (ACM TOMS 26(3), 2000), on the
// sampling streams a checkpoint saves (std::gamma_distribution would keep a state of its own).
double gamma_sample(double shape, SamplingRng& rng) {
  const double d = shape - 1.0 / 3.0, c = 1 / std::sqrt(9 * d);
  for (;;) {
    const double z = rng.normal(rng.engine);
    const double t = 1 + c * z;
    if (t <= 0) continue;
    const double v = t * t * t;
    const double u = rng.uniform(rng.engine);
    if (u < 1 - 0.0331 * z * z * z * z || std::log(u) < 0.5 * z * z + d - d * v + d * std::log(v)) return d * v;
  }
}

PolicyKind kind_of(const env::EnvSpec& spec, const std::string& distribution) {
  if (spec.discrete()) return PolicyKind::kCategorical;
  if (distribution == "gaussian") return PolicyKind::kGaussian;
  if (distribution == "tanh_gaussian") return PolicyKind::kTanhGaussian;
  if (distribution == "beta") return PolicyKind::kBeta;
  throw std::invalid_argument("distribution must be gaussian, tanh_gaussian or beta, got '" + distribution + "'");
}

}  // namespace

PolicyHead::PolicyHead(const env::EnvSpec& spec, const std::string& distribution, const std::string& beta_action)
    : kind_(kind_of(spec, distribution)),
      beta_mode_(beta_action == "mode"),
      dim_(spec.discrete() ? spec.num_actions : spec.action_dim),
      low_(spec.action_low),
      high_(spec.action_high) {
  if (beta_action != "mean" && beta_action != "mode")
    throw std::invalid_argument("beta_action must be mean or mode, got '" + beta_action + "'");
  if (dim_ < 1) throw std::invalid_argument("the env '" + spec.name + "' declares no actions");
  if (!discrete() && (low_.size() != static_cast<std::size_t>(dim_) || high_.size() != static_cast<std::size_t>(dim_)))
    throw std::invalid_argument("the env '" + spec.name + "' declares action bounds of the wrong size");
}

void PolicyHead::sample(const float* row, const float* log_std, SamplingRng& rng, float* u) const {
  if (kind_ == PolicyKind::kBeta) {
    for (int j = 0; j < dim_; ++j) {
      double a, b;
      beta_params(row, j, a, b);
      const double ga = gamma_sample(a, rng), gb = gamma_sample(b, rng);
      u[j] = static_cast<float>(std::clamp(ga / (ga + gb), kBetaEdge, 1 - kBetaEdge));
    }
    return;
  }
  // One draw at a time, each used as it comes: what draw_noise and sample_from_noise split.
  for (int j = 0; j < noise_width(); ++j) {
    double z;
    draw_noise_one(rng, z);
    sample_one(row, log_std, j, z, u);
  }
}

void PolicyHead::draw_noise(SamplingRng& rng, double* noise) const {
  if (kind_ == PolicyKind::kBeta) throw std::logic_error("a Beta policy's draws depend on its row");
  for (int j = 0; j < noise_width(); ++j) draw_noise_one(rng, noise[j]);
}

void PolicyHead::sample_from_noise(const float* row, const float* log_std, const double* noise, float* u) const {
  if (kind_ == PolicyKind::kBeta) throw std::logic_error("a Beta policy's draws depend on its row");
  for (int j = 0; j < noise_width(); ++j) sample_one(row, log_std, j, noise[j], u);
}

// A categorical sample takes one uniform, a Gaussian one standard normal per dimension (a float,
// held exactly in the double).
void PolicyHead::draw_noise_one(SamplingRng& rng, double& z) const {
  z = discrete() ? rng.uniform(rng.engine) : static_cast<double>(rng.normal(rng.engine));
}

void PolicyHead::sample_one(const float* row, const float* log_std, int j, double z, float* u) const {
  if (discrete()) {
    // Inverse CDF on the uniform draw; the last action takes what rounding leaves.
    const double lse = log_sum_exp(row, dim_);
    double acc = 0;
    int k = dim_ - 1;
    for (int i = 0; i < dim_; ++i) {
      acc += std::exp(row[i] - lse);
      if (z < acc) {
        k = i;
        break;
      }
    }
    u[0] = static_cast<float>(k);
    return;
  }
  u[j] = row[j] + std::exp(log_std[j]) * static_cast<float>(z);
}

void PolicyHead::mode(const float* row, float* u) const {
  if (discrete()) {
    u[0] = static_cast<float>(std::max_element(row, row + dim_) - row);
    return;
  }
  if (kind_ == PolicyKind::kBeta) {
    for (int j = 0; j < dim_; ++j) {
      double a, b;
      beta_params(row, j, a, b);
      // a, b > 1, so a + b - 2 > 0 except where both softplus terms underflow (a uniform Beta).
      const double s = a + b - 2;
      u[j] = static_cast<float>(!beta_mode_ ? a / (a + b) : s > 0 ? (a - 1) / s : 0.5);
    }
    return;
  }
  std::copy(row, row + dim_, u);
}

void PolicyHead::env_action(const float* u, float* out) const {
  if (discrete()) {
    out[0] = u[0];
    return;
  }
  for (int j = 0; j < dim_; ++j) {
    if (kind_ == PolicyKind::kBeta) {
      out[j] = low_[j] + std::clamp(u[j], 0.f, 1.f) * (high_[j] - low_[j]);
      continue;
    }
    const float a = std::clamp(kind_ == PolicyKind::kTanhGaussian ? std::tanh(u[j]) : u[j], -1.f, 1.f);
    out[j] = low_[j] + 0.5f * (a + 1.f) * (high_[j] - low_[j]);
  }
}

}  // namespace kerb::ppo
