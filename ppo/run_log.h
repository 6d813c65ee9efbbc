#pragma once
// A training run's files and progress lines: config.yaml and run.json (how the run began),
// resumes.jsonl (one line per continuation), updates.csv and updates.jsonl (one row per update),
// episodes.csv (training episodes, true return), eval.csv (the learning curve on held-out
// episodes) and curve.png. Every line is appended as it happens; a resume first cuts the files back
// to the checkpoint's update, so a resumed run's files equal an uninterrupted run's.
#include <cstddef>
#include <string>
#include <vector>

#include "ppo/config.h"
#include "ppo/evaluate.h"
#include "ppo/plasticity.h"
#include "ppo/rollout.h"
#include "ppo/update.h"
#include "util/run_files.h"

namespace kerb::ppo {

// One row of updates.csv.
struct UpdateRecord {
  long update = 0, step = 0, episodes = 0;
  double time_s = 0, steps_per_s = 0, lr = 0, recent_return = 0, rollout_s = 0, learn_s = 0;
  UpdateStats stats;
  PlasticityStats plasticity;     // of the policy, before the update
  double weight_change = 0;       // by the update
  std::vector<double> value_abs_w;  // mean |W| per value layer
};

class RunLog {
 public:
  // policy_layers / value_layers: how many abs_w_pi* / abs_w_v* columns updates.csv has.
  RunLog(std::string dir, const PpoConfig& cfg, std::size_t policy_layers, std::size_t value_layers);

  // A fresh run: the config, run.json and empty logs with their headers.
  void start(const std::string& command, const std::string& model_description);
  // A resumed one: cuts the logs back to `update` (an older run's updates.csv gains the columns
  // added since), and adds a line to resumes.jsonl.
  void resume(const std::string& command, const std::string& model_description, long update, long step);

  void episode(long update, const FinishedEpisode& e);
  void update(const UpdateRecord& r);
  void eval(long update, long step, const EvalResult& e);  // and redraws curve.png

  const std::string& dir() const { return dir_; }

 private:
  std::string updates_header() const;
  void write_metadata(const std::string& command, const std::string& model_description);
  void plot() const;

  std::string dir_;
  PpoConfig cfg_;
  std::size_t policy_layers_, value_layers_;
};

using util::Progress;

}  // namespace kerb::ppo
