#include "ppo/loss.h"

#include <algorithm>
#include <cmath>

namespace kerb::ppo {

Minibatch slice(const Minibatch& mb, int first, int count, std::size_t obs_bytes, int action_width) {
  Minibatch s = mb;
  s.size = count;
  s.obs = mb.obs + static_cast<std::size_t>(first) * obs_bytes;
  s.actions = mb.actions + static_cast<std::size_t>(first) * action_width;
  s.old_logp += first, s.advantages += first, s.returns += first, s.old_values += first;
  return s;
}

LossStats& operator+=(LossStats& a, const LossStats& b) {
  a.loss += b.loss, a.policy_loss += b.policy_loss, a.value_loss += b.value_loss, a.entropy += b.entropy;
  a.approx_kl += b.approx_kl, a.clip_frac += b.clip_frac;
  return a;
}

template <class T>
LossStats head_loss(const PolicyHead& head, const T* policy, const T* values, const T* log_std, const Minibatch& mb,
                    const LossConfig& cfg, double inv_b, double entropy_share, T* dpi, T* dv, double* dlog_std) {
  const int A = head.dim(), aw = head.action_width();
  const bool grads = dpi != nullptr;
  if (grads) std::fill(dpi, dpi + static_cast<std::size_t>(mb.size) * A, T(0));
  LossStats s;
  for (int b = 0; b < mb.size; ++b) {
    const T* row = policy + static_cast<std::size_t>(b) * A;
    const float* act = mb.actions + static_cast<std::size_t>(b) * aw;
    // The clipped surrogate: d(-min)/d log p = -A r where the unclipped term is the smaller.
    const double logp = head.log_prob(row, log_std, act);
    const double logratio = logp - mb.old_logp[b];
    const double ratio = std::exp(logratio);
    const double adv = mb.advantages[b];
    const double s1 = ratio * adv;
    const double s2 = std::clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * adv;
    s.policy_loss += -std::min(s1, s2) * inv_b;
    s.approx_kl += ((ratio - 1) - logratio) * inv_b;
    s.clip_frac += (std::abs(ratio - 1) > cfg.clip ? 1.0 : 0.0) * inv_b;
    const double dlogp = (s1 <= s2 ? -adv * ratio : 0.0) * inv_b;
    s.entropy += head.entropy(row, log_std) * inv_b;
    if (grads) head.grads(row, log_std, act, dlogp, -cfg.entropy_coef * inv_b, dpi + static_cast<std::size_t>(b) * A, dlog_std);

    // The value loss, optionally clipped around the rollout's value.
    const double vb = values[b], ret = mb.returns[b];
    const double unclipped = (vb - ret) * (vb - ret);
    double dvb;
    if (cfg.clip_value) {
      const double delta = vb - mb.old_values[b];
      const double vclip = mb.old_values[b] + std::clamp(delta, -cfg.clip, cfg.clip);
      const double clipped = (vclip - ret) * (vclip - ret);
      if (unclipped >= clipped) {
        s.value_loss += 0.5 * unclipped * inv_b;
        dvb = (vb - ret);
      } else {
        s.value_loss += 0.5 * clipped * inv_b;
        dvb = std::abs(delta) < cfg.clip ? (vclip - ret) : 0.0;
      }
    } else {
      s.value_loss += 0.5 * unclipped * inv_b;
      dvb = vb - ret;
    }
    if (grads) dv[b] = static_cast<T>(cfg.value_coef * dvb * inv_b);
  }
  s.loss = s.policy_loss + cfg.value_coef * s.value_loss - cfg.entropy_coef * s.entropy;
  // A diagonal Gaussian's dH/d log s_j = 1 for every sample: the minibatch's bonus at once.
  if (grads && head.gaussian())
    for (int j = 0; j < head.log_std_size(); ++j) dlog_std[j] -= cfg.entropy_coef * entropy_share;
  return s;
}

template LossStats head_loss<float>(const PolicyHead&, const float*, const float*, const float*, const Minibatch&,
                                    const LossConfig&, double, double, float*, float*, double*);
template LossStats head_loss<double>(const PolicyHead&, const double*, const double*, const double*, const Minibatch&,
                                     const LossConfig&, double, double, double*, double*, double*);

LossStats ppo_loss(ActorCritic& model, const Minibatch& mb, const LossConfig& cfg, bool grads, int total) {
  const int B = mb.size, A = model.action_dim();
  model.load_obs(mb.obs, B);
  model.forward(true);
  Matf dpi(B, A), dv(B, 1);
  std::vector<double> dlog_std(model.log_std().size(), 0.0);
  const double inv_b = 1.0 / std::max(B, total);
  const double share = total > B ? B * inv_b : 1.0;
  const LossStats s = head_loss<float>(model.head(), model.policy_out().data(), model.values().data(),
                                       model.log_std().data(), mb, cfg, inv_b, share, grads ? dpi.data() : nullptr,
                                       grads ? dv.data() : nullptr, dlog_std.data());
  if (grads) {
    model.backward(dpi, dv);
    auto g = model.log_std_grad();
    for (std::size_t j = 0; j < g.size(); ++j) g[j] += static_cast<float>(dlog_std[j]);
  }
  return s;
}

}  // namespace kerb::ppo
