#pragma once
// CarRacing as a learner sees it: the report's pipeline (skip zoom, frame skip, gray 84x84, stack)
// behind the Env interface, uint8 (stack, 84, 84) observations, continuous [steer, gas, brake] or
// one float holding a discrete index, and RecordEpisodeStatistics over the env's true reward.
// Training aids are all off by default and change only EnvStep::reward, never the statistics.
#include <memory>

#include "env/core/env.h"
#include "env/carracing/tile_skips.h"
#include "env/carracing/wrappers.h"

namespace kerb::env {

struct TrainingAids {
  int no_progress_steps = 0;  // end (truncate) an episode after this many agent steps without a new tile; 0 = off
  double grass_penalty = 0;   // subtracted from the learner's reward per agent step ending on grass
  // End (terminate, as a crash) an episode after this many consecutive agent steps driving the lap
  // backwards (EnvStep::wrong_way); 0 = off. A car that spun round and drives on over visited tiles
  // looks like one driving well, so the critic values it as one; ending the episode there gives the
  // spin the value it has, none, where the true episode would run on to its time limit.
  int wrong_way_steps = 0;
  double reward_clip = 0;     // clip the learner's reward to [-c, c]; 0 = off
  double reward_scale = 1;    // multiply the learner's reward
  // Subtract this many tile rewards (1000/N each) from the learner's reward for each tile the car
  // skips (EnvStep::tiles_skipped); 0 = off. The true reward already forfeits the tile, but not
  // the lap it makes unfinishable, which the car pays for only in the frames it drives on.
  double skip_penalty = 0;
  bool any() const {
    return no_progress_steps > 0 || wrong_way_steps > 0 || grass_penalty != 0 || reward_clip > 0 || reward_scale != 1 ||
           skip_penalty != 0;
  }
};

// What the agent sees beside the frames. progress_plane > 0 appends one 84x84 channel, uniform,
// holding the agent steps since the last new tile, n, as round(255 * min(n, progress_plane) /
// progress_plane): a car that spun round and drives the lap backwards, or circles on the grass,
// looks like one driving well in any single frame, but its reward has stopped. Part of the
// policy's input, so evaluation sees it too (unlike TrainingAids).
struct AgentObs {
  int progress_plane = 0;  // saturation, in agent steps; 0 = off
};

class CarRacingEnv final : public Env {
 public:
  explicit CarRacingEnv(PipelineConfig pipeline = {}, TrainingAids aids = {}, AgentObs extra = {});
  const EnvSpec& spec() const override { return spec_; }
  FrameEnv& pipeline() { return *pipe_; }
  CarRacing& car_racing() { return *base_; }

 private:
  void reset_episode(std::optional<std::uint64_t> seed, void* obs) override;
  EnvStep step_episode(const float* action, void* obs) override;
  double reset_true_reward() const override { return pipe_->reset_reward(); }
  void write_obs(void* obs) const;
  PipelineConfig cfg_;
  TrainingAids aids_;
  AgentObs extra_;
  EnvSpec spec_;
  std::unique_ptr<FrameEnv> pipe_;
  CarRacing* base_ = nullptr;
  int last_tiles_ = 0, steps_since_tile_ = 0, wrong_way_run_ = 0;
  TileSkips skips_;
};

}  // namespace kerb::env
