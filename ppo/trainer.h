#pragma once
// One PPO run: per iteration a rollout from the vector env with the sampling policy
// (ppo/rollout.h), the policy's plasticity measures, one PPO update (ppo/update.h) and its log
// row (ppo/run_log.h); the learning-rate schedule; periodic evaluation on held-out episodes
// (ppo/evaluate.h); atomic checkpoints that resume bit for bit (ppo/checkpoint.h).
//
// The run directory holds: config.yaml (resolved), run.json (command, commit, versions),
// resumes.jsonl (one line per --resume), updates.csv and updates.jsonl (per-update metrics),
// episodes.csv (training episodes, true return), eval.csv (learning curve on held-out episodes),
// checkpoint.bin, model.bin and curve.png.
#include <memory>
#include <string>

#include "ppo/config.h"
#include "util/pause.h"

namespace kerb::ppo {

// A running Trainer stops at the end of its current update after a request_pause() (ppo-train's
// signal handlers call it), checkpoints, and returns kExitPaused; --resume then continues exactly.
using util::kExitPaused;
using util::request_pause;

struct RunInfo {
  std::string command;  // how the run was started, for run.json
};

class Trainer {
 public:
  Trainer(PpoConfig cfg, std::string out_dir, RunInfo info);
  ~Trainer();
  // Starts fresh, or continues from out_dir/checkpoint.bin when resume is set. stop_after > 0
  // checkpoints and returns once that many agent steps are done (a long run split over sessions;
  // --resume continues it exactly). Returns 0 on success, 3 when the run stopped on a non-finite
  // loss or gradient, kExitPaused after a request_pause().
  int run(bool resume, long stop_after = 0);
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The validated config.yaml of a run directory, for ppo-eval and the study tools.
PpoConfig load_run_config(const std::string& dir);

}  // namespace kerb::ppo
