#include "env/mujoco/locomotion_env.h"

namespace kerb::env {

LocomotionEnv::LocomotionEnv(const LocomotionConfig& cfg) : task_(cfg) {
  spec_.name = locomotion_task_name(cfg.task);
  spec_.obs_shape = {task_.obs_size()};
  spec_.obs_type = ObsType::kF32;
  spec_.action_dim = task_.action_size();
  for (int i = 0; i < spec_.action_dim; ++i) {
    spec_.action_low.push_back(static_cast<float>(task_.action_low(i)));
    spec_.action_high.push_back(static_cast<float>(task_.action_high(i)));
  }
  spec_.max_episode_steps = cfg.max_episode_steps;
  action_.resize(spec_.action_dim);
}

void LocomotionEnv::write_obs(void* obs) const {
  float* o = static_cast<float*>(obs);
  for (double v : task_.observation()) *o++ = static_cast<float>(v);
}

void LocomotionEnv::reset(std::optional<std::uint64_t> seed, void* obs) {
  task_.reset(seed);
  episode_return_ = 0;
  episode_length_ = 0;
  write_obs(obs);
}

EnvStep LocomotionEnv::step(const float* action, void* obs) {
  for (int i = 0; i < spec_.action_dim; ++i) action_[i] = action[i];
  last_ = task_.step(action_.data());
  write_obs(obs);
  EnvStep r;
  r.reward = r.true_reward = last_.reward;
  r.terminated = last_.terminated;
  r.truncated = last_.truncated;
  episode_return_ += last_.reward;
  ++episode_length_;
  if (r.terminated || r.truncated) {
    r.episode_done = true;
    r.episode_return = episode_return_;
    r.episode_length = episode_length_;
  }
  return r;
}

}  // namespace kerb::env
