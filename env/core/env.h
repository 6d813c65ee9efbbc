#pragma once
// What a learner sees of any env: a spec (observation shape and type, action space), reset into a
// caller-owned observation buffer, step from a float action, and the episode statistics of
// Gymnasium's RecordEpisodeStatistics (true return, length, lap_finished) when an episode ends.
// CarRacing (through the pixel pipeline), Pendulum and the MuJoCo tasks implement it, so PPO and
// the vector env know nothing about any of them.
//
// The episode bookkeeping is the framework's, as EnvPool's is: an env implements reset_episode()
// and step_episode() (its reward, true reward, termination and its own truncation), and Env's
// reset() and step() add the optional time limit (Gymnasium's TimeLimit, for an env whose own
// dynamics have none) and the statistics on the step that ends an episode.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace kerb::env {

enum class ObsType { kU8, kF32 };

struct EnvSpec {
  std::string name;
  std::vector<int> obs_shape;  // e.g. {4, 84, 84} or {3}
  ObsType obs_type = ObsType::kF32;
  int action_dim = 0;          // continuous action size; 0 for a discrete env
  std::vector<float> action_low, action_high;
  int num_actions = 0;         // discrete action count; 0 for a continuous env
  int max_episode_steps = 0;   // agent steps, for information
  std::vector<std::string> action_names;  // the continuous action's components, where the env names them

  std::size_t obs_size() const {
    std::size_t n = 1;
    for (int d : obs_shape) n *= static_cast<std::size_t>(d);
    return n;
  }
  std::size_t obs_bytes() const { return obs_size() * (obs_type == ObsType::kU8 ? 1 : 4); }
  bool discrete() const { return num_actions > 0; }
};

struct EnvStep {
  double reward = 0;       // what the learner is trained on (training aids apply here only)
  double true_reward = 0;  // the env's own reward
  bool terminated = false;
  bool truncated = false;
  // Set on the step that ends an episode (RecordEpisodeStatistics): true reward over every frame.
  bool episode_done = false;
  double episode_return = 0;
  int episode_length = 0;  // agent steps
  std::optional<bool> lap_finished;
  int tiles_visited = 0;
  // CarRacing, after the step: no wheel on the road; or on it and driving the lap backwards.
  bool off_road = false, wrong_way = false;
  // CarRacing, after the step: the car all but stands (under 1 unit/s), e.g. stuck at a road edge.
  bool standing = false;
  // CarRacing, in the step: tiles the car passed without a wheel on them (env/carracing/tile_skips.h).
  int tiles_skipped = 0;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  // obs points at spec().obs_bytes() bytes. seed: reseed (nullopt continues the env's stream).
  void reset(std::optional<std::uint64_t> seed, void* obs);
  // action: action_dim floats, or one float holding the discrete index. Throws on NaN/Inf.
  EnvStep step(const float* action, void* obs);
  // State that replaying the current episode from its reset seed does not rebuild (VectorEnv's
  // resume saves it before the replay and restores it before the reset); most envs have none.
  virtual void save_state(std::ostream& out) const { (void)out; }
  virtual void load_state(std::istream& in) { (void)in; }

 protected:
  virtual void reset_episode(std::optional<std::uint64_t> seed, void* obs) = 0;
  // Fills reward, true_reward, terminated, truncated and what else the env knows (lap_finished on
  // its last step, tiles_visited); the episode_* fields are left to Env.
  virtual EnvStep step_episode(const float* action, void* obs) = 0;
  // True reward the env's reset itself collected (CarRacing's skipped zoom frames), which the
  // episode's return includes.
  virtual double reset_true_reward() const { return 0; }
  // Truncates every episode after this many agent steps; 0 (the default) leaves it to the env.
  void set_time_limit(int agent_steps) { time_limit_ = agent_steps; }

 private:
  int time_limit_ = 0;
  int episode_length_ = 0;
  double episode_return_ = 0;
};

}  // namespace kerb::env
