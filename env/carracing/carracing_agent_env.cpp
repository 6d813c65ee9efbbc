#include "env/carracing/carracing_agent_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <box2d/box2d.h>

#include "env/carracing/car_dynamics.h"
#include "env/carracing/car_racing.h"
#include "env/carracing/track.h"

namespace kerb::env {

namespace {
// Slower than this against the lap (world units per second; full speed is ~100) is a car turning
// or sliding, not driving backwards.
constexpr double kWrongWaySpeed = 3.0;
// Far below any driving speed (tens of units/s) and above a standing car's jitter.
constexpr double kStandingSpeed = 1.0;
}  // namespace

CarRacingEnv::CarRacingEnv(PipelineConfig pipeline, TrainingAids aids, AgentObs extra)
    : cfg_(pipeline), aids_(aids), extra_(extra) {
  if (cfg_.as_float) throw std::invalid_argument("CarRacingEnv keeps observations as uint8; set as_float = false");
  if (extra_.progress_plane < 0)
    throw std::invalid_argument("progress_plane must be >= 0 (agent steps at which the plane saturates; 0 off)");
  // The pipeline always runs the continuous CarRacing: step() maps a discrete action to its exact
  // continuous equivalent itself (as Gymnasium's discrete mode does inside its step).
  PipelineConfig inner = cfg_;
  inner.car.continuous = true;
  pipe_ = make_carracing_pipeline(inner, &base_);
  spec_.name = cfg_.car.continuous ? "carracing" : "carracing-discrete";
  spec_.obs_shape = {std::max(1, cfg_.stack) + (extra_.progress_plane > 0), GrayResize::kSize, GrayResize::kSize};
  spec_.obs_type = ObsType::kU8;
  if (cfg_.car.continuous) {
    spec_.action_dim = 3;
    spec_.action_low = {-1.f, 0.f, 0.f};
    spec_.action_high = {1.f, 1.f, 1.f};
    spec_.action_names = {"steer", "gas", "brake"};
  } else {
    spec_.num_actions = kNumDiscreteActions;
  }
  const int frames = cfg_.car.max_episode_steps - cfg_.zoom_frames;
  spec_.max_episode_steps = frames > 0 ? (frames + cfg_.frame_skip - 1) / std::max(1, cfg_.frame_skip) : 0;
}

void CarRacingEnv::write_obs(void* obs) const {
  const cv::Mat& f = pipe_->frame();
  const std::size_t plane = static_cast<std::size_t>(GrayResize::kSize) * GrayResize::kSize;
  const std::size_t frames = spec_.obs_bytes() - (extra_.progress_plane > 0 ? plane : 0);
  std::memcpy(obs, f.data, frames);
  if (extra_.progress_plane > 0) {
    const int k = extra_.progress_plane;
    const auto v = static_cast<std::uint8_t>((255 * std::min(steps_since_tile_, k) + k / 2) / k);
    std::memset(static_cast<std::uint8_t*>(obs) + frames, v, plane);
  }
}

void CarRacingEnv::reset_episode(std::optional<std::uint64_t> seed, void* obs) {
  pipe_->reset(seed);
  last_tiles_ = 0;
  steps_since_tile_ = 0;
  wrong_way_run_ = 0;
  skips_.reset(base_->tiles());
  write_obs(obs);
}

EnvStep CarRacingEnv::step_episode(const float* action, void* obs) {
  Action a;
  if (spec_.discrete()) {
    if (!std::isfinite(action[0])) throw std::invalid_argument("discrete action is not a finite number");
    a = discrete_to_continuous(static_cast<int>(std::lround(action[0])));
  } else {
    a = {action[0], action[1], action[2]};
    check_action(a);
  }
  const StepResult r = pipe_->step(a, true);
  EnvStep s;
  s.true_reward = r.reward;
  s.terminated = r.terminated;
  s.truncated = r.truncated;
  s.tiles_visited = r.info.tiles_visited;
  s.off_road = r.info.on_grass;
  const b2Body* hull = base_->car().hull();
  const b2Vec2 v = hull->GetLinearVelocity();
  s.standing = v.Length() < kStandingSpeed;
  if (!s.off_road) {
    const b2Vec2 p = hull->GetPosition();
    s.wrong_way = along_track_speed(base_->track(), p.x, p.y, v.x, v.y) < -kWrongWaySpeed;
  }
  steps_since_tile_ = r.info.tiles_visited > last_tiles_ ? 0 : steps_since_tile_ + 1;
  wrong_way_run_ = s.wrong_way ? wrong_way_run_ + 1 : 0;
  s.tiles_skipped = skips_.update(base_->tiles());
  double learner = r.reward;
  if (aids_.any()) {
    if (aids_.no_progress_steps > 0 && steps_since_tile_ >= aids_.no_progress_steps) s.truncated = true;
    if (aids_.wrong_way_steps > 0 && wrong_way_run_ >= aids_.wrong_way_steps) s.terminated = true;
    if (r.info.on_grass) learner -= aids_.grass_penalty;
    if (s.tiles_skipped > 0 && r.info.n_tiles > 0) learner -= aids_.skip_penalty * s.tiles_skipped * 1000.0 / r.info.n_tiles;
    learner *= aids_.reward_scale;
    if (aids_.reward_clip > 0) learner = std::clamp(learner, -aids_.reward_clip, aids_.reward_clip);
  }
  last_tiles_ = r.info.tiles_visited;
  s.reward = learner;
  if (s.terminated || s.truncated) s.lap_finished = r.info.lap_finished;
  write_obs(obs);
  return s;
}

}  // namespace kerb::env
