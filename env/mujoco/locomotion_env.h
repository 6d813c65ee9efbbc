#pragma once
// A locomotion task as a learner sees it: the Env interface over Locomotion, float32 observations
// (Gymnasium's float64 rounded once), float actions passed on unclipped as Gymnasium's are (clip
// them in the learner, as CleanRL's ClipAction does, or the ctrl cost grows with |a| beyond the
// bounds while the motors saturate), and RecordEpisodeStatistics over the env's reward.
// Gymnasium sums the ctrl cost of a float32 action in float32; here the float action is widened to
// double first, which moves a reward by at most ~1e-7.
#include <cstdint>
#include <vector>

#include "env/core/env.h"
#include "env/mujoco/locomotion.h"

namespace kerb::env {

// A floor whose friction changes over the env's life (Dohare et al.'s SlipperyAnt): regime k covers
// this env's steps [k * every, (k + 1) * every) and begins at the first reset inside it, with
// friction values[k] (the last value repeats). every = 0: no schedule.
struct FrictionSchedule {
  long every = 0;
  std::vector<double> values;
};
// count frictions drawn log-uniformly from [low, high]: exp(u_k) with u_k the k-th draw of numpy's
// default_rng(seed).uniform(ln low, ln high).
std::vector<double> log_uniform_frictions(std::uint64_t seed, int count, double low, double high);

class LocomotionEnv final : public Env {
 public:
  explicit LocomotionEnv(const LocomotionConfig& cfg, FrictionSchedule schedule = {});
  const EnvSpec& spec() const override { return spec_; }
  Locomotion& task() { return task_; }
  const LocomotionStep& last_step() const { return last_; }
  double floor_friction() const { return task_.floor_friction_scale(); }  // the current episode's
  void save_state(std::ostream& out) const override;  // the schedule's step count
  void load_state(std::istream& in) override;

 private:
  void reset_episode(std::optional<std::uint64_t> seed, void* obs) override;
  EnvStep step_episode(const float* action, void* obs) override;
  void write_obs(void* obs) const;
  Locomotion task_;
  EnvSpec spec_;
  std::vector<double> action_;
  LocomotionStep last_;
  FrictionSchedule schedule_;
  long steps_ = 0, steps_at_reset_ = 0;  // this env's steps in all
};

}  // namespace kerb::env
