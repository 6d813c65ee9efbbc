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

PolicyHead::PolicyHead(const env::EnvSpec& spec, const std::string& distribution)
    : kind_(spec.discrete() ? PolicyKind::kCategorical
            : distribution == "tanh_gaussian" ? PolicyKind::kTanhGaussian
                                              : PolicyKind::kGaussian),
      dim_(spec.discrete() ? spec.num_actions : spec.action_dim),
      low_(spec.action_low),
      high_(spec.action_high) {
  if (!spec.discrete() && distribution != "gaussian" && distribution != "tanh_gaussian")
    throw std::invalid_argument("distribution must be gaussian or tanh_gaussian, got '" + distribution + "'");
  if (dim_ < 1) throw std::invalid_argument("the env '" + spec.name + "' declares no actions");
  if (!discrete() && (low_.size() != static_cast<std::size_t>(dim_) || high_.size() != static_cast<std::size_t>(dim_)))
    throw std::invalid_argument("the env '" + spec.name + "' declares action bounds of the wrong size");
}

void PolicyHead::sample(const float* row, const float* log_std, SamplingRng& rng, float* u) const {
  if (discrete()) {
    // Inverse CDF on one uniform draw; the last action takes what rounding leaves.
    const double lse = log_sum_exp(row, dim_);
    const double x = rng.uniform(rng.engine);
    double acc = 0;
    int k = dim_ - 1;
    for (int j = 0; j < dim_; ++j) {
      acc += std::exp(row[j] - lse);
      if (x < acc) {
        k = j;
        break;
      }
    }
    u[0] = static_cast<float>(k);
    return;
  }
  for (int j = 0; j < dim_; ++j) u[j] = row[j] + std::exp(log_std[j]) * rng.normal(rng.engine);
}

void PolicyHead::mode(const float* row, float* u) const {
  if (discrete()) {
    u[0] = static_cast<float>(std::max_element(row, row + dim_) - row);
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
    const float a = std::clamp(kind_ == PolicyKind::kTanhGaussian ? std::tanh(u[j]) : u[j], -1.f, 1.f);
    out[j] = low_[j] + 0.5f * (a + 1.f) * (high_[j] - low_[j]);
  }
}

}  // namespace kerb::ppo
