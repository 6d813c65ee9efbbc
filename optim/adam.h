#pragma once
// The Adam family with every knob (torch.optim.Adam / AdamW semantics, float32 state):
// lr, beta1, beta2, eps, bias correction on/off, weight decay coupled (L2 added to the gradient)
// or decoupled (AdamW), AMSGrad, and resets of the state — on demand, every N updates, or only the
// bias-correction timestep (Adam-Rel, Ellis et al. 2024: keep the moments, restart t).
#include <string>
#include <vector>

#include "optim/optimizer.h"

namespace kerb::optim {

enum class AdamReset { kFull, kTimestep };

struct AdamConfig {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  bool bias_correction = true;
  double weight_decay = 0;
  bool decoupled_weight_decay = false;  // true: AdamW
  bool amsgrad = false;
  long reset_every = 0;  // reset the state every N updates; 0 = never
  AdamReset reset_kind = AdamReset::kFull;

  // Throws std::invalid_argument naming the field, its value, the allowed range.
  void validate() const;
};

// "adam" (0.9, 0.999, eps 1e-8), "adam_ppo" (eps 1e-5, as PPO implementations use),
// "nonstationary_adam" (beta1 = beta2 = 0.99, Dohare, Lan & Mahmood 2023). Unknown names throw.
AdamConfig adam_preset(const std::string& name);
std::vector<std::string> adam_preset_names();

class Adam final : public Optimizer {
 public:
  Adam(std::size_t n, AdamConfig cfg);
  void reset_state() override;    // moments, AMSGrad max and timestep
  void reset_timestep();          // Adam-Rel: the bias-correction clock only
  std::string name() const override { return "adam"; }
  const AdamConfig& config() const { return cfg_; }
  long bias_timestep() const { return static_cast<long>(counters_[0]); }
  std::span<const float> first_moment() const { return m_; }
  std::span<const float> second_moment() const { return v_; }

 protected:
  void update(float* params, const float* grads) override;
  std::span<const std::span<float>> state_buffers() override { return views_; }
  std::span<std::int64_t> state_counters() override { return counters_; }

 private:
  AdamConfig cfg_;
  std::vector<float> m_, v_, vmax_;
  std::vector<std::span<float>> views_;
  std::vector<std::int64_t> counters_{0, 0};  // bias-correction timestep, updates since the last reset
};

}  // namespace kerb::optim
