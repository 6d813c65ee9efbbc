#pragma once
// A locomotion task as a learner sees it: the Env interface over Locomotion, float32 observations
// (Gymnasium's float64 rounded once), float actions passed on unclipped as Gymnasium's are (clip
// them in the learner, as CleanRL's ClipAction does, or the ctrl cost grows with |a| beyond the
// bounds while the motors saturate), and RecordEpisodeStatistics over the env's reward.
// Gymnasium sums the ctrl cost of a float32 action in float32; here the float action is widened to
// double first, which moves a reward by at most ~1e-7.
#include <vector>

#include "env/core/env.h"
#include "env/mujoco/locomotion.h"

namespace kerb::env {

class LocomotionEnv final : public Env {
 public:
  explicit LocomotionEnv(const LocomotionConfig& cfg);
  const EnvSpec& spec() const override { return spec_; }
  void reset(std::optional<std::uint64_t> seed, void* obs) override;
  EnvStep step(const float* action, void* obs) override;
  Locomotion& task() { return task_; }
  const LocomotionStep& last_step() const { return last_; }

 private:
  void write_obs(void* obs) const;
  Locomotion task_;
  EnvSpec spec_;
  std::vector<double> action_;
  LocomotionStep last_;
  double episode_return_ = 0;
  int episode_length_ = 0;
};

}  // namespace kerb::env
