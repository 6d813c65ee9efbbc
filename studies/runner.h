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
#include <utility>
#include <vector>

#include "studies/manifest.h"
#include "studies/spec.h"

namespace kerb::studies {

struct RunOptions {
  std::string ppo_train;         // the ppo-train binary
  std::string dqn_train;         // the dqn-train binary (runs with learner: dqn)
  std::string study_bin;         // this `study` binary: what a Slurm task runs (`study task`)
  bool detach = false;           // Slurm: submit and return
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
std::string manifest_path(const StudySpec& spec);

// An exclusive lock on DIR/.study.lock, released when the object goes (a throw cannot leak it).
class DirLock {
 public:
  explicit DirLock(int fd = -1) : fd_(fd) {}
  DirLock(DirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  DirLock& operator=(DirLock&& o) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();
  bool held() const { return fd_ >= 0; }

 private:
  int fd_;
};
// Takes the lock of DIR (creating DIR); not held() when another process holds it.
DirLock lock_directory(const std::string& dir);

// The start every backend shares: the directory lock (throws if another `study run` holds it),
// the scan of the runs, the changed-config check (throws unless opt.restart_changed, then discards
// those runs), and the manifest brought up to date and saved.
struct PreparedStudy {
  DirLock lock;
  std::vector<RunState> states;
  Manifest m;
};
PreparedStudy prepare_study(const StudySpec& spec, const RunOptions& opt, std::ostream& log);

// `study status`: runs done/running/failed/pending per config, and an ETA.
void print_status(const StudySpec& spec, std::ostream& out);


// Default ppo-train: $KERB_PPO_TRAIN, else the one built beside this program.
std::string default_ppo_train(const char* argv0);
// Default dqn-train: $KERB_DQN_TRAIN, else the one built beside this program.
std::string default_dqn_train(const char* argv0);
// The training program of a run: ppo_train, or dqn_train for learner dqn.
const std::string& train_program(const RunOptions& opt, const StudyRun& run);
std::string self_path(const char* argv0);  // this program's own path (/proc/self/exe)

// What every backend does the same way, so a run's files do not depend on the backend.
// The ppo-train command of a run directory: --resume DIR when it holds a checkpoint, else a fresh
// run from DIR/study.yaml.
std::vector<std::string> ppo_train_args(const std::string& ppo_train, const std::string& dir);
// Starts the command with stdout and stderr appended to log_path; the child gets SIGTERM when its
// parent dies. passive_omp: OMP_WAIT_POLICY=passive (workers sharing cores).
int spawn(const std::vector<std::string>& args, const std::string& log_path, bool passive_omp);
// result.json, the mark of a finished run (done or diverged); the checkpoint is removed.
void write_result(const std::string& dir, const StudyRun& run, RunStatus status, int exit_code, double wall_s,
                  int attempts, const std::string& ended);
std::string log_tail(const std::string& path, int lines);  // the last lines, joined by " | "
std::pair<long, double> last_update(const std::string& dir);  // (step, time_s) of updates.csv's last row
std::string fmt_duration(double seconds);                      // 1h02m, 3m05s, 42s

}  // namespace kerb::studies
