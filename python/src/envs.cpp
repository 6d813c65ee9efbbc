#include "envs.h"

#include <cstring>
#include <set>

#include "env/carracing/car_racing.h"
#include "env/carracing/carracing_agent_env.h"
#include "env/mujoco/locomotion_env.h"
#include "env/pendulum/pendulum.h"

namespace kerb::python {
namespace {

// CarRacing-v3's raw frames behind env::Env (which adds RecordEpisodeStatistics).
class RgbCarRacing final : public env::Env {
 public:
  explicit RgbCarRacing(const env::CarRacingConfig& c) : car_(c) {
    spec_.name = "CarRacing-v3";
    spec_.obs_shape = {96, 96, 3};
    spec_.obs_type = env::ObsType::kU8;
    if (c.continuous) {
      spec_.action_dim = 3;
      spec_.action_low = {-1.f, 0.f, 0.f};
      spec_.action_high = {1.f, 1.f, 1.f};
    } else {
      spec_.num_actions = env::kNumDiscreteActions;
    }
    spec_.max_episode_steps = c.max_episode_steps;
  }
  const env::EnvSpec& spec() const override { return spec_; }

 private:
  void reset_episode(std::optional<std::uint64_t> seed, void* obs) override {
    std::memcpy(obs, car_.reset(seed).data, spec_.obs_bytes());
  }
  env::EnvStep step_episode(const float* action, void* obs) override {
    env::StepResult r;
    if (spec_.discrete()) {
      if (!std::isfinite(action[0])) throw std::invalid_argument("discrete action is not a finite number");
      r = car_.step(static_cast<int>(std::lround(action[0])));
    } else {
      r = car_.step(env::Action{action[0], action[1], action[2]});
    }
    std::memcpy(obs, car_.observation().data, spec_.obs_bytes());
    env::EnvStep s;
    s.reward = s.true_reward = r.reward;
    s.terminated = r.terminated, s.truncated = r.truncated;
    s.tiles_visited = r.info.tiles_visited;
    if (r.terminated || r.truncated) s.lap_finished = r.info.lap_finished.value_or(false);
    return s;
  }

  env::CarRacing car_;
  env::EnvSpec spec_;
};

struct Kwargs {
  const py::kwargs& kw;
  std::string env;
  std::set<std::string> used;
  template <class T>
  T get(const char* key, T fallback) {
    used.insert(key);
    return kw.contains(key) ? kw[key].cast<T>() : fallback;
  }
  void done() const {
    for (const auto& item : kw) {
      const std::string k = py::str(item.first);
      if (!used.count(k)) {
        std::string known;
        for (const auto& u : used) known += (known.empty() ? "" : ", ") + u;
        throw py::type_error("unexpected keyword argument '" + k + "' for " + env + (known.empty() ? "; it takes none" : "; known: " + known));
      }
    }
  }
};

}  // namespace

std::string env_names() { return "CarRacing-v3, Pendulum-v1, Hopper-v4, Walker2d-v4, HalfCheetah-v4, Ant-v4"; }

std::unique_ptr<env::Env> make_env(const std::string& name, const py::kwargs& kw) {
  Kwargs k{kw, name, {}};
  std::unique_ptr<env::Env> e;
  if (name == "CarRacing-v3") {
    env::CarRacingConfig c;
    c.continuous = k.get("continuous", true);
    c.domain_randomize = k.get("domain_randomize", false);
    c.lap_complete_percent = k.get("lap_complete_percent", 0.95);
    c.max_episode_steps = k.get("max_episode_steps", 1000);
    if (k.get("preprocess", false)) {
      env::PipelineConfig p;
      p.car = c;
      p.frame_skip = k.get("frame_skip", 4);
      p.stack = k.get("frame_stack", 4);
      p.zoom_frames = k.get("zoom_frames", 50);
      if (p.frame_skip < 1 || p.stack < 1 || p.zoom_frames < 0)
        throw py::value_error("frame_skip and frame_stack must be >= 1, zoom_frames >= 0");
      k.done();
      e = std::make_unique<env::CarRacingEnv>(p);
    } else {
      k.done();
      e = std::make_unique<RgbCarRacing>(c);
    }
  } else if (name == "Pendulum-v1") {
    const int steps = k.get("max_episode_steps", 200);
    k.done();
    e = std::make_unique<env::Pendulum>(steps);
  } else {
    static const std::pair<const char*, const char*> tasks[] = {
        {"Hopper-v4", "hopper"}, {"Walker2d-v4", "walker2d"}, {"HalfCheetah-v4", "halfcheetah"}, {"Ant-v4", "ant"}};
    for (const auto& [gym, task] : tasks)
      if (name == gym) {
        env::LocomotionConfig c = env::LocomotionConfig::defaults(env::parse_locomotion_task(task));
        c.reset_noise_scale = k.get("reset_noise_scale", c.reset_noise_scale);
        c.terminate_when_unhealthy = k.get("terminate_when_unhealthy", c.terminate_when_unhealthy);
        c.floor_friction_scale = k.get("floor_friction_scale", c.floor_friction_scale);
        c.max_episode_steps = k.get("max_episode_steps", c.max_episode_steps);
        k.done();
        c.validate();
        e = std::make_unique<env::LocomotionEnv>(c);
      }
    if (!e) throw py::value_error("unknown env '" + name + "'; Kerb has " + env_names());
  }
  return e;
}

}  // namespace kerb::python
