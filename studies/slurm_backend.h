#pragma once
// `study run` on Slurm. One job array per submission: one task per (config, seed) that is neither
// finished nor already pending or running in Slurm, at most `workers` at a time (--array=...%N),
// requeue-able, with SIGUSR1 `signal_s` seconds before the time limit. Each task is `study task`,
// which runs the same ppo-train command the local backend runs, so a run's files are the same
// whichever backend made it:
//   - ppo-train exits 0 (or 3, diverged): the task writes result.json, as the local backend does;
//   - ppo-train paused on a signal (exit 75, a checkpoint written): after SIGUSR1 the task requeues
//     itself, after SIGTERM (scancel, requeue, preemption) Slurm decides; either way the next start
//     resumes from the checkpoint;
//   - anything else: a failure, recorded with its exit code and log tail.
// Each start and end is a line of runs/<id>/slurm.jsonl; the submissions are in slurm/ (the task
// list each array's index maps into, and Slurm's own output of each task).
//
// The driver stays in the foreground (the local backend's progress lines; tasks Slurm delays 120 s
// after a requeue are started after 3 s) until every run is finished or has failed `max_attempts` times, then
// writes the report; or, detached, submits and returns. A rerun asks squeue which runs are pending
// or running (by the study's job name and each array's submission token) and never submits those.
#include <iosfwd>
#include <map>
#include <string>

#include "studies/runner.h"
#include "studies/spec.h"

namespace kerb::studies {

int run_study_slurm(const StudySpec& spec, const RunOptions& opt, std::ostream& log);

// `study task TASKS [INDEX]`: one array task (INDEX defaults to $SLURM_ARRAY_TASK_ID). Returns the
// process exit code.
int run_task(const std::string& tasks_file, int index, std::ostream& log);

// A new submission's token, the name of its task list OUT/slurm/<token>.tasks.json, which is
// created here (empty, for the caller to fill) so that no two submissions share a list: two in one
// second from one process (a detached run and its rerun, a resubmitted quick failure) would
// otherwise write the same file, and the earlier array's pending tasks would read the later list.
std::string claim_submission_token(const std::string& out);

// The Slurm job name of a study: kerb-<name>-<hash of its output directory>.
std::string slurm_job_name(const StudySpec& spec);
// Run id -> "PENDING"/"RUNNING"/... for the study's runs that Slurm holds now.
std::map<std::string, std::string> slurm_run_states(const StudySpec& spec);
// `study status` of a Slurm study: what squeue holds of it, and each failed run's last failure.
void print_slurm_status(const StudySpec& spec, std::ostream& out);

}  // namespace kerb::studies
