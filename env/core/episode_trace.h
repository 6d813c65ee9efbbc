#pragma once
// One episode step by step, as CSV: what the policy did and what the env answered, for looking
// into how a track was lost (`ppo-eval --trace`). One row per agent step:
//   step, the action (its components as the env names them: steer, gas, brake on CarRacing; else
//   a0, a1, ...; action on a discrete env), reward (the env's true reward), tiles_visited, off_road, wrong_way, standing,
//   tiles_skipped (in this step)
// The file is written atomically when the episode ends; an episode that never ends writes nothing.
#include <memory>
#include <string>

#include "env/core/env.h"
#include "env/core/episodes.h"

namespace kerb::env {

class EpisodeTrace {
 public:
  EpisodeTrace(std::string path, const EnvSpec& spec);
  EpisodeTrace(const EpisodeTrace&) = delete;  // attach() hands the observer this object
  EpisodeTrace& operator=(const EpisodeTrace&) = delete;
  // Records episode `episode` of a play_episodes run through `observer` (its other hooks kept).
  void attach(EpisodeObserver& observer, int episode = 0);

 private:
  void on_result(int episode_index, const float* action, const EnvStep& r);
  void on_end(int episode_index);

  std::string path_;
  int action_width_ = 1;
  int episode_ = 0;
  int steps_ = 0;
  std::string csv_;
};

// The first episode's trace attached to observer, or nothing for an empty path; keep the result
// alive while the episodes play.
std::unique_ptr<EpisodeTrace> trace_episode(const std::string& path, const EnvSpec& spec, EpisodeObserver& observer);

}  // namespace kerb::env
