#include "ppo/update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <numeric>

#include <omp.h>
#include <fmt/format.h>

#include "optim/clip.h"
#include "ppo/gae.h"

namespace kerb::ppo {
namespace {

// To mean 0 and (sample) std 1, as torch's (x - x.mean()) / (x.std() + 1e-8).
void standardize(std::vector<float>& x) {
  const std::size_t n = x.size();
  if (n < 2) return;
  double mean = 0, var = 0;
  for (float a : x) mean += a;
  mean /= static_cast<double>(n);
  for (float a : x) var += (a - mean) * (a - mean);
  const double sd = std::sqrt(var / static_cast<double>(n - 1));
  for (float& a : x) a = static_cast<float>((a - mean) / (sd + 1e-8));
}

// The loss and gradient of one minibatch. With a replica the minibatch is split in two halves
// computed side by side, one by the model and one by the replica holding a copy of its parameters,
// each on one thread (data parallel: the GEMMs of a 128-sample half are too small to gain from two
// threads each). The halves' gradients are summed in a fixed order, so a run is deterministic for
// a given thread count.
LossStats minibatch_loss(ActorCritic& model, ActorCritic* replica, const Minibatch& batch, const LossConfig& lc,
                         std::size_t ob, int aw) {
  model.zero_grad();
  if (!replica || batch.size < 2) return ppo_loss(model, batch, lc, true);
  const auto p = model.params();
  std::copy(p.begin(), p.end(), replica->params().begin());
  replica->zero_grad();
  const int h = batch.size / 2;
  const Minibatch first = slice(batch, 0, h, ob, aw), second = slice(batch, h, batch.size - h, ob, aw);
  LossStats parts[2];
  std::exception_ptr error[2];
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int t = 0; t < 2; ++t) {
    try {
      parts[t] = ppo_loss(t == 0 ? model : *replica, t == 0 ? first : second, lc, true, batch.size);
    } catch (...) {
      error[t] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
  auto g = model.grads();
  const auto g2 = replica->grads();
  for (std::size_t i = 0; i < g.size(); ++i) g[i] += g2[i];
  return parts[0] += parts[1];
}

// 1 - Var(R - V) / Var(R) over the rollout: how much of the returns the value function explains.
double explained_variance(const std::vector<float>& returns, const std::vector<float>& values) {
  const std::size_t n = returns.size();
  double mean_ret = 0, mean_diff = 0, var_ret = 0, var_diff = 0;
  for (std::size_t k = 0; k < n; ++k) mean_ret += returns[k], mean_diff += returns[k] - values[k];
  mean_ret /= n, mean_diff /= n;
  for (std::size_t k = 0; k < n; ++k) {
    var_ret += (returns[k] - mean_ret) * (returns[k] - mean_ret);
    var_diff += (returns[k] - values[k] - mean_diff) * (returns[k] - values[k] - mean_diff);
  }
  return var_ret > 0 ? 1 - var_diff / var_ret : NAN;
}

}  // namespace

optim::AdamConfig adam_config(const PpoConfig& c) {
  optim::AdamConfig a = optim::adam_preset(c.optimizer);
  a.lr = c.lr;
  if (c.beta1 >= 0) a.beta1 = c.beta1;
  if (c.beta2 >= 0) a.beta2 = c.beta2;
  if (c.eps > 0) a.eps = c.eps;
  a.weight_decay = c.weight_decay;
  return a;
}

UpdateStats ppo_update(Learner learner, Rollout& ro, const PpoConfig& cfg, long update_index, const UpdateHooks& hooks) {
  ActorCritic& model = learner.model;
  const std::size_t ob = ro.obs_bytes;
  const int aw = ro.action_width;

  // Advantages and returns (GAE), then the advantages as the loss sees them.
  if (hooks.before_gae) hooks.before_gae(ro);
  std::vector<float> adv(ro.size()), ret(ro.size());
  compute_gae(GaeInput{ro.T, ro.N, ro.rewards.data(), ro.values.data(), ro.terminated.data(), ro.truncated.data(),
                       ro.final_values.data(), ro.last_values.data(), cfg.gamma, cfg.gae_lambda},
              adv.data(), ret.data());
  if (hooks.after_gae) hooks.after_gae(adv);
  if (cfg.norm_adv && cfg.norm_adv_over == "batch") standardize(adv);

  // Epochs of shuffled minibatches.
  UpdateStats st;
  const int B = ro.size(), mb = B / cfg.minibatches;
  std::vector<int> idx(B);
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<std::uint8_t> mobs(ob * mb);
  std::vector<float> mact(static_cast<std::size_t>(mb) * aw), mlogp(mb), madv(mb), mret(mb), mval(mb);
  const LossConfig lc{cfg.clip, cfg.value_coef, cfg.entropy_coef, cfg.clip_value};
  // A scheduled log std is not trained: no gradient, and its value restored after each step.
  const bool fixed_log_std = !log_std_learned(cfg);
  const std::vector<float> log_std(model.log_std().begin(), model.log_std().end());
  for (int epoch = 0; epoch < cfg.epochs; ++epoch) {
    std::shuffle(idx.begin(), idx.end(), learner.rng.engine);
    bool stop = false;
    for (int m = 0; m + mb <= B; m += mb) {
      for (int j = 0; j < mb; ++j) {
        const int k = idx[m + j];
        std::memcpy(mobs.data() + j * ob, ro.obs_row(k), ob);
        std::memcpy(mact.data() + static_cast<std::size_t>(j) * aw, ro.actions.data() + static_cast<std::size_t>(k) * aw,
                    sizeof(float) * aw);
        mlogp[j] = ro.logp[k], madv[j] = adv[k], mret[j] = ret[k], mval[j] = ro.values[k];
      }
      if (cfg.norm_adv && cfg.norm_adv_over == "minibatch") standardize(madv);
      const Minibatch batch{mb, mobs.data(), mact.data(), mlogp.data(), madv.data(), mret.data(), mval.data()};
      const LossStats ls = minibatch_loss(model, learner.replica, batch, lc, ob, aw);
      if (fixed_log_std) std::fill(model.log_std_grad().begin(), model.log_std_grad().end(), 0.f);
      const double gn = cfg.max_grad_norm > 0 ? optim::clip_grad_norm(model.grads(), cfg.max_grad_norm)
                                              : optim::global_norm(model.grads());
      if (!std::isfinite(ls.loss) || !std::isfinite(gn)) {
        st.nonfinite = true;
        st.nonfinite_what = fmt::format("loss {} (policy {}, value {}), gradient norm {} at update {}, epoch {}",
                                        ls.loss, ls.policy_loss, ls.value_loss, gn, update_index, epoch);
        return st;
      }
      const optim::StepDiagnostics d = learner.opt.step(model.params(), model.grads());
      if (fixed_log_std) std::copy(log_std.begin(), log_std.end(), model.log_std().begin());  // weight decay too
      ++st.minibatches;
      st.loss += ls;
      st.grad_norm += gn;
      st.diag.update_norm += d.update_norm;
      st.diag.max_step_over_lr = std::max(st.diag.max_step_over_lr, d.max_step_over_lr);
      st.diag.frac_step_exceeds_lr += d.frac_step_exceeds_lr;
      if (cfg.target_kl > 0 && ls.approx_kl > cfg.target_kl) {
        stop = true;
        break;
      }
    }
    st.epochs_done = epoch + 1;
    if (stop) break;
  }

  // Means over the minibatches, and how well the values fit the returns before the update.
  const double n = std::max(1, st.minibatches);
  st.loss.policy_loss /= n, st.loss.value_loss /= n, st.loss.entropy /= n, st.loss.approx_kl /= n;
  st.loss.clip_frac /= n, st.grad_norm /= n, st.diag.update_norm /= n, st.diag.frac_step_exceeds_lr /= n;
  st.explained_var = explained_variance(ret, ro.values);
  return st;
}

}  // namespace kerb::ppo
