#include "optim/adam.h"

#include <cmath>
#include <stdexcept>

namespace kerb::optim {
namespace {

void require(bool ok, const std::string& field, double value, const std::string& range) {
  if (!ok)
    throw std::invalid_argument("adam." + field + " = " + std::to_string(value) + " is out of range: it must be " +
                                range);
}

}  // namespace

void AdamConfig::validate() const {
  require(lr > 0 && std::isfinite(lr), "lr", lr, "> 0");
  require(beta1 >= 0 && beta1 < 1, "beta1", beta1, "in [0, 1)");
  require(beta2 >= 0 && beta2 < 1, "beta2", beta2, "in [0, 1)");
  require(eps > 0 && std::isfinite(eps), "eps", eps, "> 0");
  require(weight_decay >= 0 && std::isfinite(weight_decay), "weight_decay", weight_decay, ">= 0");
  require(reset_every >= 0, "reset_every", static_cast<double>(reset_every), ">= 0 (0 = never)");
}

AdamConfig adam_preset(const std::string& name) {
  AdamConfig c;
  if (name == "adam") return c;
  if (name == "adam_ppo") {
    c.eps = 1e-5;
    return c;
  }
  if (name == "nonstationary_adam") {
    c.beta1 = 0.99;
    c.beta2 = 0.99;
    return c;
  }
  std::string known;
  for (const auto& n : adam_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown Adam preset '" + name + "'; known presets: " + known);
}

std::vector<std::string> adam_preset_names() { return {"adam", "adam_ppo", "nonstationary_adam"}; }

Adam::Adam(std::size_t n, AdamConfig cfg) : Optimizer(n, cfg.lr), cfg_(cfg), m_(n, 0.f), v_(n, 0.f) {
  cfg_.validate();
  if (cfg_.amsgrad) vmax_.assign(n, 0.f);
  views_ = {std::span<float>(m_), std::span<float>(v_)};
  if (cfg_.amsgrad) views_.emplace_back(vmax_);
}

void Adam::reset_state() {
  std::fill(m_.begin(), m_.end(), 0.f);
  std::fill(v_.begin(), v_.end(), 0.f);
  std::fill(vmax_.begin(), vmax_.end(), 0.f);
  counters_[0] = 0;
}

void Adam::reset_timestep() { counters_[0] = 0; }

namespace {

struct AdamCoefficients {
  float b1, b2, one_b1, one_b2, step_size, inv_bc2, eps, wd, decay;
};

// One loop per combination of options, with no branch inside, so the compiler vectorises it; each
// coordinate goes through the same float operations in every variant.
template <bool kCoupled, bool kAmsgrad>
void adam_coordinates(std::size_t n, float* __restrict p, const float* __restrict g, float* __restrict m,
                      float* __restrict v, float* __restrict vmax, const AdamCoefficients& k) {
  for (std::size_t i = 0; i < n; ++i) {
    const float old = p[i];
    const float gi = kCoupled ? g[i] + k.wd * old : g[i];
    m[i] = k.b1 * m[i] + k.one_b1 * gi;
    v[i] = k.b2 * v[i] + k.one_b2 * gi * gi;
    float second = v[i];
    if constexpr (kAmsgrad) {
      vmax[i] = std::max(vmax[i], v[i]);
      second = vmax[i];
    }
    const float denom = std::sqrt(second) * k.inv_bc2 + k.eps;
    p[i] = old * k.decay - k.step_size * m[i] / denom;
  }
}

}  // namespace

void Adam::update(float* p, const float* g) {
  if (cfg_.reset_every > 0 && counters_[1] >= cfg_.reset_every) {
    cfg_.reset_kind == AdamReset::kFull ? reset_state() : reset_timestep();
    counters_[1] = 0;
  }
  ++counters_[1];
  const long t = static_cast<long>(++counters_[0]);
  const float b1 = static_cast<float>(cfg_.beta1), b2 = static_cast<float>(cfg_.beta2);
  const float one_b1 = static_cast<float>(1 - cfg_.beta1), one_b2 = static_cast<float>(1 - cfg_.beta2);
  double step_size = lr_, bc2_sqrt = 1;
  if (cfg_.bias_correction) {
    step_size = lr_ / (1 - std::pow(cfg_.beta1, static_cast<double>(t)));
    bc2_sqrt = std::sqrt(1 - std::pow(cfg_.beta2, static_cast<double>(t)));
  }
  const float ss = static_cast<float>(step_size), inv_bc2 = static_cast<float>(1 / bc2_sqrt);
  const float eps = static_cast<float>(cfg_.eps);
  const float wd = static_cast<float>(cfg_.weight_decay);
  const bool coupled = wd != 0 && !cfg_.decoupled_weight_decay;
  const float decay = cfg_.decoupled_weight_decay ? static_cast<float>(1 - lr_ * cfg_.weight_decay) : 1.f;
  const AdamCoefficients k{b1, b2, one_b1, one_b2, ss, inv_bc2, eps, wd, decay};
  float* const m = m_.data();
  float* const v = v_.data();
  float* const vmax = vmax_.data();  // empty, and unread, without amsgrad
  if (coupled) {
    if (cfg_.amsgrad) adam_coordinates<true, true>(n_, p, g, m, v, vmax, k);
    else adam_coordinates<true, false>(n_, p, g, m, v, vmax, k);
  } else {
    if (cfg_.amsgrad) adam_coordinates<false, true>(n_, p, g, m, v, vmax, k);
    else adam_coordinates<false, false>(n_, p, g, m, v, vmax, k);
  }
}

}  // namespace kerb::optim
