#pragma once
// One DQN run: ε-greedy play in the vector env, every transition into the replay, a gradient step
// every train_every agent steps once learning_starts are played (dqn/learner.h), the target network
// synced every target_sync_every steps, greedy evaluation on held-out tracks, and atomic
// checkpoints that resume bit for bit (with the replay buffer; without it, a resume refills the
// buffer before learning goes on).
//
// The run directory holds what ppo-train's does, so the study tools read both: config.yaml,
// run.json, resumes.jsonl, updates.csv (a row per 1,000 agent steps: loss, Q, TD error, ε, β, the
// gradient and the optimizer's largest step), episodes.csv, eval.csv, curve.png, model.bin and
// checkpoint.bin. The `update` column counts vector-env steps.
#include <memory>
#include <string>

#include "dqn/config.h"
#include "util/pause.h"

namespace kerb::dqn {

struct RunInfo {
  std::string command;
};

class Trainer {
 public:
  Trainer(DqnConfig cfg, std::string out_dir, RunInfo info);
  ~Trainer();
  // Fresh, or from out_dir/checkpoint.bin. stop_after > 0 checkpoints and returns once that many
  // agent steps are done. Returns 0 when done, 3 on a non-finite loss or gradient, util::kExitPaused
  // after util::request_pause().
  int run(bool resume, long stop_after = 0);
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

DqnConfig load_run_config(const std::string& dir);  // the validated config.yaml of a run directory

}  // namespace kerb::dqn
