#include "env/mujoco/locomotion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "env/core/numpy_sum.h"

namespace kerb::env {

namespace {

struct TaskFacts {
  const char* name;
  const char* file;
  int frame_skip;
  int position_skip;     // qpos entries left out of the observation: x (and y for Ant)
  int actuators;
  bool normal_velocity;  // reset velocity noise s * N(0, 1); else U(-s, s)
  bool clip_velocity;    // velocities clipped to +-10 in the observation
};

const TaskFacts& facts(LocomotionTask t) {
  static const TaskFacts table[] = {
      {"hopper", "hopper.xml", 4, 1, 3, false, true},
      {"walker2d", "walker2d.xml", 4, 1, 6, false, true},
      {"halfcheetah", "half_cheetah.xml", 5, 1, 6, true, false},
      {"ant", "ant.xml", 5, 2, 8, true, false},
  };
  return table[static_cast<int>(t)];
}

std::string lower_alnum(const std::string& s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool open_in(double x, Interval r) { return r.low < x && x < r.high; }

}  // namespace

const std::vector<std::string>& locomotion_task_names() {
  static const std::vector<std::string> names = {"hopper", "walker2d", "halfcheetah", "ant"};
  return names;
}

std::string locomotion_task_name(LocomotionTask task) { return facts(task).name; }

namespace {
// The index of a task name in locomotion_task_names(), case and punctuation aside and with an
// optional "v4" (Gymnasium's "HalfCheetah-v4"); -1 for none.
int task_index(const std::string& name) {
  std::string k = lower_alnum(name);
  if (k.size() > 2 && k.compare(k.size() - 2, 2, "v4") == 0) k.resize(k.size() - 2);
  const auto& names = locomotion_task_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (k == names[i]) return static_cast<int>(i);
  return -1;
}
}  // namespace

bool is_locomotion_task(const std::string& name) { return task_index(name) >= 0; }

LocomotionTask parse_locomotion_task(const std::string& name) {
  const int i = task_index(name);
  if (i < 0)
    throw std::invalid_argument("unknown locomotion task '" + name + "'; the tasks are hopper, walker2d, halfcheetah, ant");
  return static_cast<LocomotionTask>(i);
}

std::string locomotion_model_path(LocomotionTask task) { return model_dir() + "/" + facts(task).file; }

std::string LocomotionConfig::model_file() const { return model_path.empty() ? locomotion_model_path(task) : model_path; }

LocomotionConfig LocomotionConfig::defaults(LocomotionTask task) {
  LocomotionConfig c;
  c.task = task;
  switch (task) {
    case LocomotionTask::kHopper:
      break;  // the struct's defaults are Hopper-v4's
    case LocomotionTask::kWalker2d:
      c.healthy_z = {0.8, 2.0};
      c.healthy_angle = {-1.0, 1.0};
      break;
    case LocomotionTask::kHalfCheetah:
      c.ctrl_cost_weight = 0.1;
      c.healthy_reward = 0;
      c.terminate_when_unhealthy = false;
      c.reset_noise_scale = 0.1;
      break;
    case LocomotionTask::kAnt:
      c.ctrl_cost_weight = 0.5;
      c.healthy_z = {0.2, 1.0};
      c.reset_noise_scale = 0.1;
      break;
  }
  return c;
}

void LocomotionConfig::validate() const {
  auto need = [](bool ok, const char* field, const std::string& what) {
    if (!ok) throw std::invalid_argument(std::string("locomotion option '") + field + "' " + what);
  };
  auto finite = [](double x) { return std::isfinite(x); };
  need(finite(forward_reward_weight), "forward_reward_weight", "must be finite");
  need(finite(ctrl_cost_weight) && ctrl_cost_weight >= 0, "ctrl_cost_weight", "must be >= 0");
  need(finite(healthy_reward), "healthy_reward", "must be finite");
  need(healthy_state.low < healthy_state.high, "healthy_state_range", "must have low < high");
  need(healthy_z.low < healthy_z.high, "healthy_z_range", "must have low < high");
  need(healthy_angle.low < healthy_angle.high, "healthy_angle_range", "must have low < high");
  need(finite(reset_noise_scale) && reset_noise_scale >= 0, "reset_noise_scale", "must be >= 0");
  need(!use_contact_forces || task == LocomotionTask::kAnt, "use_contact_forces", "is an Ant option");
  need(finite(contact_cost_weight) && contact_cost_weight >= 0, "contact_cost_weight", "must be >= 0");
  need(contact_force.low < contact_force.high, "contact_force_range", "must have low < high");
  need(finite(floor_friction_scale) && floor_friction_scale > 0, "floor_friction_scale", "must be > 0");
  need(max_episode_steps >= 1, "max_episode_steps", "must be >= 1");
}

Locomotion::Locomotion(const LocomotionConfig& cfg)
    : cfg_(cfg), model_(cfg.model_file()) {
  cfg_.validate();
  const mjModel* m = model_.model();
  frame_skip_ = facts(cfg_.task).frame_skip;
  dt_ = m->opt.timestep * frame_skip_;
  if (cfg_.task == LocomotionTask::kAnt) torso_ = model_.body("torso");
  if (m->nu != facts(cfg_.task).actuators)
    throw std::runtime_error("MuJoCo model " + model_.path() + " has " + std::to_string(m->nu) + " actuators; " +
                             locomotion_task_name(cfg_.task) + " needs " + std::to_string(facts(cfg_.task).actuators));
  init_qpos_.assign(m->qpos0, m->qpos0 + m->nq);
  base_friction_.resize(m->ngeom);
  for (int g = 0; g < m->ngeom; ++g) base_friction_[g] = m->geom_friction[3 * g];
  friction_pending_ = cfg_.floor_friction_scale;
  squares_.resize(std::max(m->nu, 6 * m->nbody));  // the squared action, or the contact forces
  int n = m->nq - (cfg_.exclude_current_positions_from_observation ? facts(cfg_.task).position_skip : 0) + m->nv;
  if (cfg_.use_contact_forces) n += 6 * m->nbody;
  obs_.assign(n, 0.0);
  write_obs();
}

void Locomotion::set_floor_friction_scale(double scale) {
  if (!std::isfinite(scale) || scale <= 0)
    throw std::invalid_argument("floor friction scale must be a finite number > 0");
  friction_pending_ = scale;
}

double Locomotion::x_position() const {
  const mjData* d = model_.data();
  return cfg_.task == LocomotionTask::kAnt ? d->xpos[3 * torso_] : d->qpos[0];
}

double Locomotion::y_position() const {
  return cfg_.task == LocomotionTask::kAnt ? model_.data()->xpos[3 * torso_ + 1] : 0.0;
}

const std::vector<double>& Locomotion::reset(std::optional<std::uint64_t> seed) {
  rng_.reseed_for_reset(seed);
  mjModel* m = model_.model();
  mjData* d = model_.data();
  if (friction_pending_ != friction_applied_) {
    for (int g = 0; g < m->ngeom; ++g) m->geom_friction[3 * g] = base_friction_[g] * friction_pending_;  // x 1.0 is exact
    friction_applied_ = friction_pending_;
  }
  mj_resetData(m, d);
  const double s = cfg_.reset_noise_scale;
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = init_qpos_[i] + rng_.uniform(-s, s);
  const bool normal_velocity = facts(cfg_.task).normal_velocity;
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.0 + (normal_velocity ? s * rng_.standard_normal() : rng_.uniform(-s, s));
  mj_forward(m, d);
  steps_ = 0;
  write_obs();
  return obs_;
}

bool Locomotion::healthy() const {
  const mjModel* m = model_.model();
  const mjData* d = model_.data();
  switch (cfg_.task) {
    case LocomotionTask::kHopper: {
      for (int i = 2; i < m->nq; ++i)
        if (!open_in(d->qpos[i], cfg_.healthy_state)) return false;
      for (int i = 0; i < m->nv; ++i)
        if (!open_in(d->qvel[i], cfg_.healthy_state)) return false;
      return open_in(d->qpos[1], cfg_.healthy_z) && open_in(d->qpos[2], cfg_.healthy_angle);
    }
    case LocomotionTask::kWalker2d:
      return open_in(d->qpos[1], cfg_.healthy_z) && open_in(d->qpos[2], cfg_.healthy_angle);
    case LocomotionTask::kHalfCheetah:
      return true;
    case LocomotionTask::kAnt: {
      for (int i = 0; i < m->nq; ++i)
        if (!std::isfinite(d->qpos[i])) return false;
      for (int i = 0; i < m->nv; ++i)
        if (!std::isfinite(d->qvel[i])) return false;
      return cfg_.healthy_z.low <= d->qpos[2] && d->qpos[2] <= cfg_.healthy_z.high;
    }
  }
  return true;
}

void Locomotion::write_obs() {
  const mjModel* m = model_.model();
  const mjData* d = model_.data();
  const int skip = cfg_.exclude_current_positions_from_observation ? facts(cfg_.task).position_skip : 0;
  const bool clip_velocity = facts(cfg_.task).clip_velocity;
  double* o = obs_.data();
  for (int i = skip; i < m->nq; ++i) *o++ = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) *o++ = clip_velocity ? std::clamp(d->qvel[i], -10.0, 10.0) : d->qvel[i];
  if (cfg_.use_contact_forces)
    for (int i = 0; i < 6 * m->nbody; ++i) *o++ = std::clamp(d->cfrc_ext[i], cfg_.contact_force.low, cfg_.contact_force.high);
}

LocomotionStep Locomotion::step(const double* action) {
  mjModel* m = model_.model();
  mjData* d = model_.data();
  for (int i = 0; i < m->nu; ++i)
    if (!std::isfinite(action[i]))
      throw std::invalid_argument(locomotion_task_name(cfg_.task) + " action[" + std::to_string(i) + "] is " +
                                  (std::isnan(action[i]) ? "NaN" : "infinite") + "; every component must be finite");
  const double x_before = x_position(), y_before = y_position();
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
  for (int k = 0; k < frame_skip_; ++k) mj_step(m, d);
  // Fills cfrc_ext (Ant's contact forces), which MuJoCo >= 2.0 leaves zero after mj_step.
  mj_rnePostConstraint(m, d);
  ++steps_;

  LocomotionStep r;
  LocomotionInfo& info = r.info;
  info.x_position = x_position();
  info.y_position = y_position();
  info.x_velocity = (info.x_position - x_before) / dt_;
  info.y_velocity = (info.y_position - y_before) / dt_;
  for (int i = 0; i < m->nu; ++i) squares_[i] = action[i] * action[i];
  const double ctrl_cost = cfg_.ctrl_cost_weight * numpy_sum(squares_.data(), m->nu);
  const double forward = cfg_.forward_reward_weight * info.x_velocity;
  info.healthy = healthy();
  write_obs();
  info.reward_forward = forward;
  info.reward_ctrl = -ctrl_cost;
  if (cfg_.task == LocomotionTask::kHalfCheetah) {
    r.reward = forward - ctrl_cost;
  } else {
    const double survive = (info.healthy || cfg_.terminate_when_unhealthy) ? cfg_.healthy_reward : 0.0;
    info.reward_survive = survive;
    double costs = ctrl_cost;
    if (cfg_.use_contact_forces) {  // the clipped forces are the observation's tail
      const int n = 6 * m->nbody;
      const double* f = obs_.data() + obs_.size() - n;
      for (int i = 0; i < n; ++i) squares_[i] = f[i] * f[i];
      const double contact_cost = cfg_.contact_cost_weight * numpy_sum(squares_.data(), n);
      info.contact_cost = contact_cost;
      costs = costs + contact_cost;
    }
    r.reward = (forward + survive) - costs;
    r.terminated = cfg_.terminate_when_unhealthy && !info.healthy;
  }
  r.truncated = steps_ >= cfg_.max_episode_steps;
  bool finite = std::isfinite(r.reward);
  for (double v : obs_) finite = finite && std::isfinite(v);
  if (!finite)
    throw std::runtime_error(model_.path() + ": the simulation became unstable at step " + std::to_string(steps_) +
                             " (a non-finite reward or observation); check the model's timestep, masses and joints");
  return r;
}

}  // namespace kerb::env
