#pragma once
// Comparing evaluations: the JSON files ppo-eval and dqn-eval write (one score per held-out track),
// summarised with bootstrap CIs over the tracks, and compared pair by pair over the same tracks.
// What `study evals` prints.
//   summary   episodes, mean ± std, the mean's and the IQM's percentile bootstrap CIs (tracks
//             resampled with replacement), median, lap-finished rate, the tracks under `low`, and
//             (CarRacing) the episodes that skipped tiles
//   paired    B − A over the same tracks: the mean of the per-track differences with its bootstrap
//             CI (track indices resampled jointly), and the tracks on which B scored higher
// Two evaluations pair only when they played the same seeds in the same order.
#include <cstdint>
#include <string>
#include <vector>

#include "studies/stats.h"

namespace kerb::studies {

struct EvalFile {
  std::string path;
  std::vector<double> returns;
  std::vector<int> lengths;
  std::uint64_t first_seed = 0;
  double lap_rate = 0;
  // CarRacing only (empty otherwise): steps off the road, driving backwards, standing still.
  std::vector<int> off_road, wrong_way, standing;
  std::vector<int> skipped;  // CarRacing: tiles skipped per episode (empty in files written before the count)
};

// Reads one eval JSON. Throws naming the file and the missing or malformed field.
EvalFile load_eval(const std::string& path);

struct EvalSummary {
  int episodes = 0;
  double std = 0, median = 0, lap_rate = 0;
  Interval mean, iqm;
  int low = 0;  // tracks scoring under the threshold
  // of those, the ones with kLostSteps or more steps of each (CarRacing; -1 when not recorded)
  int low_off_road = -1, low_wrong_way = -1, low_standing = -1;
  int skipping = -1;  // episodes that skipped one tile or more (-1 when not recorded)
};
EvalSummary summarise(const EvalFile& e, double low, const BootstrapOptions& opt);

struct PairedDifference {
  Interval mean;  // of b − a per track
  int b_higher = 0, ties = 0, episodes = 0;
};
// Throws naming both files when they did not play the same tracks.
PairedDifference paired_difference(const EvalFile& a, const EvalFile& b, const BootstrapOptions& opt);

// The markdown `study evals` prints: a table of summaries, then with two or more files the paired
// differences of each file against each baseline (every earlier file when none is given; a file
// is not compared with itself).
std::string evals_report(const std::vector<EvalFile>& files, const std::vector<EvalFile>& baselines, double low,
                         const BootstrapOptions& opt);

}  // namespace kerb::studies
