#include "optim/sgd.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kerb::optim {
namespace {

void require(bool ok, const char* opt, const char* field, double value, const char* range) {
  if (!ok)
    throw std::invalid_argument(std::string(opt) + "." + field + " = " + std::to_string(value) +
                                " is out of range: it must be " + range);
}

}  // namespace

void SgdConfig::validate() const {
  require(lr > 0 && std::isfinite(lr), "sgd", "lr", lr, "> 0");
  require(momentum >= 0 && momentum < 1, "sgd", "momentum", momentum, "in [0, 1)");
  require(dampening >= 0 && dampening <= 1, "sgd", "dampening", dampening, "in [0, 1]");
  require(weight_decay >= 0, "sgd", "weight_decay", weight_decay, ">= 0");
  if (nesterov && (momentum <= 0 || dampening != 0))
    throw std::invalid_argument("sgd.nesterov needs momentum > 0 and dampening = 0");
}

Sgd::Sgd(std::size_t n, SgdConfig cfg) : Optimizer(n, cfg.lr), cfg_(cfg) {
  cfg_.validate();
  if (cfg_.momentum > 0) buf_.assign(n, 0.f);
  if (!buf_.empty()) views_ = {std::span<float>(buf_)};
}

void Sgd::reset_state() {
  std::fill(buf_.begin(), buf_.end(), 0.f);
  counters_[0] = 0;
}

void Sgd::update(float* p, const float* g) {
  const float lr = static_cast<float>(lr_), wd = static_cast<float>(cfg_.weight_decay);
  const float mu = static_cast<float>(cfg_.momentum), damp = static_cast<float>(1 - cfg_.dampening);
  const bool first = counters_[0] == 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const float old = p[i];
    float gi = g[i] + wd * old;
    if (mu > 0) {
      buf_[i] = first ? gi : mu * buf_[i] + damp * gi;
      gi = cfg_.nesterov ? gi + mu * buf_[i] : buf_[i];
    }
    p[i] = old - lr * gi;
  }
  counters_[0] = 1;
}

void RmspropConfig::validate() const {
  require(lr > 0 && std::isfinite(lr), "rmsprop", "lr", lr, "> 0");
  require(alpha >= 0 && alpha < 1, "rmsprop", "alpha", alpha, "in [0, 1)");
  require(eps > 0, "rmsprop", "eps", eps, "> 0");
  require(momentum >= 0 && momentum < 1, "rmsprop", "momentum", momentum, "in [0, 1)");
  require(weight_decay >= 0, "rmsprop", "weight_decay", weight_decay, ">= 0");
}

RmspropConfig rmsprop_dqn() {
  RmspropConfig c;
  c.lr = 2.5e-4;
  c.alpha = 0.95;
  c.eps = 0.01;
  return c;
}

Rmsprop::Rmsprop(std::size_t n, RmspropConfig cfg) : Optimizer(n, cfg.lr), cfg_(cfg), square_avg_(n, 0.f) {
  cfg_.validate();
  views_ = {std::span<float>(square_avg_)};
  if (cfg_.centered) grad_avg_.assign(n, 0.f), views_.emplace_back(grad_avg_);
  if (cfg_.momentum > 0) buf_.assign(n, 0.f), views_.emplace_back(buf_);
}

void Rmsprop::reset_state() {
  for (auto* v : {&square_avg_, &grad_avg_, &buf_}) std::fill(v->begin(), v->end(), 0.f);
}

void Rmsprop::update(float* p, const float* g) {
  const float lr = static_cast<float>(lr_), a = static_cast<float>(cfg_.alpha), one_a = static_cast<float>(1 - cfg_.alpha);
  const float eps = static_cast<float>(cfg_.eps), wd = static_cast<float>(cfg_.weight_decay);
  const float mu = static_cast<float>(cfg_.momentum);
  for (std::size_t i = 0; i < n_; ++i) {
    const float old = p[i];
    const float gi = g[i] + wd * old;
    square_avg_[i] = a * square_avg_[i] + one_a * gi * gi;
    float avg;
    if (cfg_.centered) {
      grad_avg_[i] = a * grad_avg_[i] + one_a * gi;
      avg = std::sqrt(square_avg_[i] - grad_avg_[i] * grad_avg_[i]) + eps;
    } else {
      avg = std::sqrt(square_avg_[i]) + eps;
    }
    if (mu > 0) {
      buf_[i] = mu * buf_[i] + gi / avg;
      p[i] = old - lr * buf_[i];
    } else {
      p[i] = old - lr * gi / avg;
    }
  }
}

}  // namespace kerb::optim
