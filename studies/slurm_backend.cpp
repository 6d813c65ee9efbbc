#include "studies/slurm_backend.h"

#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "ppo/trainer.h"
#include "studies/manifest.h"
#include "studies/report.h"
#include "studies/slurm.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace kerb::studies {
namespace {

using Clock = std::chrono::steady_clock;

// What one array's indices map to, written before sbatch so that a driver killed right after
// submitting still finds its tasks (squeue gives each task's token, the token names this file).
struct TaskList {
  std::string ppo_train;
  bool passive_omp = false;
  struct Entry {
    std::string id, config, dir;
    std::uint64_t seed = 0;
    std::string train;  // the run's training program (ppo-train or dqn-train)
  };
  std::vector<Entry> runs;
};

std::string task_list_path(const std::string& out, const std::string& token) {
  return out + "/slurm/" + token + ".tasks.json";
}

void write_task_list(const std::string& path, const TaskList& t) {
  json j{{"ppo_train", t.ppo_train}, {"passive_omp", t.passive_omp}, {"runs", json::array()}};
  for (const auto& r : t.runs)
    j["runs"].push_back({{"id", r.id}, {"config", r.config}, {"seed", r.seed}, {"dir", r.dir}, {"train", r.train}});
  util::write_file_atomic(path, j.dump(1) + "\n");
}

TaskList read_task_list(const std::string& path) {
  TaskList t;
  try {
    const json j = json::parse(util::read_file(path));
    t.ppo_train = j.at("ppo_train").get<std::string>();
    t.passive_omp = j.at("passive_omp").get<bool>();
    for (const auto& r : j.at("runs"))  // a list from before per-run programs: every run is ppo-train's
      t.runs.push_back({r.at("id").get<std::string>(), r.at("config").get<std::string>(), r.at("dir").get<std::string>(),
                        r.at("seed").get<std::uint64_t>(), r.value("train", t.ppo_train)});
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not a task list this study wrote (" + e.what() + ")");
  }
  return t;
}

// runs/<id>/slurm.jsonl: a line per task start and end.
void append_event(const std::string& dir, const json& e) {
  std::ofstream f(dir + "/slurm.jsonl", std::ios::app);
  f << e.dump() << "\n";
  if (!f) throw std::runtime_error("cannot append to '" + dir + "/slurm.jsonl' (disk full?)");
}

struct History {
  int starts = 0, failures = 0;
  double wall_s = 0;
  std::string last = "none";  // none | start | done | diverged | paused | failed
  std::string message;
  bool last_start_resumed = false;
};

History read_history(const std::string& dir) {
  History h;
  std::ifstream f(dir + "/slurm.jsonl");
  std::string line;
  while (std::getline(f, line)) {
    json e;
    try {
      e = json::parse(line);
    } catch (const json::exception&) {
      continue;  // a line cut by a kill
    }
    const std::string ev = e.value("event", "");
    if (ev == "start") {
      ++h.starts;
      h.last = "start";
      h.last_start_resumed = e.value("resume", false);
    } else if (ev == "end") {
      h.last = e.value("status", "failed");
      h.wall_s += e.value("wall_s", 0.0);
      if (h.last == "failed") ++h.failures, h.message = e.value("message", "");
    }
  }
  return h;
}

std::string quote(const std::string& s) {
  if (s.find('\'') != std::string::npos)
    throw std::invalid_argument("the Slurm backend cannot pass a path with a single quote: " + s);
  return "'" + s + "'";
}

// Run id -> its Slurm task, for the study's tasks squeue knows.
std::map<std::string, SlurmTask> active_runs(const StudySpec& spec) {
  std::map<std::string, SlurmTask> out;
  std::map<std::string, TaskList> lists;
  for (const auto& t : squeue_tasks(slurm_job_name(spec))) {
    if (t.comment.empty()) continue;
    auto it = lists.find(t.comment);
    if (it == lists.end()) {
      const std::string p = task_list_path(spec.out, t.comment);
      if (!fs::exists(p)) continue;  // a job of the same name from another directory's study
      it = lists.emplace(t.comment, read_task_list(p)).first;
    }
    if (t.index >= 0 && std::size_t(t.index) < it->second.runs.size()) out[it->second.runs[t.index].id] = t;
  }
  return out;
}

volatile std::sig_atomic_t g_stop = 0;
volatile pid_t g_child = 0;
volatile std::sig_atomic_t g_signal = 0;

}  // namespace

std::string claim_submission_token(const std::string& out) {
  std::string stamp = now_utc();
  stamp.erase(std::remove_if(stamp.begin(), stamp.end(), [](char c) { return c == '-' || c == ':'; }), stamp.end());
  fs::create_directories(out + "/slurm");
  for (int n = 0;; ++n) {
    const std::string tok = n == 0 ? fmt::format("{}-{}", stamp, ::getpid()) : fmt::format("{}-{}-{}", stamp, ::getpid(), n);
    const std::string path = task_list_path(out, tok);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      ::close(fd);
      return tok;
    }
    if (errno != EEXIST)
      throw std::runtime_error(fmt::format("cannot create {}: {} (is the study's out directory writable?)", path,
                                           std::strerror(errno)));
  }
}

std::string slurm_job_name(const StudySpec& spec) {
  return "kerb-" + spec.name + "-" + hash_text(fs::weakly_canonical(fs::absolute(spec.out)).string()).substr(0, 8);
}

std::map<std::string, std::string> slurm_run_states(const StudySpec& spec) {
  std::map<std::string, std::string> out;
  for (const auto& [id, t] : active_runs(spec)) out[id] = t.state;
  return out;
}

void print_slurm_status(const StudySpec& spec, std::ostream& out) {
  std::map<std::string, std::string> states;
  try {
    check_slurm();
    states = slurm_run_states(spec);
  } catch (const std::exception& e) {
    out << "slurm: " << e.what() << "\n";
  }
  int running = 0;
  for (const auto& [id, st] : states) running += st == "RUNNING";
  out << fmt::format("slurm (job name {}): {} running, {} pending\n", slurm_job_name(spec), running,
                     states.size() - running);
  for (const auto& run : spec.runs) {
    const std::string dir = run_dir(spec, run);
    const auto it = states.find(run.id);
    const History h = read_history(dir);
    if (it != states.end())
      out << fmt::format("  {}: {} (attempt {})\n", run.id, it->second, h.starts + (it->second == "PENDING"));
    else if (h.last == "failed" && !fs::exists(dir + "/result.json"))
      out << fmt::format("  {}: failed {}x{}: {}\n", run.id, h.failures,
                         h.failures >= spec.slurm.max_attempts ? " (out of attempts)" : "", h.message);
  }
}

int run_study_slurm(const StudySpec& spec, const RunOptions& opt, std::ostream& log) {
  check_slurm();  // before anything is written
  if (opt.study_bin.empty() || !fs::exists(opt.study_bin))
    throw std::invalid_argument("the Slurm backend needs the `study` binary its tasks run; not found at '" +
                                opt.study_bin + "'");
  PreparedStudy prep = prepare_study(spec, opt, log);
  Manifest& m = prep.m;
  auto save = [&] {
    m.updated = now_utc();
    save_manifest(manifest_path(spec), m);
  };
  fs::create_directories(spec.out + "/slurm");
  const std::string name = slurm_job_name(spec);
  int done_before = 0;
  for (const auto& st : prep.states) done_before += finished(st.status);
  log << fmt::format("study {}: {}; {} finished; backend slurm (job name {}), {} at a time ({} threads each) -> {}\n",
                     spec.name, describe_runs(spec), done_before, name, spec.workers, spec.threads, spec.out);

  // The runs Slurm held at the last poll. A submitted run joins at once: a task can start and end
  // between two polls, and its end must still be read.
  std::set<std::string> was_active;

  // Submits every run that is not finished, not in Slurm and not out of attempts; with
  // failures_only, only runs whose last attempt failed (a cancelled run waits for a rerun).
  auto submit = [&](bool failures_only) -> std::size_t {
    const auto active = active_runs(spec);
    TaskList list;
    list.ppo_train = fs::absolute(opt.ppo_train).string();
    list.passive_omp = spec.workers > 1;
    std::vector<const StudyRun*> todo;
    for (const auto seed : spec.seeds)
      for (const auto& st : scan_runs(spec)) {
        if (st.run->seed != seed || finished(st.status) || active.count(st.run->id)) continue;
        const std::string dir = fs::absolute(run_dir(spec, *st.run)).string();
        const History h = read_history(dir);
        if (h.failures >= spec.slurm.max_attempts || (failures_only && h.last != "failed")) continue;
        todo.push_back(st.run);
        list.runs.push_back({st.run->id, st.run->config, dir, st.run->seed,
                             fs::absolute(train_program(opt, *st.run)).string()});
      }
    if (todo.empty()) return 0;
    for (const auto* run : todo) {
      const std::string dir = run_dir(spec, *run);
      fs::create_directories(dir);
      util::write_file_atomic(dir + "/study.yaml", ppo::to_yaml(run->cfg));
    }
    const std::string tok = claim_submission_token(spec.out);
    const std::string out_abs = fs::absolute(spec.out).string();
    write_task_list(task_list_path(spec.out, tok), list);
    std::vector<std::string> args{"--job-name=" + name,
                                  "--comment=" + tok,
                                  fmt::format("--array=0-{}%{}", todo.size() - 1, spec.workers),
                                  "--requeue",
                                  fmt::format("--signal=B:USR1@{}", spec.slurm.signal_s),
                                  fmt::format("--cpus-per-task={}", spec.slurm.cpus_per_task > 0 ? spec.slurm.cpus_per_task
                                                                                                 : spec.threads),
                                  "--output=" + out_abs + "/slurm/" + tok + "_%a.out",
                                  "--open-mode=append"};
    if (!spec.slurm.partition.empty()) args.push_back("--partition=" + spec.slurm.partition);
    if (!spec.slurm.time.empty()) args.push_back("--time=" + spec.slurm.time);
    if (!spec.slurm.mem.empty()) args.push_back("--mem=" + spec.slurm.mem);
    if (!spec.slurm.account.empty()) args.push_back("--account=" + spec.slurm.account);
    if (!spec.slurm.qos.empty()) args.push_back("--qos=" + spec.slurm.qos);
    args.insert(args.end(), spec.slurm.sbatch_args.begin(), spec.slurm.sbatch_args.end());
    args.push_back("--wrap=exec " + quote(fs::absolute(opt.study_bin).string()) + " task " +
                   quote(fs::absolute(task_list_path(spec.out, tok)).string()));
    const std::string job = sbatch(args);
    for (std::size_t i = 0; i < todo.size(); ++i) {
      auto& r = m.runs[todo[i]->id];
      r.status = RunStatus::kPending;
      r.message = fmt::format("slurm {}_{}", job, i);
      was_active.insert(todo[i]->id);
    }
    save();
    log << fmt::format("study: submitted job array {} ({} tasks, {} at a time)\n", job, todo.size(), spec.workers);
    return todo.size();
  };

  std::map<std::string, int> seen_starts;  // run id -> starts already announced (or made before this driver)
  for (const auto& run : spec.runs) seen_starts[run.id] = read_history(run_dir(spec, run)).starts;
  const std::size_t submitted = submit(false);
  if (opt.detach) {
    log << fmt::format("study: detached; `study status {}` shows progress, `study run {}` attaches again, "
                       "`scancel --name={}` stops the study's tasks\n",
                       spec.path, spec.path, name);
    return 0;
  }
  if (submitted == 0 && active_runs(spec).empty())
    log << "study: nothing to submit (every run is finished or out of attempts)\n";

  g_stop = 0;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  const auto t0 = Clock::now();
  auto last_progress = t0;
  for (const auto& [id, t] : active_runs(spec)) was_active.insert(id);
  std::map<std::string, Clock::time_point> delayed;  // requeued tasks Slurm holds back, since when
  const long total_steps = long(spec.runs.size()) * spec.budget;
  long steps_last = 0, steps_done_here = 0;
  for (const auto& st : scan_runs(spec)) steps_last += finished(st.status) ? spec.budget : st.step;
  while (true) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    const auto active = active_runs(spec);
    // Slurm holds a requeued task back 120 s. Start it sooner, but not within the second of its
    // requeue: a credential made in that second counts as revoked, and the task dies unstarted.
    for (const auto& [id, t] : active) {
      if (t.state != "PENDING" || t.reason != "BeginTime") {
        delayed.erase(id);
        continue;
      }
      const auto [it, fresh] = delayed.emplace(id, Clock::now());
      if (!fresh && Clock::now() - it->second > std::chrono::seconds(3)) start_now(t.id()), delayed.erase(it);
    }
    for (const auto& run : spec.runs) {
      // Only a run Slurm holds, or held at the last poll, can have a new start or end to report.
      if (!active.count(run.id) && !was_active.count(run.id)) continue;
      const std::string dir = run_dir(spec, run);
      const History h = read_history(dir);
      // A start is announced even when the task has already ended by this poll (a short resume).
      if (h.starts > seen_starts[run.id]) {
        seen_starts[run.id] = h.starts;
        if (h.last == "start") m.runs[run.id].status = RunStatus::kRunning;
        m.runs[run.id].attempts = h.starts;
        save();
        log << fmt::format("study: start {} ({}) [slurm {}]\n", run.id, h.last_start_resumed ? "resume" : "fresh",
                           active.count(run.id) ? active.at(run.id).id() : std::string("-"));
      }
      if (was_active.count(run.id) && !active.count(run.id)) {
        auto& r = m.runs[run.id];
        r.wall_s = h.wall_s;
        r.attempts = h.starts;
        r.ended = now_utc();
        if (h.last == "done" || h.last == "diverged") {
          r.status = h.last == "done" ? RunStatus::kDone : RunStatus::kDiverged;
          log << fmt::format("study: {} {} in {}\n", h.last, run.id, fmt_duration(h.wall_s));
        } else if (h.last == "failed") {
          r.status = RunStatus::kFailed;
          r.message = h.message;
          log << fmt::format("study: FAILED {}: {} (log: {}/log.txt)\n", run.id, h.message, dir);
        } else {
          r.status = RunStatus::kPending;
          r.message = "left Slurm unfinished (cancelled?); rerun to continue from its checkpoint";
          log << fmt::format("study: {} left Slurm unfinished ({}); a rerun continues it\n", run.id, h.last);
        }
        save();
      }
    }
    was_active.clear();
    for (const auto& [id, t] : active) was_active.insert(id);
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() >= opt.progress_every_s) {
      last_progress = now;
      long steps = 0;
      int done = 0, running = 0;
      for (const auto& st : scan_runs(spec)) steps += finished(st.status) ? spec.budget : st.step, done += finished(st.status);
      for (const auto& [id, t] : active) running += t.state == "RUNNING";
      steps_done_here += std::max(0L, steps - steps_last);
      steps_last = steps;
      const double rate = steps_done_here / std::max(1e-9, std::chrono::duration<double>(now - t0).count());
      log << fmt::format("study: {}/{} runs finished, {} running, {} pending in Slurm; {:.0f} agent steps/s; {:.1f}% "
                         "of steps; ETA {}\n",
                         done, spec.runs.size(), running, active.size() - running, rate,
                         100.0 * steps / double(total_steps), fmt_duration((total_steps - steps) / rate));
    }
    if (g_stop) {
      log << fmt::format("study: stopped watching; {} tasks stay in Slurm (`scancel --name={}` stops them); rerun "
                         "`study run {}` to attach\n",
                         active.size(), name, spec.path);
      return 130;
    }
    if (active.empty() && submit(true) == 0) break;
  }
  int done = 0, failed = 0, unfinished = 0;
  for (const auto& st : scan_runs(spec)) {
    if (finished(st.status)) {
      ++done;
      continue;
    }
    read_history(run_dir(spec, *st.run)).last == "failed" ? ++failed : ++unfinished;
  }
  log << fmt::format("study {}: {}/{} runs finished, {} failed, {} unfinished\n", spec.name, done, spec.runs.size(),
                     failed, unfinished);
  if (opt.report && done > 0) write_report(spec, log);
  return failed || unfinished ? 2 : 0;
}

int run_task(const std::string& tasks_file, int index, std::ostream& log) {
  const TaskList list = read_task_list(tasks_file);
  if (index < 0) {
    const char* e = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!e) throw std::invalid_argument("study task: no index given and SLURM_ARRAY_TASK_ID is not set");
    index = std::atoi(e);
  }
  if (index < 0 || std::size_t(index) >= list.runs.size())
    throw std::invalid_argument(fmt::format("study task: index {} is outside {} ({} runs)", index, tasks_file,
                                            list.runs.size()));
  const auto& entry = list.runs[std::size_t(index)];
  const std::string& dir = entry.dir;
  if (fs::exists(dir + "/result.json")) {  // a requeue of a task that had finished: nothing to redo
    log << fmt::format("study task: {} is already finished ({}/result.json)\n", entry.id, dir);
    return 0;
  }
  const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* job_id = std::getenv("SLURM_JOB_ID");
  const std::string job = array ? fmt::format("{}_{}", array, index) : (job_id ? job_id : "local");
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  const bool resume = fs::exists(dir + "/checkpoint.bin");
  append_event(dir, {{"event", "start"}, {"job", job}, {"host", host}, {"time", now_utc()}, {"resume", resume}});

  // SIGUSR1 (the time limit is near) goes to the batch shell, this process: pass it on. SIGTERM
  // (scancel, requeue, preemption) reaches every process of the task, ppo-train included, so it is
  // only noted here.
  g_child = 0;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = [](int sig) {
    g_signal = sig;
    if (sig == SIGUSR1 && g_child > 0) ::kill(g_child, SIGUSR1);
  };
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGUSR1, SIGTERM, SIGINT}) sigaction(sig, &sa, nullptr);
  const auto t0 = Clock::now();
  const pid_t pid = spawn(ppo_train_args(entry.train, dir), dir + "/log.txt", list.passive_omp);
  g_child = pid;
  if (g_signal == SIGUSR1) ::kill(pid, SIGUSR1);  // arrived before the child existed
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  json end{{"event", "end"}, {"job", job}, {"time", now_utc()}, {"exit_code", rc}, {"wall_s", wall}};
  if (WIFEXITED(st) && (rc == 0 || rc == 3) && fs::exists(dir + "/eval.csv")) {
    const History h = read_history(dir);
    const RunStatus status = rc == 0 ? RunStatus::kDone : RunStatus::kDiverged;
    StudyRun finished_run;
    finished_run.id = entry.id, finished_run.config = entry.config, finished_run.seed = entry.seed;
    write_result(dir, finished_run, status, rc, h.wall_s + wall, h.starts,
                 now_utc());
    end["status"] = to_string(status);
    append_event(dir, end);
    log << fmt::format("study task: {} {} in {}\n", entry.id, to_string(status), fmt_duration(wall));
    return 0;
  }
  if (WIFEXITED(st) && rc == ppo::kExitPaused) {
    end["status"] = "paused";
    end["signal"] = g_signal == SIGUSR1 ? "USR1" : g_signal == SIGTERM ? "TERM" : "other";
    append_event(dir, end);
    if (g_signal == SIGUSR1 && array) {
      log << fmt::format("study task: {} checkpointed before the time limit; requeueing {}\n", entry.id, job);
      // Wait here for the requeue's SIGTERM: a task that exited at once could complete before Slurm
      // acted on the requeue, and then nothing would run it again.
      if (requeue(job)) {
        g_signal = 0;
        for (int i = 0; i < 1200 && g_signal != SIGTERM; ++i) ::usleep(100'000);
      } else {
        log << fmt::format("study task: Slurm refused to requeue {}; `study run` resubmits {}\n", job, entry.id);
      }
    }
    return 0;
  }
  end["status"] = "failed";
  end["message"] = (WIFEXITED(st) ? fmt::format("exit code {}", rc) : fmt::format("killed by signal {}", WTERMSIG(st))) +
                   ": " + log_tail(dir + "/log.txt", 3);
  append_event(dir, end);
  log << fmt::format("study task: {} failed: {}\n", entry.id, end["message"].get<std::string>());
  return rc == 0 ? 1 : rc;
}

}  // namespace kerb::studies
