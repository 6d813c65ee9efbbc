#pragma once
// Gymnasium's MuJoCo locomotion tasks, v4: Hopper, Walker2d, HalfCheetah and Ant on MuJoCo 2.2.2,
// step for step as Gymnasium computes them (shared/spec/mujoco-tasks.md):
// - step: record x (qpos[0], or Ant's torso xpos, which lags qpos by a substep), ctrl = action
//   unclipped (MuJoCo clamps it to the ctrlrange), mj_step x frame_skip, mj_rnePostConstraint once,
//   then obs, reward, termination. The ctrl cost is taken on the unclipped action, in numpy's
//   summation order.
// - reward terms as v4: forward = weight * x velocity; survive = healthy_reward on every step while
//   terminate_when_unhealthy (the v4 quirk: the terminating step is paid too), else only while
//   healthy; ctrl = -ctrl_cost_weight * sum(a^2); Ant with contact forces also pays
//   contact_cost_weight * sum(clip(cfrc_ext)^2). Gymnasium v4 then reports -contact cost as its
//   info's reward_ctrl; here reward_ctrl is always the ctrl term and contact_cost the contact cost.
// - reset: mj_resetData, then qpos0 + U(-s, s) and zero velocity + U(-s, s) (Hopper, Walker2d) or
//   + s * N(0, 1) (HalfCheetah, Ant), drawn from numpy's default_rng(seed), then mj_forward.
// - truncation at max_episode_steps (Gymnasium's TimeLimit: 1000).
// Observations are float64, as Gymnasium returns them. The env knows nothing of learning.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "env/core/numpy_rng.h"
#include "env/mujoco/model.h"

namespace kerb::env {

enum class LocomotionTask { kHopper, kWalker2d, kHalfCheetah, kAnt };

// "hopper", "walker2d", "halfcheetah", "ant". parse_locomotion_task also takes Gymnasium's ids
// ("Hopper-v4", "half_cheetah") and throws listing the known names for anything else.
const std::vector<std::string>& locomotion_task_names();
std::string locomotion_task_name(LocomotionTask task);
LocomotionTask parse_locomotion_task(const std::string& name);
bool is_locomotion_task(const std::string& name);

struct Interval {
  double low, high;
};

struct LocomotionConfig {
  LocomotionTask task = LocomotionTask::kHopper;
  double forward_reward_weight = 1.0;
  double ctrl_cost_weight = 1e-3;
  double healthy_reward = 1.0;              // not HalfCheetah
  bool terminate_when_unhealthy = true;     // not HalfCheetah
  Interval healthy_state{-100, 100};        // Hopper: qpos[2:] and every qvel, open interval
  Interval healthy_z{0.7, std::numeric_limits<double>::infinity()};  // Hopper, Walker2d (open), Ant (closed)
  Interval healthy_angle{-0.2, 0.2};        // Hopper, Walker2d (open)
  double reset_noise_scale = 5e-3;
  bool exclude_current_positions_from_observation = true;
  bool use_contact_forces = false;          // Ant only: adds clip(cfrc_ext) to obs and the contact cost
  double contact_cost_weight = 5e-4;        // Ant
  Interval contact_force{-1, 1};            // Ant
  // Multiplies the sliding friction of every geom, hence of every contact with the floor (MuJoCo
  // takes the larger of two geoms' frictions). On Ant, whose geoms all have friction 1, the scale
  // is the friction Dohare et al.'s SlipperyAnt writes into the model. Applied at the next reset.
  double floor_friction_scale = 1.0;
  int max_episode_steps = 1000;
  std::string model_path;                   // empty: Kerb's model file for the task

  // Gymnasium v4's defaults for the task.
  static LocomotionConfig defaults(LocomotionTask task);
  // model_path, or Kerb's model file for the task.
  std::string model_file() const;
  // Throws std::invalid_argument naming the field and its allowed range.
  void validate() const;
};

struct LocomotionInfo {
  double x_position = 0, x_velocity = 0;
  double y_position = 0, y_velocity = 0;  // Ant
  double reward_forward = 0, reward_ctrl = 0, reward_survive = 0;
  double contact_cost = 0;  // Ant with contact forces; the reward pays -contact_cost
  bool healthy = true;
};

struct LocomotionStep {
  double reward = 0;
  bool terminated = false, truncated = false;
  LocomotionInfo info;
};

class Locomotion {
 public:
  explicit Locomotion(const LocomotionConfig& cfg);
  const LocomotionConfig& config() const { return cfg_; }

  // seed: numpy's default_rng(seed); nullopt continues the stream (a fresh random seed the first time).
  const std::vector<double>& reset(std::optional<std::uint64_t> seed = std::nullopt);
  // action: action_size() values. Throws std::invalid_argument naming a NaN or infinite component,
  // and std::runtime_error naming the model file when the step's reward or observation is not
  // finite (a model whose physics blows up: MuJoCo only warns, and a learner would train on NaN).
  LocomotionStep step(const double* action);
  const std::vector<double>& observation() const { return obs_; }

  int obs_size() const { return static_cast<int>(obs_.size()); }
  int action_size() const { return model_.model()->nu; }
  double action_low(int i) const { return model_.model()->actuator_ctrlrange[2 * i]; }
  double action_high(int i) const { return model_.model()->actuator_ctrlrange[2 * i + 1]; }
  int frame_skip() const { return frame_skip_; }
  double dt() const { return dt_; }
  int elapsed_steps() const { return steps_; }
  bool healthy() const;

  // Takes effect at the next reset.
  void set_floor_friction_scale(double scale);
  double floor_friction_scale() const { return friction_applied_; }

  const mjModel* model() const { return model_.model(); }
  const mjData* data() const { return model_.data(); }
  // For renderers, which set the model's offscreen size and update scenes from the data.
  mjModel* mutable_model() { return model_.model(); }
  mjData* mutable_data() { return model_.data(); }
  NumpyRng& rng() { return rng_; }

 private:
  void write_obs();
  double x_position() const;
  double y_position() const;

  LocomotionConfig cfg_;
  MujocoModel model_;
  NumpyRng rng_;
  int frame_skip_ = 1;
  double dt_ = 0;
  int torso_ = -1;
  std::vector<double> init_qpos_, base_friction_, squares_, obs_;
  double friction_applied_ = 1.0, friction_pending_ = 1.0;
  int steps_ = 0;
};

// Kerb's model file for a task, under model_dir().
std::string locomotion_model_path(LocomotionTask task);

}  // namespace kerb::env
