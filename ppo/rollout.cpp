#include "ppo/rollout.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "ppo/evaluate.h"
#include "ppo/nn/threads.h"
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

namespace {

// The envs of half h of n: [0, n/2) and [n/2, n).
struct EnvRange {
  int first, count;
};
EnvRange half_of(int n, int h) { return h == 0 ? EnvRange{0, n / 2} : EnvRange{n / 2, n - n / 2}; }

// A lane computes its half's layers on its own thread, and the blocking of a GEMM (so its
// rounding) depends on the threads it is given; the halves on one thread compute the same way.
class OneComputeThread {
 public:
  explicit OneComputeThread(int restore) : restore_(restore) { nn::set_compute_threads(1); }
  ~OneComputeThread() { nn::set_compute_threads(restore_); }
  OneComputeThread(const OneComputeThread&) = delete;
  OneComputeThread& operator=(const OneComputeThread&) = delete;

 private:
  int restore_;
};

}  // namespace

bool RolloutCollector::lanes_possible(const ActorCritic& model) const {
  return envs_->threads() >= 2 && N_ >= 2 && !norm_ && model.head().noise_width() > 0;
}

void RolloutCollector::act(const ActorCritic& net, int first, int m, std::size_t row0, SamplingRng* rng, Rollout& out) {
  const PolicyHead& head = net.head();
  const int aw = head.action_width(), nw = head.noise_width();
  if (out.features.rows() > 0) out.features.middleRows(static_cast<Eigen::Index>(row0), m) = net.policy_features();
  for (int j = 0; j < m; ++j) {
    const std::size_t k = row0 + j;
    const float* row = net.policy_out().row(j).data();
    float* u = out.actions.data() + k * aw;
    if (rng) head.sample(row, net.log_std().data(), *rng, u);
    else head.sample_from_noise(row, net.log_std().data(), noise_.data() + k * nw, u);
    head.env_action(u, env_actions_.data() + static_cast<std::size_t>(first + j) * aw);
    out.logp[k] = static_cast<float>(head.log_prob(row, net.log_std().data(), u));
    out.values[k] = net.values()(j, 0);
  }
}

void RolloutCollector::collect(ActorCritic& model, SamplingRng& rng, Rollout& out, long& global_step,
                               std::vector<FinishedEpisode>& ended, Batches batches, ActorCritic* replica) {
  if (batches == Batches::kLanes) {
    if (!replica || !lanes_possible(model)) throw std::logic_error("collect: lanes need a replica and lanes_possible()");
    collect_lanes(model, *replica, rng, out);
    record_lanes(model, out, global_step, ended);
    return;
  }
  const int halves = batches == Batches::kHalves && N_ >= 2 ? 2 : 1;
  for (int t = 0; t < out.T; ++t) {
    const std::size_t k0 = static_cast<std::size_t>(t) * N_;
    std::uint8_t* obs_t = out.obs.data() + k0 * ob_;
    std::memcpy(obs_t, current_obs(), ob_ * N_);
    // The sampling policy on this step's observations: u, log p(u) and V for each env.
    for (int h = 0; h < halves; ++h) {
      const auto [first, m] = halves == 1 ? EnvRange{0, N_} : half_of(N_, h);
      model.load_obs(obs_t + first * ob_, m);
      if (halves == 1) {
        model.forward(false);
      } else {
        const OneComputeThread one(cfg_.threads);
        model.forward(false);
      }
      act(model, first, m, k0 + first, &rng, out);
    }
    envs_->step(env_actions_.data());
    observe(true, true);
    record_step(t, envs_->results().data(), out, global_step, ended);
    for (std::size_t j = 0; j < truncated_envs_.size(); ++j)
      std::memcpy(final_rows_.data() + j * ob_, final_obs(truncated_envs_[j]), ob_);
    bootstrap_truncated(model, out, k0);
  }
  values_of(current_obs(), N_, model, out.last_values.data());
}

// V(final observation) of this step's time-limited envs, whose rows are in final_rows_, as one batch.
void RolloutCollector::bootstrap_truncated(ActorCritic& model, Rollout& out, std::size_t k0) {
  if (truncated_envs_.empty()) return;
  const int n = static_cast<int>(truncated_envs_.size());
  values_of(final_rows_.data(), n, model, final_values_.data());
  for (int j = 0; j < n; ++j) out.final_values[k0 + truncated_envs_[j]] = final_values_[j];
}

void RolloutCollector::record_step(int t, const env::EnvStep* results, Rollout& out, long& global_step,
                                   std::vector<FinishedEpisode>& ended) {
  const std::size_t k0 = static_cast<std::size_t>(t) * N_;
  global_step += N_;
  truncated_envs_.clear();
  for (int i = 0; i < N_; ++i) {
    const env::EnvStep& r = results[i];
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
}

// Lane l owns envs [l N/2, (l+1) N/2) for N even, the second lane one more for N odd, so its rows
// of each step are contiguous in the rollout; lane 0 runs the model, lane 1 the replica holding a
// copy of its parameters. The draws are taken for the whole rollout first, in the order the single
// lane takes them (step by step, env by env).
void RolloutCollector::collect_lanes(ActorCritic& model, ActorCritic& replica, SamplingRng& rng, Rollout& out) {
  const PolicyHead& head = model.head();
  const int aw = head.action_width(), nw = head.noise_width();
  const std::size_t rows = static_cast<std::size_t>(out.T) * N_;
  noise_.resize(rows * nw);
  steps_.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) head.draw_noise(rng, noise_.data() + k * nw);
  const auto p = model.params();
  std::copy(p.begin(), p.end(), replica.params().begin());
  std::exception_ptr error[2];
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int l = 0; l < 2; ++l) {
    try {
      ActorCritic& net = l == 0 ? model : replica;
      LaneFinals& finals = lane_finals_[l];
      finals.rows.clear(), finals.step.clear(), finals.env.clear();
      const auto [first, m] = half_of(N_, l);
      for (int t = 0; t < out.T; ++t) {
        const std::size_t k0 = static_cast<std::size_t>(t) * N_ + first;
        std::uint8_t* obs_t = out.obs.data() + k0 * ob_;
        std::memcpy(obs_t, current_obs() + first * ob_, ob_ * m);
        net.load_obs(obs_t, m);
        net.forward(false);
        act(net, first, m, k0, nullptr, out);
        for (int j = 0; j < m; ++j) {
          const int i = first + j;
          envs_->step_env(i, env_actions_.data() + static_cast<std::size_t>(i) * aw);
          const env::EnvStep& r = envs_->results()[i];
          steps_[k0 + j] = r;
          if (r.truncated && !r.terminated) {
            finals.rows.insert(finals.rows.end(), envs_->final_obs(i), envs_->final_obs(i) + ob_);
            finals.step.push_back(t), finals.env.push_back(i);
          }
        }
      }
    } catch (...) {
      error[l] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
}

// The lanes' steps recorded in the one-thread order: reward scaling runs through the envs in turn,
// and the time-limit values are computed for a step's envs together, as one batch.
void RolloutCollector::record_lanes(ActorCritic& model, Rollout& out, long& global_step, std::vector<FinishedEpisode>& ended) {
  std::size_t next[2] = {0, 0};
  for (int t = 0; t < out.T; ++t) {
    const std::size_t k0 = static_cast<std::size_t>(t) * N_;
    record_step(t, steps_.data() + k0, out, global_step, ended);
    for (std::size_t j = 0; j < truncated_envs_.size(); ++j) {
      const int i = truncated_envs_[j], l = i < half_of(N_, 1).first ? 0 : 1;
      const LaneFinals& lane = lane_finals_[l];
      const std::size_t r = next[l]++;
      if (r >= lane.env.size() || lane.env[r] != i || lane.step[r] != t)
        throw std::logic_error("lanes: a time-limited step's final observation is missing");
      std::memcpy(final_rows_.data() + j * ob_, lane.rows.data() + r * ob_, ob_);
    }
    bootstrap_truncated(model, out, k0);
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
