// The study harness's Slurm backend against a real Slurm (scripts/slurm-local.sh start): a study
// through Slurm gives the local backend's curves bit for bit; cancelled and requeued tasks resume
// from their checkpoints and end where an uninterrupted run ends; two submissions in one second
// each run their own runs; a driver killed mid-study attaches again without submitting twice; a
// failing task is recorded; without sbatch or a controller the error says so and nothing is
// written. Without a controller they fail; a machine that cannot run Slurm leaves out the `slurm`
// label (scripts/test.sh does, when not root).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "studies/runner.h"
#include "studies/slurm.h"
#include "studies/slurm_backend.h"
#include "studies/tune.h"

namespace fs = std::filesystem;
using namespace kerb::studies;

namespace {

bool slurm_up() {
  try {
    check_slurm();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// Without a controller these tests fail (scripts/test.sh starts one).
#define REQUIRE_SLURM() \
  ASSERT_TRUE(slurm_up()) << "no Slurm controller answers; start one with scripts/slurm-local.sh start"

std::string study_text(const std::string& out, const std::string& backend, long budget, int seeds,
                       const std::string& extra_configs = "", const std::string& extra = "") {
  return "name: slurmtest\nbase: {env: pendulum, lr_schedule: constant, num_envs: 4, rollout_steps: 256, epochs: 2, "
         "minibatches: 4, checkpoint_every: 4096}\nconfigs:\n  - {name: adam, beta1: 0.9, beta2: 0.999}\n" +
         extra_configs + "seeds: " + std::to_string(seeds) + "\nbudget: " + std::to_string(budget) +
         "\neval: {every: 4096, episodes: 2}\nworkers: 2\nthreads: 1\nout: " + out + "\nbackend: " + backend +
         "\ncollapse: {threshold: -1300, floor: -1500}\nbootstrap: {reps: 200}\n" + extra;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kerb_slurm_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

StudySpec write_and_load(const fs::path& file, const std::string& text) {
  kerb::util::write_file_atomic(file.string(), text);
  return load_study(file.string());
}

RunOptions options() {
  RunOptions o;
  o.ppo_train = KERB_PPO_TRAIN_BIN;
  o.study_bin = KERB_STUDY_BIN;
  o.progress_every_s = 5;
  o.report = false;
  return o;
}

bool wait_until(const std::function<bool()>& ok, int seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ok();
}

void expect_same_run(const fs::path& a, const fs::path& b) {
  for (const char* f : {"eval.csv", "episodes.csv", "model.bin"})
    EXPECT_EQ(kerb::util::read_file((a / f).string()), kerb::util::read_file((b / f).string())) << a / f << " vs " << b / f;
}

int count_events(const fs::path& dir, const std::string& event) {
  std::ifstream f(dir / "slurm.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(f, line)) n += nlohmann::json::parse(line).value("event", "") == event;
  return n;
}

std::string job_of(const fs::path& run_dir) {  // the Slurm task of a run's last start
  std::ifstream f(run_dir / "slurm.jsonl");
  std::string line, job;
  while (std::getline(f, line)) {
    const auto e = nlohmann::json::parse(line);
    if (e.value("event", "") == "start") job = e.value("job", "");
  }
  return job;
}

// The same study run locally, for the bit-for-bit comparisons.
fs::path local_twin(const fs::path& dir, long budget, int seeds, const std::string& extra_configs = "") {
  const fs::path out = dir / "local";
  const StudySpec s = write_and_load(dir / "local.yaml", study_text(out.string(), "local", budget, seeds, extra_configs));
  std::ostringstream log;
  EXPECT_EQ(run_study(s, options(), log), 0) << log.str();
  return out;
}

}  // namespace

TEST(Slurm, AStudyThroughSlurmGivesTheLocalCurvesBitForBit) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("same");
  const std::string two = "  - {name: ns, beta1: 0.99, beta2: 0.99}\n";
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", 16384, 2, two));
  std::ostringstream log;
  ASSERT_EQ(run_study(s, options(), log), 0) << log.str();
  EXPECT_NE(log.str().find("submitted job array"), std::string::npos) << log.str();
  const fs::path local = local_twin(dir, 16384, 2, two);
  for (const char* id : {"adam-s1", "adam-s2", "ns-s1", "ns-s2"}) {
    expect_same_run(dir / "out/runs" / id, local / "runs" / id);
    EXPECT_TRUE(fs::exists(dir / "out/runs" / id / "result.json")) << id;
    EXPECT_EQ(count_events(dir / "out/runs" / id, "start"), 1) << id;
  }
  fs::remove_all(dir);
}

TEST(Slurm, CancelledAndRequeuedTasksResumeFromTheirCheckpoints) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("interrupt");
  const long budget = 81920;
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", budget, 2));
  RunOptions detached = options();
  detached.detach = true;
  std::ostringstream log;
  ASSERT_EQ(run_study(s, detached, log), 0) << log.str();
  const fs::path r1 = dir / "out/runs/adam-s1", r2 = dir / "out/runs/adam-s2";
  // Interrupt both mid-run, once each holds a checkpoint: cancel the first, requeue the second.
  ASSERT_TRUE(wait_until([&] { return fs::exists(r1 / "checkpoint.bin") && fs::exists(r2 / "checkpoint.bin"); }, 120))
      << "the tasks never checkpointed";
  ASSERT_FALSE(fs::exists(r1 / "result.json") || fs::exists(r2 / "result.json"))
      << "finished before it could be interrupted: raise the budget";
  ASSERT_EQ(run_command({"scancel", job_of(r1)}).exit_code, 0);
  ASSERT_EQ(run_command({"scontrol", "requeue", job_of(r2)}).exit_code, 0);
  // Until Slurm lets go of the cancelled task (a rerun never submits a run Slurm still holds, even
  // COMPLETING) and the requeued one has checkpointed its pause.
  ASSERT_TRUE(wait_until([&] { return !slurm_run_states(s).count("adam-s1") && count_events(r2, "end") == 1; }, 60));
  // The rerun attaches to the requeued task (starting it now, not after Slurm's requeue delay) and
  // resubmits the cancelled one; both resume.
  log.str("");
  ASSERT_EQ(run_study(s, options(), log), 0) << log.str();
  EXPECT_NE(log.str().find("start adam-s1 (resume)"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("start adam-s2 (resume)"), std::string::npos) << log.str();
  for (const auto& r : {r1, r2}) {
    EXPECT_EQ(count_events(r, "start"), 2) << r;
    EXPECT_NE(kerb::util::read_file((r / "log.txt").string()).find("resumed"), std::string::npos) << r;
  }
  const fs::path local = local_twin(dir, budget, 2);
  expect_same_run(r1, local / "runs/adam-s1");
  expect_same_run(r2, local / "runs/adam-s2");
  fs::remove_all(dir);
}

TEST(Slurm, TwoSubmissionsInOneSecondEachRunTheirOwnRuns) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("twice");
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", 8192, 2));
  RunOptions detached = options();
  detached.detach = true;
  std::ostringstream log;
  // One process, well within a second: had the two arrays shared a task list, the first array's
  // task would run the second's run.
  ASSERT_EQ(run_study(select_runs(s, {"adam-s1"}), detached, log), 0) << log.str();
  ASSERT_EQ(run_study(select_runs(s, {"adam-s2"}), detached, log), 0) << log.str();
  log.str("");
  ASSERT_EQ(run_study(s, options(), log), 0) << log.str();
  EXPECT_EQ(log.str().find("submitted job array"), std::string::npos) << "the rerun submitted again:\n" << log.str();
  for (const char* id : {"adam-s1", "adam-s2"}) {
    EXPECT_EQ(count_events(dir / "out/runs" / id, "start"), 1) << id;
    EXPECT_TRUE(fs::exists(dir / "out/runs" / id / "result.json")) << id;
  }
  const fs::path local = local_twin(dir, 8192, 2);
  expect_same_run(dir / "out/runs/adam-s1", local / "runs/adam-s1");
  expect_same_run(dir / "out/runs/adam-s2", local / "runs/adam-s2");
  fs::remove_all(dir);
}

TEST(Slurm, ADriverKilledMidStudyAttachesAgainWithoutSubmittingTwice) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("driver");
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", 40960, 2));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open((dir / "driver.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1), ::dup2(fd, 2);
    ::execl(KERB_STUDY_BIN, KERB_STUDY_BIN, "run", (dir / "s.yaml").c_str(), "--ppo-train", KERB_PPO_TRAIN_BIN,
            "--no-report", nullptr);
    ::_exit(127);
  }
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "out/runs/adam-s1/slurm.jsonl"); }, 60));
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  std::ostringstream log;
  ASSERT_EQ(run_study(s, options(), log), 0) << log.str();
  std::size_t lists = 0;
  for (const auto& e : fs::directory_iterator(dir / "out/slurm")) lists += e.path().string().ends_with(".tasks.json");
  EXPECT_EQ(lists, 1u) << "the rerun submitted again:\n" << log.str();
  for (const char* id : {"adam-s1", "adam-s2"}) {
    EXPECT_EQ(count_events(dir / "out/runs" / id, "start"), 1) << id;
    EXPECT_TRUE(fs::exists(dir / "out/runs" / id / "result.json")) << id;
  }
  fs::remove_all(dir);
}

TEST(Slurm, AFailingTaskIsRecordedWithItsExitCodeAndLogTail) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("fail");
  const std::string wrapper = (dir / "ppo-train-wrapper").string();
  kerb::util::write_file_atomic(wrapper, std::string("#!/bin/sh\ncase \"$*\" in *runs/bad-*) echo 'deliberate failure' "
                                                    ">&2; exit 9;; esac\nexec ") +
                                            KERB_PPO_TRAIN_BIN + " \"$@\"\n");
  fs::permissions(wrapper, fs::perms::owner_all);
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", 8192, 1,
                                                                "  - {name: bad, clip: 0.3}\n", "slurm: {max_attempts: 2}\n"));
  RunOptions o = options();
  o.ppo_train = wrapper;
  std::ostringstream log;
  EXPECT_EQ(run_study(s, o, log), 2) << log.str();
  EXPECT_NE(log.str().find("FAILED bad-s1: exit code 9: deliberate failure"), std::string::npos) << log.str();
  EXPECT_EQ(count_events(dir / "out/runs/bad-s1", "start"), 2);  // retried up to max_attempts
  EXPECT_TRUE(fs::exists(dir / "out/runs/adam-s1/result.json"));
  const auto m = nlohmann::json::parse(kerb::util::read_file((dir / "out/manifest.json").string()));
  EXPECT_EQ(m["runs"]["bad-s1"]["status"], "failed");
  // A rerun does not submit a run that is out of attempts.
  log.str("");
  EXPECT_EQ(run_study(s, o, log), 2) << log.str();
  EXPECT_EQ(log.str().find("submitted job array"), std::string::npos) << log.str();
  fs::remove_all(dir);
}

TEST(Slurm, NoSbatchOrNoControllerIsAClearErrorAndWritesNothing) {
  const fs::path dir = fresh_dir("absent");
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", 8192, 1));
  const std::string path_before = std::getenv("PATH") ? std::getenv("PATH") : "";
  auto error_with_path = [&](const std::string& path) {
    ::setenv("PATH", path.c_str(), 1);
    std::string what = "no error";
    try {
      std::ostringstream log;
      run_study(s, options(), log);
    } catch (const std::exception& e) {
      what = e.what();
    }
    ::setenv("PATH", path_before.c_str(), 1);
    return what;
  };
  // No Slurm tools at all.
  fs::create_directories(dir / "bin-empty");
  EXPECT_NE(error_with_path((dir / "bin-empty").string()).find("'sbatch' is not on PATH"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
  // The tools, but a controller that is down.
  const fs::path bin = dir / "bin-down";
  fs::create_directories(bin);
  for (const char* tool : {"sbatch", "squeue"})
    kerb::util::write_file_atomic((bin / tool).string(), "#!/bin/sh\necho 'slurm 22.05.8'\n");
  kerb::util::write_file_atomic((bin / "scontrol").string(),
                               "#!/bin/sh\n[ \"$1\" = --version ] && { echo 'slurm 22.05.8'; exit 0; }\n"
                               "echo 'Slurmctld(primary) at vm is DOWN'; exit 1\n");
  for (const char* tool : {"sbatch", "squeue", "scontrol"}) fs::permissions(bin / tool, fs::perms::owner_all);
  const std::string down = error_with_path(bin.string() + ":/usr/bin:/bin");
  EXPECT_NE(down.find("the Slurm controller does not answer"), std::string::npos) << down;
  EXPECT_NE(down.find("DOWN"), std::string::npos) << down;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// What Slurm does before a time limit (--signal=B:USR1@signal_s), sent by hand: the task passes
// SIGUSR1 to ppo-train, which checkpoints at the end of its update and exits 75; the task requeues
// itself, and the requeued task resumes to the uninterrupted curve.
TEST(Slurm, SigusrOneBeforeTheTimeLimitCheckpointsAndRequeues) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("usr1");
  const long budget = 81920;
  const StudySpec s = write_and_load(dir / "s.yaml", study_text((dir / "out").string(), "slurm", budget, 1));
  RunOptions detached = options();
  detached.detach = true;
  std::ostringstream log;
  ASSERT_EQ(run_study(s, detached, log), 0) << log.str();
  const fs::path r = dir / "out/runs/adam-s1";
  std::ostringstream status;
  print_status(s, status);  // what `study status` says while Slurm holds the task
  EXPECT_TRUE(status.str().find("adam-s1: RUNNING") != std::string::npos ||
              status.str().find("adam-s1: PENDING") != std::string::npos)
      << status.str();
  ASSERT_TRUE(wait_until([&] { return fs::exists(r / "checkpoint.bin"); }, 120));
  ASSERT_FALSE(fs::exists(r / "result.json")) << "finished before the signal: raise the budget";
  ASSERT_EQ(run_command({"scancel", "--batch", "--signal=USR1", job_of(r)}).exit_code, 0);
  ASSERT_TRUE(wait_until([&] { return count_events(r, "end") == 1; }, 60));
  const auto end = [&] {
    std::ifstream f(r / "slurm.jsonl");
    std::string line, last;
    while (std::getline(f, line)) last = line;
    return nlohmann::json::parse(last);
  }();
  EXPECT_EQ(end["status"], "paused");
  EXPECT_EQ(end["signal"], "USR1");
  EXPECT_EQ(end["exit_code"], 75);
  EXPECT_TRUE(slurm_run_states(s).count("adam-s1")) << "the task did not requeue itself";
  log.str("");
  ASSERT_EQ(run_study(s, options(), log), 0) << log.str();
  EXPECT_NE(log.str().find("start adam-s1 (resume)"), std::string::npos) << log.str();
  expect_same_run(r, local_twin(dir, budget, 1) / "runs/adam-s1");
  fs::remove_all(dir);
}

// study tune on Slurm: each point's seeds go out as one array and the search waits for it; the
// trials are the local search's, and a rerun resumes from trials.csv without submitting anything.
TEST(Slurm, TuneSendsEachPointAsAnArrayAndResumesFromTrials) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("tune");
  auto text = [&](const std::string& backend) {
    return "name: tiny_tune\nbase: {env: pendulum, num_envs: 2, rollout_steps: 256, epochs: 1, minibatches: 2, "
           "beta1: 0.9}\nsearch:\n  lr: {min: 1e-4, max: 1e-2, scale: log}\nalgorithm: LN_SBPLX\nmax_evals: 3\n"
           "seeds: [1, 2]\nfresh_seeds: [9]\nbudget: 2048\neval: {every: 1024, episodes: 1}\nworkers: 2\nthreads: 1\n"
           "collapse: {threshold: -1300, floor: -1500}\nbootstrap: {reps: 200}\nbackend: " +
           backend + "\nout: " + (dir / backend).string() + "\n";
  };
  for (const char* b : {"slurm", "local"}) {
    kerb::util::write_file_atomic((dir / (std::string(b) + ".yaml")).string(), text(b));
    std::ostringstream log;
    ASSERT_EQ(run_tune(load_tune((dir / (std::string(b) + ".yaml")).string()), KERB_PPO_TRAIN_BIN, log, KERB_STUDY_BIN), 0)
        << log.str();
  }
  EXPECT_EQ(kerb::util::read_file((dir / "slurm/trials.csv").string()), kerb::util::read_file((dir / "local/trials.csv").string()));
  EXPECT_TRUE(fs::exists(dir / "slurm/trials/trial-000/slurm"));
  const auto lists = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir / "slurm")) n += e.path().string().ends_with(".tasks.json");
    return n;
  };
  const std::size_t before = lists();
  std::ostringstream log;
  ASSERT_EQ(run_tune(load_tune((dir / "slurm.yaml").string()), KERB_PPO_TRAIN_BIN, log, KERB_STUDY_BIN), 0) << log.str();
  EXPECT_EQ(lists(), before) << log.str();
  fs::remove_all(dir);
}
