#include "env/mujoco/locomotion_env.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "env/core/numpy_rng.h"

namespace kerb::env {

std::vector<double> log_uniform_frictions(std::uint64_t seed, int count, double low, double high) {
  if (!(low > 0 && high >= low)) throw std::invalid_argument("log_uniform_frictions: need 0 < low <= high");
  NumpyRng rng(seed);
  std::vector<double> out(static_cast<std::size_t>(std::max(count, 0)));
  for (double& f : out) f = std::exp(rng.uniform(std::log(low), std::log(high)));
  return out;
}

LocomotionEnv::LocomotionEnv(const LocomotionConfig& cfg, FrictionSchedule schedule)
    : task_(cfg), schedule_(std::move(schedule)) {
  if (schedule_.every < 0 || (schedule_.every > 0 && schedule_.values.empty()))
    throw std::invalid_argument("FrictionSchedule: 'every' must be >= 0, with at least one value when > 0");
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

void LocomotionEnv::reset_episode(std::optional<std::uint64_t> seed, void* obs) {
  if (schedule_.every > 0) {
    const auto k = std::min(static_cast<std::size_t>(steps_ / schedule_.every), schedule_.values.size() - 1);
    task_.set_floor_friction_scale(schedule_.values[k]);
  }
  steps_at_reset_ = steps_;
  task_.reset(seed);
  write_obs(obs);
}

EnvStep LocomotionEnv::step_episode(const float* action, void* obs) {
  for (int i = 0; i < spec_.action_dim; ++i) action_[i] = action[i];
  last_ = task_.step(action_.data());
  ++steps_;
  write_obs(obs);
  EnvStep r;
  r.reward = r.true_reward = last_.reward;
  r.terminated = last_.terminated;
  r.truncated = last_.truncated;
  return r;
}

void LocomotionEnv::save_state(std::ostream& out) const {
  if (schedule_.every == 0) return;
  out.write(reinterpret_cast<const char*>(&steps_at_reset_), sizeof steps_at_reset_);
}

void LocomotionEnv::load_state(std::istream& in) {
  if (schedule_.every == 0) return;
  long s = 0;
  if (!in.read(reinterpret_cast<char*>(&s), sizeof s) || s < 0)
    throw std::runtime_error("locomotion env state (the friction schedule's step count) is truncated");
  steps_ = s;
}

}  // namespace kerb::env
