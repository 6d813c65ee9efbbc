// The harness end to end with real ppo-train processes on tiny Pendulum runs: a failing run is
// recorded and the study goes on; a study killed with SIGKILL resumes without redoing finished
// runs and without corrupt files; a changed config is detected.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "studies/binned.h"
#include "studies/report.h"
#include "studies/runner.h"

namespace fs = std::filesystem;
using namespace kerb::studies;

namespace {

std::string tiny_study(const std::string& out, long budget, int seeds, const std::string& extra_config = "") {
  return "name: tiny\nbase: {env: pendulum, lr_schedule: constant, num_envs: 4, rollout_steps: 256, epochs: 2, "
         "minibatches: 4, checkpoint_every: 4096}\nconfigs:\n  - {name: adam, beta1: 0.9, beta2: 0.999}\n" +
         extra_config + "seeds: " + std::to_string(seeds) + "\nbudget: " + std::to_string(budget) +
         "\neval: {every: 4096, episodes: 2}\nworkers: 1\nthreads: 1\nout: " + out +
         "\ncollapse: {threshold: -1300, floor: -1500}\nbootstrap: {reps: 200}\n";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kerb_study_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

StudySpec write_and_load(const fs::path& dir, const std::string& text) {
  kerb::util::write_file_atomic((dir / "tiny.yaml").string(), text);
  return load_study((dir / "tiny.yaml").string());
}

nlohmann::json manifest(const StudySpec& s) { return nlohmann::json::parse(kerb::util::read_file(s.out + "/manifest.json")); }

// A ppo-train for the study that runs the shell lines `before` first, then the real ppo-train.
std::string ppo_train_wrapper(const fs::path& dir, const std::string& before) {
  const std::string path = (dir / "ppo-train-wrapper").string();
  kerb::util::write_file_atomic(path, "#!/bin/sh\n" + before + "\nexec " + KERB_PPO_TRAIN_BIN + " \"$@\"\n");
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

}  // namespace

TEST(StudyRunner, FailedRunIsRecordedAndTheStudyGoesOn) {
  const fs::path dir = fresh_dir("fail");
  // A wrapper that breaks the runs of config "bad" and passes the rest to the real ppo-train.
  const std::string wrapper =
      ppo_train_wrapper(dir, "case \"$*\" in *runs/bad-*) echo 'deliberate failure' >&2; exit 9;; esac");
  const StudySpec s = write_and_load(dir, tiny_study((dir / "out").string(), 8192, 1, "  - {name: bad, clip: 0.3}\n"));
  std::ostringstream log;
  RunOptions opt;
  opt.ppo_train = wrapper;
  EXPECT_EQ(run_study(s, opt, log), 2) << log.str();
  const auto m = manifest(s);
  EXPECT_EQ(m["runs"]["adam-s1"]["status"], "done");
  EXPECT_EQ(m["runs"]["bad-s1"]["status"], "failed");
  EXPECT_EQ(m["runs"]["bad-s1"]["exit_code"], 9);
  EXPECT_NE(m["runs"]["bad-s1"]["message"].get<std::string>().find("deliberate failure"), std::string::npos);
  EXPECT_NE(log.str().find("FAILED bad-s1"), std::string::npos);
  EXPECT_TRUE(fs::exists(s.out + "/summary.md"));  // the report covers the run that finished
  fs::remove_all(dir);
}

TEST(StudyRunner, SigkillThenRerunResumesWithoutRedoingFinishedRuns) {
  const fs::path dir = fresh_dir("kill");
  const StudySpec s = write_and_load(dir, tiny_study((dir / "out").string(), 40960, 3));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open((dir / "first.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(KERB_STUDY_BIN, KERB_STUDY_BIN, "run", (dir / "tiny.yaml").c_str(), "--ppo-train", KERB_PPO_TRAIN_BIN,
            "--no-report", nullptr);
    ::_exit(127);
  }
  // Kill it once the first run has finished and the second has a checkpoint.
  const std::string first = s.out + "/runs/adam-s1/result.json", second = s.out + "/runs/adam-s2/checkpoint.bin";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (!(fs::exists(first) && fs::exists(second)) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(first) && fs::exists(second)) << "the study never got that far";
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFSIGNALED(st));
  const std::string result_before = kerb::util::read_file(first);
  const auto mtime_before = fs::last_write_time(first);
  ASSERT_NO_THROW(manifest(s));  // written atomically: never half a file

  std::ostringstream log;
  RunOptions opt;
  opt.ppo_train = KERB_PPO_TRAIN_BIN;
  // The orphaned ppo-train got SIGTERM from the kernel; give it a moment to go.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(run_study(s, opt, log), 0) << log.str();
  EXPECT_EQ(kerb::util::read_file(first), result_before);
  EXPECT_EQ(fs::last_write_time(first), mtime_before);
  EXPECT_EQ(log.str().find("start adam-s1"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("start adam-s2 (resume)"), std::string::npos) << log.str();
  const auto m = manifest(s);
  EXPECT_EQ(m["runs"]["adam-s1"]["attempts"], 1);
  EXPECT_EQ(m["runs"]["adam-s2"]["attempts"], 2);
  for (const char* id : {"adam-s1", "adam-s2", "adam-s3"}) {
    EXPECT_EQ(m["runs"][id]["status"], "done") << id;
    const auto curve = load_run_curve(s.out + "/runs/" + id, s.collapse);
    EXPECT_EQ(curve.values.size(), 10u) << id;  // one evaluation per 4096 steps, none lost or doubled
  }
  const StudyReport rep = build_report(s);
  EXPECT_EQ(rep.runs.size(), 3u);
  EXPECT_EQ(rep.unfinished, 0);

  // A key Kerb added after a run was written is missing from its study.yaml; at its default it is
  // no change (the rerun finds every run finished), while any other difference is.
  for (const auto& e : fs::directory_iterator(s.out + "/runs")) {
    if (!e.is_directory()) continue;
    const std::string path = (e.path() / "study.yaml").string();
    std::string y = kerb::util::read_file(path);
    const auto at = y.find("beta_action: mean\n");
    ASSERT_NE(at, std::string::npos) << path;
    kerb::util::write_file_atomic(path, y.erase(at, std::string("beta_action: mean\n").size()));
  }
  EXPECT_NO_THROW(run_study(s, opt, log));

  // Editing the study so that the runs' config changes is detected, not silently mixed.
  std::string text = tiny_study((dir / "out").string(), 40960, 3);
  text.replace(text.find("beta2: 0.999"), 12, "beta2: 0.99");
  const StudySpec edited = write_and_load(dir, text);
  try {
    run_study(edited, opt, log);
    FAIL() << "a changed config was not detected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("adam-s1: beta2: 0.999 -> 0.99"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--restart-changed"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(StudyRunner, AFreshRestartCountsOnlyItsOwnWallTime) {
  const fs::path dir = fresh_dir("restart");
  // The first attempt spends a second and fails before any checkpoint; the second trains from step 0.
  const std::string marker = (dir / "failed_once").string();
  const std::string wrapper =
      ppo_train_wrapper(dir, "[ -f " + marker + " ] || { touch " + marker + "; sleep 1; exit 9; }");
  const StudySpec s = write_and_load(dir, tiny_study((dir / "out").string(), 8192, 1));
  std::ostringstream log;
  RunOptions opt;
  opt.ppo_train = wrapper;
  opt.report = false;
  ASSERT_EQ(run_study(s, opt, log), 2) << log.str();
  ASSERT_EQ(manifest(s)["runs"]["adam-s1"]["status"], "failed");
  std::ostringstream second_log;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_study(s, opt, second_log), 0) << second_log.str();
  const double second_call = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(second_log.str().find("start adam-s1 (fresh)"), std::string::npos) << second_log.str();
  const auto m = manifest(s);
  EXPECT_EQ(m["runs"]["adam-s1"]["attempts"], 2);  // both launches are on record
  EXPECT_LE(m["runs"]["adam-s1"]["wall_s"].get<double>(), second_call);
  const auto result = nlohmann::json::parse(kerb::util::read_file(s.out + "/runs/adam-s1/result.json"));
  EXPECT_EQ(result["wall_s"], m["runs"]["adam-s1"]["wall_s"]);
  fs::remove_all(dir);
}

// --only runs the chosen runs and leaves the others untouched; the report still covers the study.
TEST(StudyRunner, OnlyRunsTheChosenRunsAndReportsTheWholeStudy) {
  const fs::path dir = fresh_dir("only");
  const StudySpec s = write_and_load(dir, tiny_study((dir / "out").string(), 8192, 2, "  - {name: b, clip: 0.3}\n"));
  std::ostringstream log;
  RunOptions opt;
  opt.ppo_train = KERB_PPO_TRAIN_BIN;
  opt.report = false;
  ASSERT_EQ(run_study(select_runs(s, {"adam-s2"}), opt, log), 0) << log.str();
  EXPECT_NE(log.str().find("1 of its 4 runs (--only); 0 finished, 1 to run"), std::string::npos) << log.str();
  EXPECT_TRUE(fs::exists(s.out + "/runs/adam-s2/result.json"));
  for (const char* id : {"adam-s1", "b-s1", "b-s2"}) EXPECT_FALSE(fs::exists(s.out + "/runs/" + id)) << id;

  const std::string cmd = std::string(KERB_STUDY_BIN) + " run " + (dir / "tiny.yaml").string() + " --ppo-train " +
                          KERB_PPO_TRAIN_BIN + " --only b > " + (dir / "second.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << kerb::util::read_file((dir / "second.log").string());
  const auto m = manifest(s);
  for (const char* id : {"adam-s2", "b-s1", "b-s2"}) EXPECT_EQ(m["runs"][id]["status"], "done") << id;
  EXPECT_FALSE(m["runs"].contains("adam-s1"));  // not chosen, so neither run nor recorded
  EXPECT_FALSE(fs::exists(s.out + "/runs/adam-s1"));
  const StudyReport rep = build_report(s);
  EXPECT_EQ(rep.runs.size(), 3u);  // adam-s2 from the first call is in the second call's report
  EXPECT_NE(kerb::util::read_file(s.out + "/runs.csv").find("adam-s2"), std::string::npos);

  const std::string bad = std::string(KERB_STUDY_BIN) + " run " + (dir / "tiny.yaml").string() + " --only adam-s5 > " +
                          (dir / "bad.log").string() + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(kerb::util::read_file((dir / "bad.log").string()).find("'adam-s5' is neither a config nor a run"),
            std::string::npos);
  fs::remove_all(dir);
}

// One study, two learners: PPO and DQN on CarRacing's five actions, each run by its own program,
// reported with the same statistics.
TEST(StudyRunner, PpoAndDqnRunsInOneStudy) {
  const fs::path dir = fresh_dir("mixed");
  const std::string text =
      "name: mixed\nbase: {cnn_width: 0.25, hidden: 32, num_envs: 2, checkpoint_every: 400}\nconfigs:\n"
      "  - {name: ppo, continuous: false, rollout_steps: 100, epochs: 1}\n"
      "  - {name: dqn, learner: dqn, buffer_size: 2000, learning_starts: 200, no_progress_steps: 40}\n"
      "seeds: 1\nbudget: 800\neval: {every: 400, episodes: 1}\nworkers: 2\nthreads: 1\nout: " +
      (dir / "out").string() + "\ncollapse: {threshold: 500, floor: -100}\nbootstrap: {reps: 200}\n";
  const StudySpec s = write_and_load(dir, text);
  std::ostringstream log;
  RunOptions opt;
  opt.ppo_train = KERB_PPO_TRAIN_BIN;
  opt.dqn_train = KERB_DQN_TRAIN_BIN;
  ASSERT_EQ(run_study(s, opt, log), 0) << log.str();
  const auto m = manifest(s);
  for (const char* id : {"ppo-s1", "dqn-s1"}) EXPECT_EQ(m["runs"][id]["status"], "done") << id;
  EXPECT_NE(kerb::util::read_file(s.out + "/runs/dqn-s1/log.txt").find("dqn-train:"), std::string::npos);
  EXPECT_NE(kerb::util::read_file(s.out + "/runs/dqn-s1/study.yaml").find("buffer_size: 2000"), std::string::npos);
  const StudyReport rep = build_report(s);
  EXPECT_EQ(rep.runs.size(), 2u);
  EXPECT_EQ(rep.unfinished, 0);
  EXPECT_NE(kerb::util::read_file(s.out + "/summary.md").find("dqn"), std::string::npos);
  // Without dqn-train, the study stops before any run, naming the flag.
  opt.dqn_train = (dir / "nowhere").string();
  try {
    run_study(s, opt, log);
    FAIL() << "a missing dqn-train was not noticed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--dqn-train"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(StudyReport, BinnedTrainingCurvesDiagnosticsAndPairwiseComparisons) {
  const fs::path dir = fresh_dir("binned");
  std::string text = tiny_study((dir / "out").string(), 16384, 2, "  - {name: ns, beta1: 0.99, beta2: 0.99}\n");
  text += "train_bin: 4096\n";
  const StudySpec s = write_and_load(dir, text);
  std::ostringstream log;
  RunOptions opt;
  opt.ppo_train = KERB_PPO_TRAIN_BIN;
  ASSERT_EQ(run_study(s, opt, log), 0) << log.str();
  const StudyReport rep = build_report(s);
  ASSERT_EQ(rep.runs.size(), 4u);
  for (const auto& r : rep.runs) {
    ASSERT_EQ(r.train_binned.size(), 4u) << r.id;
    ASSERT_EQ(r.diag_binned.size(), plasticity_diagnostics().size());
    for (const auto& d : r.diag_binned)
      for (double v : d) EXPECT_TRUE(std::isfinite(v)) << r.id;  // every update logged every diagnostic
  }
  // Bin 0 is the mean return of the episodes that ended within the first 4096 steps.
  const auto& r0 = rep.runs[0];
  std::ifstream ep(s.out + "/runs/" + r0.id + "/episodes.csv");
  std::string line;
  std::getline(ep, line);
  double sum = 0;
  int n = 0;
  while (std::getline(ep, line)) {
    std::stringstream ss(line);
    std::string update, step, env, ret;
    std::getline(ss, update, ','), std::getline(ss, step, ','), std::getline(ss, env, ','), std::getline(ss, ret, ',');
    if (std::stol(step) <= 4096) sum += std::stod(ret), ++n;
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(r0.train_binned[0], sum / n, 1e-3);
  const std::string md = kerb::util::read_file(s.out + "/summary.md");
  for (const char* part : {"## Training-episode returns per 4096 steps", "## Plasticity diagnostics",
                           "### P(improvement) between configs", "| adam | - |", "diag_dead_frac.png"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
  for (const char* f : {"train_curves.png", "train_curves.csv", "diagnostics.csv", "diag_dead_frac.png",
                        "diag_approx_rank.png", "diag_weight_change.png"})
    EXPECT_TRUE(fs::exists(s.out + "/" + f)) << f;
  // A finished run's logs may be kept gzipped: the report reads FILE.gz where FILE is gone.
  const std::string run0 = s.out + "/runs/" + r0.id;
  ASSERT_EQ(std::system(("gzip -f " + run0 + "/episodes.csv " + run0 + "/updates.csv").c_str()), 0);
  ASSERT_FALSE(fs::exists(run0 + "/episodes.csv"));
  const StudyReport again = build_report(s);
  ASSERT_EQ(again.runs.size(), 4u);
  EXPECT_EQ(again.runs[0].train_binned, r0.train_binned);
  EXPECT_EQ(again.runs[0].diag_binned, r0.diag_binned);
  EXPECT_EQ(again.runs[0].max_step_over_lr, r0.max_step_over_lr);
  fs::remove_all(dir);
}
