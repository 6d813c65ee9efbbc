#pragma once
// checkpoint.bin: everything a run needs to continue bit for bit — the resolved config (a resume
// with another config is refused, naming the first differing line), the counters, the sampling
// RNG, the reward scaling, the recent returns, the observation normaliser, the model, the optimizer
// and the envs' replay state — written atomically. model.bin beside it holds what evaluation needs.
#include <deque>
#include <string>

#include "optim/optimizer.h"
#include "ppo/actor_critic.h"
#include "ppo/config.h"
#include "ppo/policy.h"
#include "ppo/rollout.h"

namespace kerb::ppo {

struct RunCounters {
  long update = 0, global_step = 0, episodes = 0, next_eval = 0, next_ckpt = 0;
  double elapsed_s = 0;  // wall time of the run so far, over all its sessions
  double last_eval = NAN;
  long last_eval_step = -1;
};

// The live parts of a run a checkpoint saves and restores.
struct RunState {
  const PpoConfig& cfg;
  RunCounters& counters;
  SamplingRng& rng;
  std::deque<double>& recent_returns;
  RolloutCollector& collector;
  ActorCritic& model;
  optim::Optimizer& opt;
};

// Writes dir/checkpoint.bin and dir/model.bin.
void save_checkpoint(const std::string& dir, const RunState& s);
// Restores s from dir/checkpoint.bin. Throws std::runtime_error naming the file and what is wrong
// (missing, not a checkpoint, truncated, corrupted, or made with another config).
void load_checkpoint(const std::string& dir, const RunState& s);

}  // namespace kerb::ppo
