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

// Forward (training mode), the loss, and (when grads) the gradient accumulated into model.grads().
// With total > mb.size, mb is one part of a minibatch of `total` samples: means are taken over
// `total`, so the parts' losses, statistics and gradients sum to the whole minibatch's.
LossStats ppo_loss(ActorCritic& model, const Minibatch& mb, const LossConfig& cfg, bool grads, int total = 0);

// Samples [first, first + count) of a minibatch.
Minibatch slice(const Minibatch& mb, int first, int count, std::size_t obs_bytes, int action_width);

LossStats& operator+=(LossStats& a, const LossStats& b);

// log p(u) of the current policy output row b (Gaussian without the tanh correction, or categorical).
double policy_log_prob(const ActorCritic& model, const float* policy_row, const float* action);

}  // namespace kerb::ppo
