#include "env/core/env.h"

namespace kerb::env {

void Env::reset(std::optional<std::uint64_t> seed, void* obs) {
  reset_episode(seed, obs);
  episode_length_ = 0;
  episode_return_ = reset_true_reward();
}

EnvStep Env::step(const float* action, void* obs) {
  EnvStep r = step_episode(action, obs);
  ++episode_length_;
  episode_return_ += r.true_reward;
  if (time_limit_ > 0 && episode_length_ >= time_limit_) r.truncated = true;
  if (r.terminated || r.truncated) {
    r.episode_done = true;
    r.episode_return = episode_return_;
    r.episode_length = episode_length_;
  }
  return r;
}

}  // namespace kerb::env
