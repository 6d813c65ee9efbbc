#pragma once
// The actor-critic: a trunk (Nature CNN on (stack, 84, 84) pixels scaled to [0, 1], or an MLP),
// shared by policy and value or one each, a policy head (Gaussian mean over normalised [-1, 1]
// actions, or categorical logits), a value head, and a state-independent log std. All parameters
// live in one flat buffer and all gradients in another, so one optimizer steps the whole model.
// Orthogonal init: sqrt(2) for the trunk, 0.01 for the policy head, 1 for the value head (CleanRL);
// or LeCun normal for every layer (Dohare et al.'s recipe).
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "env/core/env.h"
#include "ppo/config.h"
#include "ppo/nn/sequential.h"
#include "ppo/policy.h"

namespace kerb::ppo {

using Matf = nn::Mat<float>;

class ActorCritic {
 public:
  ActorCritic(const env::EnvSpec& spec, const PpoConfig& cfg);

  // obs: rows of raw observations (uint8 pixels or float32 vectors), batch of them.
  void load_obs(const std::uint8_t* obs, int batch);
  // Forward on the loaded batch: policy output (batch x A) and values (batch).
  void forward(bool training);
  const Matf& policy_out() const { return *pi_out_; }
  const Matf& values() const { return *v_out_; }  // batch x 1
  // The policy trunk's output (batch x features), valid until the next forward.
  const Matf& policy_features() const { return *features_; }
  // Backward from dL/d(policy output) and dL/d(value); dL/d(log_std) is added by the caller.
  void backward(const Matf& dpi, const Matf& dv);
  void zero_grad();

  std::span<float> params() { return params_; }
  std::span<float> grads() { return grads_; }
  // The Gaussians' log std (empty for a categorical head).
  std::span<float> log_std() { return {params_.data() + log_std_off_, log_std_size()}; }
  std::span<const float> log_std() const { return {params_.data() + log_std_off_, log_std_size()}; }
  std::span<float> log_std_grad() { return {grads_.data() + log_std_off_, log_std_size()}; }
  // The networks, for diagnostics; the value trunk is null when the trunk is shared.
  nn::Sequential<float>& policy_trunk() { return *trunk_pi_; }
  const nn::Sequential<float>& policy_head() const { return *head_pi_; }
  const nn::Sequential<float>* value_trunk() const { return trunk_v_.get(); }
  const nn::Sequential<float>& value_head() const { return *head_v_; }
  const Matf& inputs() const { return x_; }  // the batch load_obs() made
  const PolicyHead& head() const { return head_; }
  int action_dim() const { return head_.dim(); }  // floats per policy output row (see PolicyHead::dim)
  bool discrete() const { return head_.discrete(); }
  std::string describe() const;

  // The flat parameters with a checksum: the model section of a checkpoint, whose config already
  // fixes the architecture.
  void save(std::ostream& out) const;
  void load(std::istream& in);
  // model.bin: versioned, with each part's layer list (names and sizes), so weights of another
  // architecture are refused by name even when the parameter count agrees. load_weights also reads
  // the flat files older Kerb wrote as model.bin, which carry only the count.
  void save_weights(std::ostream& out) const;
  void load_weights(std::istream& in);

 private:
  std::vector<std::pair<std::string, const nn::Sequential<float>*>> parts() const;
  std::size_t log_std_size() const { return static_cast<std::size_t>(head_.log_std_size()); }

  PolicyHead head_;
  bool shared_;
  bool pixels_;
  std::size_t obs_size_;
  std::unique_ptr<nn::Sequential<float>> trunk_pi_, trunk_v_, head_pi_, head_v_;
  nn::AlignedVector<float> params_, grads_;
  std::size_t log_std_off_ = 0;
  Matf x_, dfeat_;
  const Matf* pi_out_ = nullptr;
  const Matf* v_out_ = nullptr;
  const Matf* features_ = nullptr;
};

}  // namespace kerb::ppo
