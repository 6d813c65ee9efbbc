// `study tune`: hyperparameter search with NLopt (or random search at the same budget) over
// training runs made by the study harness.
//
// A tuning file is a study file (base, seeds, budget, eval, workers, threads, collapse, out) plus:
//   search:                        # each parameter: bounds and the scale NLopt moves on
//     lr: {min: 1e-4, max: 3e-3, scale: log}
//     beta2: {min: 0.9, max: 0.9999, scale: log1m}     # log of 1 - value (betas, gamma, lambda)
//     clip: {min: 0.1, max: 0.4}                       # linear (default); `integer: true` rounds
//   algorithm: LN_SBPLX            # LN_SBPLX LN_NELDERMEAD LN_BOBYQA LN_COBYLA GN_DIRECT_L
//                                  # GN_CRS2_LM GN_ISRES GN_ESCH (any NLopt name), or random
//   max_evals: 30                  # the budget in evaluations (points); max_time: seconds, optional
//   objective: final_minus_drop    # mean over seeds of final - drop_weight x drop from peak; or auc
//   drop_weight: 0.5
//   failure_score: -2000           # a failed or diverged run's score (the search goes on)
//   fresh_seeds: [101, 102, 103]   # the best point and the base config, re-evaluated at the end
//   initial_step: 0.25             # local algorithms' first step, in unit-box units
//   rng_seed: 0                    # NLopt's and random search's seed
//
// Every point is trained on the same `seeds` (common random numbers: noise is the enemy of every
// NLopt method). Parameters live in NLopt's unit box [0,1]^k and are mapped back on their scale.
// trials.csv records every evaluation; a rerun replays the (deterministic) search and takes the
// objective of every point already in trials.csv instead of training it again.
#pragma once
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "studies/spec.h"

namespace kerb::studies {

enum class Scale { kLinear, kLog, kLog1m };

struct Param {
  std::string key;
  double min = 0, max = 1;
  Scale scale = Scale::kLinear;
  bool integer = false;
};
double to_unit(const Param& p, double value);  // clamps into [0, 1]
double from_unit(const Param& p, double u);    // clamps u into [0, 1]; rounds integers
std::string value_text(const Param& p, double value);  // what the run's config gets (6 digits)

struct TuneSpec {
  StudySpec study;
  std::vector<Param> params;
  std::string algorithm = "LN_SBPLX", objective = "final_minus_drop";
  int max_evals = 30;
  double max_time_s = 0, drop_weight = 0.5, failure_score = -2000, initial_step = 0.25;
  std::vector<std::uint64_t> fresh_seeds;
  std::uint64_t rng_seed = 0;
};
TuneSpec load_tune(const std::string& name_or_path);
TuneSpec parse_tune(const std::string& text, const std::string& path);

struct Trial {
  int index = 0;
  std::vector<double> unit, values;
  std::vector<double> seed_scores;
  double objective = 0;
  bool cached = false;  // taken from trials.csv, not trained now
};

// The search engine, separate from PPO: `evaluate` scores real parameter values (higher is
// better) and fills per-seed scores. `cache` holds earlier trials (from trials.csv); a point
// equal to a cached one is not evaluated again. `on_trial` sees every trial as it completes.
struct SearchOptions {
  std::string algorithm;
  int max_evals = 30;
  double max_time_s = 0, initial_step = 0.25;
  std::uint64_t rng_seed = 0;
  std::vector<double> start;  // in the unit box
};
using Evaluate = std::function<double(const std::vector<double>& values, int index, std::vector<double>& seed_scores)>;
std::vector<Trial> search(const std::vector<Param>& params, const SearchOptions& opt, const Evaluate& evaluate,
                          const std::vector<Trial>& cache, const std::function<void(const Trial&)>& on_trial);
bool known_algorithm(const std::string& name);

// trials.csv: trial, objective, u_<key>..., <key>..., score_s<seed>...
std::string trials_csv(const std::vector<Param>& params, const std::vector<std::uint64_t>& seeds,
                       const std::vector<Trial>& trials);
std::vector<Trial> read_trials_csv(const std::string& path, const std::vector<Param>& params);  // missing: empty

// The whole `study tune`: search, trials.csv, plots, re-evaluation of the best point and the base
// config on fresh seeds, best.yaml. Returns 0 on success.
// study_bin: the `study` binary, for the Slurm backend's tasks.
int run_tune(const TuneSpec& spec, const std::string& ppo_train, std::ostream& log, const std::string& study_bin = "");

}  // namespace kerb::studies
