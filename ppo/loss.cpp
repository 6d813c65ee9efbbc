#include "ppo/loss.h"

#include <algorithm>
#include <cmath>

#include "ppo/distributions.h"

namespace kerb::ppo {

double policy_log_prob(const ActorCritic& model, const float* row, const float* action) {
  if (model.discrete()) return categorical_log_prob(row, model.action_dim(), static_cast<int>(action[0]));
  auto& m = const_cast<ActorCritic&>(model);
  return gaussian_log_prob(action, row, m.log_std().data(), model.action_dim());
}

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

LossStats ppo_loss(ActorCritic& model, const Minibatch& mb, const LossConfig& cfg, bool grads, int total) {
  const int B = mb.size, A = model.action_dim();
  model.load_obs(mb.obs, B);
  model.forward(true);
  const Matf& pi = model.policy_out();
  const Matf& v = model.values();
  Matf dpi = Matf::Zero(B, A), dv = Matf::Zero(B, 1);
  std::vector<double> dlog_std(model.discrete() ? 0 : A, 0.0);
  const float* log_std = model.discrete() ? nullptr : model.log_std().data();
  const int aw = model.discrete() ? 1 : A;
  LossStats s;
  const double inv_b = 1.0 / std::max(B, total);
  for (int b = 0; b < B; ++b) {
    const float* row = pi.row(b).data();
    const float* act = mb.actions + static_cast<std::size_t>(b) * aw;
    const double logp = policy_log_prob(model, row, act);
    const double logratio = logp - mb.old_logp[b];
    const double ratio = std::exp(logratio);
    const double adv = mb.advantages[b];
    const double s1 = ratio * adv;
    const double s2 = std::clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * adv;
    s.policy_loss += -std::min(s1, s2) * inv_b;
    s.approx_kl += ((ratio - 1) - logratio) * inv_b;
    s.clip_frac += (std::abs(ratio - 1) > cfg.clip ? 1.0 : 0.0) * inv_b;
    const double dlogp = (s1 <= s2 ? -adv * ratio : 0.0) * inv_b;  // d policy_loss / d log p_b
    double h;
    if (model.discrete()) {
      h = categorical_entropy(row, A);
      if (grads) categorical_grads(row, A, static_cast<int>(act[0]), dlogp, -cfg.entropy_coef * inv_b, dpi.row(b).data());
    } else {
      h = gaussian_entropy(log_std, A);
      if (grads) gaussian_log_prob_grad(act, row, log_std, A, dlogp, dpi.row(b).data(), dlog_std.data());
    }
    s.entropy += h * inv_b;

    const double vb = v(b, 0), ret = mb.returns[b];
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
    dv(b, 0) = static_cast<float>(cfg.value_coef * dvb * inv_b);
  }
  s.loss = s.policy_loss + cfg.value_coef * s.value_loss - cfg.entropy_coef * s.entropy;
  if (grads) {
    model.backward(dpi, dv);
    if (!model.discrete()) {
      auto g = model.log_std_grad();
      // Entropy of a diagonal Gaussian: dH/d log s_j = 1 for every sample.
      // (Written so a whole minibatch gets exactly the bonus it always got.)
      const double share = total > B ? B * inv_b : 1.0;
      for (int j = 0; j < A; ++j) g[j] += static_cast<float>(dlog_std[j] - cfg.entropy_coef * share);
    }
  }
  return s;
}

}  // namespace kerb::ppo
