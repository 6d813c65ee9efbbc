#pragma once
// A study file (YAML), parsed and validated up front, expanded into its runs. Schema:
//
//   name: adam_betas                 # default: the file's stem
//   description: ...                 # free text for the report
//   base: {env: carracing, ...}      # any ppo-train key (not the five the study sets, below);
//                                    # `learner: dqn` makes a config's runs dqn-train's (its keys)
//   configs:                         # explicit configs, each a mapping of ppo-train keys
//     - {name: adam, beta1: 0.9, beta2: 0.999}
//   grid: {lr: [1e-4, 3e-4]}         # cartesian product, applied to every config
//   zip: {beta1: [0.9, 0.99], beta2: [0.999, 0.99]}   # paired lists of equal length
//   seeds: 5                         # a count (seeds 1..N) or a list [1, 7, 9]
//   budget: 1000000                  # agent steps per run (ppo-train's total_steps)
//   eval: {every: 50000, episodes: 10}
//   workers: 1                       # ppo-train processes at a time
//   threads: 2                       # per run; default: cores / workers
//   out: results/adam_betas          # default results/<name>
//   collapse: {smooth: 3, final_window: 3, threshold: 500, delta: 0.3, floor: 0, cvar_alpha: 0.05}
//   bootstrap: {reps: 10000, confidence: 0.95, seed: 0}
//   baseline: adam                   # the config others are compared against (default: the first)
//   backend: local                   # local (ppo-train processes here) | slurm (a job array)
//   slurm: {partition: gpu, time: "04:00:00", cpus_per_task: 2, mem: 4G, account: lab, qos: normal,
//           sbatch_args: [--constraint=avx512], signal_s: 120, max_attempts: 3}
//   train_bin: 250000                # also report training-episode returns and the per-update
//                                    # diagnostics binned per this many steps (default 0: off)
//
// Configs = (configs, or one unnamed config) x grid x zip. A config's name is its `name` plus
// "key=value" for each grid and zip axis; it names the run directories, so it must be unique.
// Errors name the file and line and say what would fix them.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ppo/config.h"
#include "studies/metrics.h"
#include "studies/stats.h"

namespace YAML {
class Node;
}

namespace kerb::studies {

struct StudyConfig {
  std::string name;
  std::vector<std::pair<std::string, std::string>> overrides;  // key -> value text, base included
};

struct StudyRun {
  std::string id;      // <config>-s<seed>: the run's directory under runs/
  std::string config;  // StudyConfig::name
  std::uint64_t seed = 0;
  ppo::PpoConfig cfg;  // resolved and validated (a PPO run's)
  std::string learner = "ppo";  // ppo (ppo-train) | dqn (dqn-train): a run config's `learner` key
  std::string config_yaml;      // the resolved config the run's program is given (study.yaml)
};

// How a study's runs reach Slurm (studies/slurm.h). Empty strings leave sbatch's defaults.
struct SlurmOptions {
  std::string partition, time, mem, account, qos;
  int cpus_per_task = 0;                // 0: the study's threads per run
  std::vector<std::string> sbatch_args;  // passed to sbatch as they are
  int signal_s = 120;                   // SIGUSR1 this long before the time limit: checkpoint and requeue
  int max_attempts = 3;                 // a run that failed this often is not submitted again
};

struct StudySpec {
  std::string path, text, name, description, out, baseline;
  std::vector<StudyConfig> configs;
  std::vector<std::uint64_t> seeds;
  long budget = 0, eval_every = 0, train_bin = 0;
  std::string backend = "local";  // local | slurm
  SlurmOptions slurm;
  int eval_episodes = 0, workers = 1, threads = 1;
  CollapseRule collapse;
  BootstrapOptions bootstrap;
  std::vector<StudyRun> runs;  // configs x seeds, config-major (or a selection: select_runs)
  bool selection = false;      // runs holds only the runs `study run --only` chose
};

// A path, or a bare name looked up as studies/NAME[.yaml] under the working directory and the
// source tree. Throws naming every place it looked.
std::string resolve_study_path(const std::string& name_or_path);
StudySpec load_study(const std::string& name_or_path);
// The error for a YAML node of the wrong kind (yaml-cpp's conversion message, with path and line).
std::string wrong_type_message(const std::string& path, int line, const std::string& what);
// `extra_keys` are top-level keys another tool (study tune) parses itself.
StudySpec parse_study(const std::string& text, const std::string& path,
                      const std::vector<std::string>& extra_keys = {});

// spec.runs from spec.configs x spec.seeds, config-major, each resolved (resolve_run_config).
void expand_runs(StudySpec& spec);
// The spec with only the runs `names` choose, each a config's name (all its seeds) or a run's id
// (CONFIG-sSEED), in the spec's order. Throws for a name that chooses nothing, listing the configs.
StudySpec select_runs(const StudySpec& spec, const std::vector<std::string>& names);
// "5 configs x 2 seeds = 10 runs", or "3 of its 10 runs (--only)" for a selection.
std::string describe_runs(const StudySpec& spec);
// The ppo-train keys a study sets on every run, each with the study key that sets it.
const std::vector<std::pair<std::string, std::string>>& study_owned_keys();

// The resolved run config of one (config, seed): defaults for the task < base < config < the
// study's seed, budget, eval schedule and threads. Throws naming the config.
ppo::PpoConfig resolve_run_config(const StudySpec& spec, const StudyConfig& config, std::uint64_t seed);
// The run of one (config, seed) with its learner's resolved config (resolve_run_config for PPO;
// for DQN, dqn-train's defaults < base < config < the study's keys). Throws naming the config.
StudyRun resolve_run(const StudySpec& spec, const StudyConfig& config, std::uint64_t seed);

// Helpers shared with other YAML readers of studies/: "file:line: message".
std::string where(const std::string& path, const YAML::Node& node);
std::string scalar_text(const YAML::Node& node, const std::string& path, const std::string& key);

}  // namespace kerb::studies
