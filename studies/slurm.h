#pragma once
// Slurm's own tools as the study harness uses them: sbatch submits a job array, squeue says which
// of a study's tasks are pending or running, scontrol requeues and lifts start times. No accounting
// database is assumed (no sacct). Commands run without a shell; a tool missing from PATH or a
// controller that does not answer is an error that says which and what to do.
#include <string>
#include <vector>

namespace kerb::studies {

struct CommandResult {
  int exit_code = 0;  // 127: not found on PATH
  std::string out, err;
};
// Runs argv[0] (looked up on PATH) with stdin closed, capturing stdout and stderr.
CommandResult run_command(const std::vector<std::string>& argv);

// Throws std::runtime_error when sbatch, squeue or scontrol is not on PATH or `scontrol ping` does
// not report the controller UP.
void check_slurm();

// One array task of a study as squeue reports it.
struct SlurmTask {
  std::string array_job;  // the array's job id
  int index = -1;         // the task's index in the array
  std::string state;      // PENDING, RUNNING, COMPLETING, ...
  std::string reason;     // why a PENDING task waits (BeginTime, JobArrayTaskLimit, Resources, ...)
  std::string comment;    // the study's submission token
  std::string id() const { return array_job + "_" + std::to_string(index); }
};
// Every task of the jobs named `job_name` still known to squeue, one line per task.
std::vector<SlurmTask> squeue_tasks(const std::string& job_name);

// sbatch --parsable with these arguments; returns the job id. Throws with sbatch's message.
std::string sbatch(const std::vector<std::string>& args);
// scontrol requeue JOB; scontrol update JobId=JOB StartTime=now. Return whether Slurm agreed.
bool requeue(const std::string& job);
bool start_now(const std::string& job);

}  // namespace kerb::studies
