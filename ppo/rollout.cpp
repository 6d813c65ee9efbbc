#include "ppo/rollout.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "ppo/evaluate.h"
#include "util/binary_io.h"

namespace kerb::ppo {

Rollout::Rollout(int steps, int envs, std::size_t ob, int aw)
    : T(steps), N(envs), obs_bytes(ob), action_width(aw) {
  const auto n = static_cast<std::size_t>(T) * N;
  obs.assign(ob * n, 0);
  actions.assign(n * aw, 0.f);
  for (auto* v : {&logp, &values, &rewards, &final_values}) v->assign(n, 0.f);
  terminated.assign(n, 0);
  truncated.assign(n, 0);
  last_values.assign(N, 0.f);
}

void RolloutCollector::RunningStd::update(double x) {
  const double delta = x - mean, tot = count + 1;
  mean += delta / tot;
  var = (var * count + delta * delta * count / tot) / tot;
  count = tot;
}

RolloutCollector::RolloutCollector(const PpoConfig& cfg) : cfg_(cfg) {
  const PpoConfig c = cfg;
  envs_ = std::make_unique<env::VectorEnv>(cfg.num_envs, [c](int) { return make_env(c, false); }, cfg.threads);
  N_ = cfg.num_envs;
  ob_ = spec().obs_bytes();
  env_actions_.assign(static_cast<std::size_t>(N_) * std::max(1, spec().action_dim), 0.f);
  disc_ret_.assign(N_, 0.0);
  if (cfg.norm_obs) {
    if (spec().obs_type != env::ObsType::kF32) throw std::invalid_argument("config key 'norm_obs' needs float observations");
    norm_ = std::make_unique<ObsNormalizer>(spec().obs_size(), cfg.obs_clip);
    norm_obs_.assign(ob_ * N_, 0);
    norm_final_.assign(ob_ * N_, 0);
  }
  final_rows_.assign(ob_ * N_, 0);
  final_values_.assign(N_, 0.f);
}

void RolloutCollector::reset(std::uint64_t seed) {
  envs_->reset(seed);
  observe(false, true);
}

// After a reset (after_step false) or a step: counts each new observation into the normaliser and
// refreshes the normalised copies. count false only refreshes them (after a resume).
void RolloutCollector::observe(bool after_step, bool count) {
  if (!norm_) return;
  const std::size_t d = spec().obs_size();
  for (int i = 0; i < N_; ++i) {
    const auto* o = reinterpret_cast<const float*>(envs_->obs() + ob_ * i);
    const bool ended = after_step && (envs_->results()[i].terminated || envs_->results()[i].truncated);
    if (ended) {
      const auto* f = reinterpret_cast<const float*>(envs_->final_obs(i));
      if (count) norm_->update(f);
      norm_->normalize(f, reinterpret_cast<float*>(norm_final_.data()) + d * i);
    }
    if (count) norm_->update(o);
    norm_->normalize(o, reinterpret_cast<float*>(norm_obs_.data()) + d * i);
  }
}

void RolloutCollector::values_of(const std::uint8_t* rows, int n, ActorCritic& model, float* out) {
  model.load_obs(rows, n);
  model.forward(false);
  for (int j = 0; j < n; ++j) out[j] = model.values()(j, 0);
}

void RolloutCollector::collect(ActorCritic& model, SamplingRng& rng, Rollout& out, long& global_step,
                               std::vector<FinishedEpisode>& ended) {
  const PolicyHead& head = model.head();
  const int aw = head.action_width();
  for (int t = 0; t < out.T; ++t) {
    const std::size_t k0 = static_cast<std::size_t>(t) * N_;
    std::uint8_t* obs_t = out.obs.data() + k0 * ob_;
    std::memcpy(obs_t, current_obs(), ob_ * N_);
    // The sampling policy on this step's observations: u, log p(u) and V for each env.
    model.load_obs(obs_t, N_);
    model.forward(false);
    if (out.features.rows() > 0) out.features.middleRows(static_cast<Eigen::Index>(k0), N_) = model.policy_features();
    for (int i = 0; i < N_; ++i) {
      const float* row = model.policy_out().row(i).data();
      float* u = out.actions.data() + (k0 + i) * aw;
      head.sample(row, model.log_std().data(), rng, u);
      head.env_action(u, env_actions_.data() + static_cast<std::size_t>(i) * aw);
      out.logp[k0 + i] = static_cast<float>(head.log_prob(row, model.log_std().data(), u));
      out.values[k0 + i] = model.values()(i, 0);
    }
    envs_->step(env_actions_.data());
    observe(true, true);
    global_step += N_;
    truncated_envs_.clear();
    for (int i = 0; i < N_; ++i) {
      const env::EnvStep& r = envs_->results()[i];
      double rew = r.reward;
      if (cfg_.scale_rewards) {
        disc_ret_[i] = disc_ret_[i] * cfg_.gamma + r.reward;
        ret_std_.update(disc_ret_[i]);
        rew = r.reward / std::sqrt(ret_std_.var + 1e-8);
      }
      if (cfg_.reward_clip > 0) rew = std::clamp(rew, -cfg_.reward_clip, cfg_.reward_clip);
      out.rewards[k0 + i] = static_cast<float>(rew);
      out.terminated[k0 + i] = r.terminated;
      out.truncated[k0 + i] = r.truncated && !r.terminated;
      if (r.terminated || r.truncated) disc_ret_[i] = 0;
      if (r.truncated && !r.terminated) truncated_envs_.push_back(i);
      if (r.episode_done)
        ended.push_back({global_step, i, r.episode_return, r.episode_length, r.lap_finished.value_or(false)});
    }
    if (!truncated_envs_.empty()) {  // V(final observation) for the time-limit bootstrap
      const int n = static_cast<int>(truncated_envs_.size());
      for (int j = 0; j < n; ++j) std::memcpy(final_rows_.data() + j * ob_, final_obs(truncated_envs_[j]), ob_);
      values_of(final_rows_.data(), n, model, final_values_.data());
      for (int j = 0; j < n; ++j) out.final_values[k0 + truncated_envs_[j]] = final_values_[j];
    }
  }
  values_of(current_obs(), N_, model, out.last_values.data());
}

void RolloutCollector::save_reward_scaling(std::ostream& out) const {
  util::BinaryWriter w(out);
  w.pod(ret_std_.mean), w.pod(ret_std_.var), w.pod(ret_std_.count);
  w.bytes(disc_ret_.data(), disc_ret_.size() * sizeof(double));
}

void RolloutCollector::load_reward_scaling(std::istream& in) {
  util::BinaryReader r(in, "reward scaling");
  r.get(ret_std_.mean, "running variance"), r.get(ret_std_.var, "running variance"), r.get(ret_std_.count, "running variance");
  r.bytes(disc_ret_.data(), disc_ret_.size() * sizeof(double), "discounted returns");
}

void RolloutCollector::save_normaliser(std::ostream& out) const {
  if (norm_) norm_->save(out);
}
void RolloutCollector::load_normaliser(std::istream& in) {
  if (norm_) norm_->load(in);
}
void RolloutCollector::save_envs(std::ostream& out) const { envs_->save_state(out); }
void RolloutCollector::load_envs(std::istream& in) {
  envs_->load_state(in);
  observe(false, false);
}

}  // namespace kerb::ppo
