#pragma once
// SGD with momentum, dampening, Nesterov and coupled weight decay (torch.optim.SGD semantics).
#include <vector>

#include "optim/optimizer.h"

namespace kerb::optim {

struct SgdConfig {
  double lr = 1e-2;
  double momentum = 0;
  double dampening = 0;
  bool nesterov = false;
  double weight_decay = 0;
  void validate() const;  // throws std::invalid_argument naming the field
};

class Sgd final : public Optimizer {
 public:
  Sgd(std::size_t n, SgdConfig cfg);
  void reset_state() override;
  std::string name() const override { return "sgd"; }

 protected:
  void update(float* params, const float* grads) override;
  std::span<const std::span<float>> state_buffers() override { return views_; }
  std::span<std::int64_t> state_counters() override { return counters_; }

 private:
  SgdConfig cfg_;
  std::vector<float> buf_;
  std::vector<std::span<float>> views_;
  std::vector<std::int64_t> counters_{0};  // 1 once the momentum buffer holds a gradient
};

// RMSprop (torch.optim.RMSprop semantics): alpha, eps, momentum, centered, coupled weight decay.
// The DQN of the project report used it; `rmsprop_dqn` is Mnih et al. 2015's (lr 2.5e-4, alpha 0.95,
// eps 0.01).
struct RmspropConfig {
  double lr = 1e-2;
  double alpha = 0.99;
  double eps = 1e-8;
  double momentum = 0;
  bool centered = false;
  double weight_decay = 0;
  void validate() const;
};
RmspropConfig rmsprop_dqn();

class Rmsprop final : public Optimizer {
 public:
  Rmsprop(std::size_t n, RmspropConfig cfg);
  void reset_state() override;
  std::string name() const override { return "rmsprop"; }

 protected:
  void update(float* params, const float* grads) override;
  std::span<const std::span<float>> state_buffers() override { return views_; }

 private:
  RmspropConfig cfg_;
  std::vector<float> square_avg_, grad_avg_, buf_;
  std::vector<std::span<float>> views_;
};

}  // namespace kerb::optim
