#pragma once
// `study run`: every (config, seed) of a study as its own ppo-train process, `workers` at a time,
// so a crash takes down one run, never the study. Rerunning the same command skips finished runs,
// resumes unfinished ones from their checkpoints (ppo-train --resume) and retries failed ones.
// One `study run` per directory at a time (a lock file). Children get SIGTERM if the harness dies
// (PR_SET_PDEATHSIG), so a killed study leaves no orphans writing into its directory.
//
// Per run, under OUT/runs/<id>/: study.yaml (the resolved config the harness asked for), log.txt
// (ppo-train's output, appended over attempts), result.json (written once ppo-train exits with
// success or a divergence: the mark of a finished run), and ppo-train's own files.
#include <iosfwd>
#include <string>
#include <vector>

#include "studies/manifest.h"
#include "studies/spec.h"

namespace kerb::studies {

struct RunOptions {
  std::string ppo_train;         // the ppo-train binary
  bool restart_changed = false;  // discard and redo runs whose config the study file changed
  double progress_every_s = 30;  // a status line this often
  bool report = true;            // rebuild the report at the end
};

// Returns 0 when every run finished, 2 when some failed, 130 when interrupted (SIGINT/SIGTERM).
int run_study(const StudySpec& spec, const RunOptions& opt, std::ostream& log);

struct RunState {
  const StudyRun* run = nullptr;
  RunStatus status = RunStatus::kPending;
  long step = 0;          // agent steps done (from updates.csv)
  double elapsed_s = 0;   // training time so far (from updates.csv)
  bool changed = false;   // the study file now asks for a different config
  std::string diff;       // what changed, "key: old -> new; ..."
};
// What the disk says of every run of the spec (and the manifest, for failures).
std::vector<RunState> scan_runs(const StudySpec& spec);
std::string run_dir(const StudySpec& spec, const StudyRun& run);

// `study status`: runs done/running/failed/pending per config, and an ETA.
void print_status(const StudySpec& spec, std::ostream& out);

// An exclusive lock on DIR/.study.lock held until the returned fd is closed; -1 if another
// process holds it.
int lock_directory(const std::string& dir);

// Default ppo-train: $KERB_PPO_TRAIN, else the one built beside this program.
std::string default_ppo_train(const char* argv0);

}  // namespace kerb::studies
