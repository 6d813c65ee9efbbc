#pragma once
// PPO's loss on one minibatch and its gradient, by hand:
//   L = -mean(min(r A, clip(r, 1-c, 1+c) A)) + value_coef * L_V - entropy_coef * mean(H)
//   r = exp(log p_new(u) - log p_old(u));  d(-min)/d log p = -A r where the unclipped term is the
//   smaller one, 0 where the clip is active (that is where PPO's gradient is zero).
//   L_V = 0.5 mean((V - R)^2), or with clip_value 0.5 mean(max((V - R)^2, (V_old + clip(V - V_old, -c, c) - R)^2)).
#include <vector>

#include "ppo/actor_critic.h"

namespace kerb::ppo {

struct Minibatch {
  int size = 0;
  const std::uint8_t* obs = nullptr;  // size rows of raw observations
  const float* actions = nullptr;     // size x action width (u for Gaussians, the index for categorical)
  const float* old_logp = nullptr;
  const float* advantages = nullptr;  // already normalised if wanted
  const float* returns = nullptr;
  const float* old_values = nullptr;
};

struct LossStats {
  double loss = 0, policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_frac = 0;
};

struct LossConfig {
  double clip = 0.2, value_coef = 0.5, entropy_coef = 0;
  bool clip_value = true;
};

// The loss of a minibatch from the network's outputs, as a function of them: policy rows
// (mb.size x head.dim(), row-major), values (mb.size) and the log std (the Gaussians'; null for
// categorical). Each sample weighs inv_total. With grads it writes dL/d(policy rows) to dpi and
// dL/d(values) to dv (both overwritten) and adds dL/d(log std) to dlog_std, with the entropy bonus's
// share entropy_share of the minibatch. T is float in training and double in the gradient check.
template <class T>
LossStats head_loss(const PolicyHead& head, const T* policy, const T* values, const T* log_std, const Minibatch& mb,
                    const LossConfig& cfg, double inv_total, double entropy_share, T* dpi, T* dv, double* dlog_std);

// Forward (training mode), the loss, and (when grads) the gradient accumulated into model.grads().
// With total > mb.size, mb is one part of a minibatch of `total` samples: means are taken over
// `total`, so the parts' losses, statistics and gradients sum to the whole minibatch's.
LossStats ppo_loss(ActorCritic& model, const Minibatch& mb, const LossConfig& cfg, bool grads, int total = 0);

// Samples [first, first + count) of a minibatch.
Minibatch slice(const Minibatch& mb, int first, int count, std::size_t obs_bytes, int action_width);

LossStats& operator+=(LossStats& a, const LossStats& b);

}  // namespace kerb::ppo
