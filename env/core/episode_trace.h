#pragma once
// One episode step by step, as CSV: what the policy did and what the env answered, for looking
// into how a track was lost (`ppo-eval --trace`). One row per agent step:
//   step, the action (steer, gas, brake on CarRacing; a0, a1, ... on other continuous envs; action
//   on a discrete one), reward (the env's true reward), tiles_visited, off_road, wrong_way, standing
// The file is written atomically when the episode ends; an episode that never ends writes nothing.
#include <string>

#include "env/core/env.h"
#include "env/core/episodes.h"

namespace kerb::env {

class EpisodeTrace {
 public:
  EpisodeTrace(std::string path, const EnvSpec& spec);
  EpisodeTrace(const EpisodeTrace&) = delete;  // attach() hands the observer this object
  EpisodeTrace& operator=(const EpisodeTrace&) = delete;
  // Records episode `episode` of a play_episodes run (the others pass by).
  void on_result(int episode_index, const float* action, const EnvStep& r);
  void on_end(int episode_index);
  // Observer hooks for `episode` added to `observer` (its other hooks kept).
  void attach(EpisodeObserver& observer, int episode = 0);

 private:
  std::string path_;
  int action_width_ = 1;
  int episode_ = 0;
  int steps_ = 0;
  std::string csv_;
};

}  // namespace kerb::env
