#include "studies/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dqn/config.h"
#include "ppo/config.h"
#include "util/csv_table.h"
#include "util/file_io.h"
#include "util/provenance.h"
#include "studies/report.h"
#include "studies/slurm_backend.h"

namespace fs = std::filesystem;

namespace kerb::studies {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

using Clock = std::chrono::steady_clock;


}  // namespace

// Only the last row is parsed: the progress lines poll every run's updates.csv.
std::pair<long, double> last_update(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir + "/updates.csv", ec) && !fs::exists(dir + "/updates.csv.gz", ec)) return {0, 0};
  try {
    const util::CsvTable t = util::read_csv_tail(dir + "/updates.csv", 1);
    if (t.rows.empty()) return {0, 0};
    return {static_cast<long>(t.col("step").back()), t.col("time_s").back()};
  } catch (const std::exception&) {
    return {0, 0};
  }
}

namespace {

std::map<std::string, std::string> config_keys(const std::string& text) {
  std::map<std::string, std::string> kv;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    const auto c = line.find(": ");
    if (c != std::string::npos) kv[line.substr(0, c)] = line.substr(c + 2);
  }
  return kv;
}

// "key: value" lines of two resolved configs -> "key: a -> b; ...", empty when they agree. A key
// the run's config lacks (Kerb added it after the run was written) agrees when the new config
// holds the key's built-in default (`defaults`: the learner's default config as text), which is
// how Kerb adds keys: the program that wrote the run behaved as that default does.
std::string config_diff(const std::string& before, const std::string& after, const std::string& defaults) {
  const auto a = config_keys(before), b = config_keys(after), d = config_keys(defaults);
  std::string out;
  for (const auto& [k, v] : b) {
    const auto it = a.find(k);
    if (it == a.end()) {
      const auto def = d.find(k);
      if (def != d.end() && def->second == v) continue;
    }
    const std::string old = it == a.end() ? "(unset)" : it->second;
    if (old != v) out += fmt::format("{}{}: {} -> {}", out.empty() ? "" : "; ", k, old, v);
  }
  return out;
}

}  // namespace

std::string log_tail(const std::string& path, int lines) {
  std::string text;
  try {
    text = util::read_file(path);
  } catch (const std::exception&) {
    return "(no log)";
  }
  // ppo-train's terminal bar uses \r; keep the last state of each line.
  for (auto& c : text)
    if (c == '\r') c = '\n';
  std::vector<std::string> rows;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line))
    if (!line.empty()) rows.push_back(line);
  std::string out;
  for (std::size_t i = rows.size() > std::size_t(lines) ? rows.size() - lines : 0; i < rows.size(); ++i)
    out += (out.empty() ? "" : " | ") + rows[i];
  return out;
}

DirLock& DirLock::operator=(DirLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}
DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

DirLock lock_directory(const std::string& out) {
  fs::create_directories(out);
  const int fd = ::open((out + "/.study.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open lock file in '" + out + "': " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return DirLock();
  }
  return DirLock(fd);
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log_path, bool passive_omp) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid > 0) return pid;
  // Child: die with the harness; write into the run's log.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(126);
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::close(fd);
  }
  // Busy-waiting OpenMP threads of one worker steal the cores of the others.
  if (passive_omp) ::setenv("OMP_WAIT_POLICY", "passive", 1);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  const std::string msg = "study: cannot run " + args[0] + ": " + std::strerror(errno) + "\n";
  (void)!::write(2, msg.data(), msg.size());
  ::_exit(127);
}

std::string fmt_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = long(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, int(t % 3600 / 60));
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, int(t % 60));
  return fmt::format("{}s", t);
}

std::vector<std::string> ppo_train_args(const std::string& ppo_train, const std::string& dir) {
  std::vector<std::string> args{ppo_train};
  if (fs::exists(dir + "/checkpoint.bin")) args.insert(args.end(), {"--resume", dir});
  else args.insert(args.end(), {"--config", dir + "/study.yaml", "--out", dir});
  return args;
}

void write_result(const std::string& dir, const StudyRun& run, RunStatus status, int exit_code, double wall_s,
                  int attempts, const std::string& ended) {
  nlohmann::ordered_json res{{"run", run.id},          {"config", run.config},  {"seed", run.seed},
                             {"status", to_string(status)}, {"exit_code", exit_code}, {"wall_s", wall_s},
                             {"attempts", attempts},   {"ended", ended}};
  util::write_file_atomic(dir + "/result.json", res.dump(2) + "\n");
  // The checkpoint only serves a resume; a finished run keeps model.bin and its curves.
  std::error_code ec;
  fs::remove(dir + "/checkpoint.bin", ec);
}

std::string run_dir(const StudySpec& spec, const StudyRun& run) { return spec.out + "/runs/" + run.id; }
std::string manifest_path(const StudySpec& s) { return s.out + "/manifest.json"; }

std::vector<RunState> scan_runs(const StudySpec& spec) {
  const Manifest m = load_manifest(manifest_path(spec));
  const std::string ppo_defaults = ppo::to_yaml(ppo::PpoConfig{}), dqn_defaults = dqn::to_yaml(dqn::DqnConfig{});
  std::vector<RunState> states;
  for (const auto& run : spec.runs) {
    RunState st;
    st.run = &run;
    const std::string dir = run_dir(spec, run);
    const std::string& want = run.config_yaml;
    if (fs::exists(dir + "/study.yaml")) {
      const std::string had = util::read_file(dir + "/study.yaml");
      if (had != want) {
        st.diff = config_diff(had, want, run.learner == "dqn" ? dqn_defaults : ppo_defaults);
        st.changed = !st.diff.empty();
      }
    }
    if (fs::exists(dir + "/result.json")) {
      try {
        st.status = parse_run_status(nlohmann::json::parse(util::read_file(dir + "/result.json")).at("status"));
      } catch (const std::exception&) {
        st.status = RunStatus::kPending;  // a result we cannot read is redone
      }
    } else if (const auto it = m.runs.find(run.id); it != m.runs.end() && it->second.status == RunStatus::kFailed) {
      st.status = RunStatus::kFailed;
    } else if (const auto it2 = m.runs.find(run.id); it2 != m.runs.end() && it2->second.status == RunStatus::kRunning) {
      st.status = RunStatus::kRunning;  // per the manifest; stale if no `study run` holds the lock
    }
    std::tie(st.step, st.elapsed_s) = last_update(dir);
    states.push_back(st);
  }
  return states;
}

PreparedStudy prepare_study(const StudySpec& spec, const RunOptions& opt, std::ostream& log) {
  DirLock lock = lock_directory(spec.out);
  if (!lock.held())
    throw std::runtime_error("another `study run` is working in '" + spec.out + "'; wait for it or stop it first");
  fs::create_directories(spec.out + "/runs");

  std::vector<RunState> states = scan_runs(spec);
  // A study file edited so that a run's config changed: say so, and redo only when asked.
  std::string changed;
  std::set<std::string> discarded;
  for (const auto& st : states)
    if (st.changed) changed += fmt::format("\n  {}: {}", st.run->id, st.diff), discarded.insert(st.run->id);
  if (!changed.empty()) {
    if (!opt.restart_changed)
      throw std::invalid_argument(fmt::format(
          "{}: the study file now asks for different configs than these runs were made with:{}\nrestore the file, "
          "or rerun with --restart-changed to discard and redo those runs",
          spec.path, changed));
    for (auto& st : states)
      if (st.changed) {
        log << fmt::format("study: {} changed ({}); discarding it\n", st.run->id, st.diff);
        fs::remove_all(run_dir(spec, *st.run));
        st = RunState{st.run, RunStatus::kPending, 0, 0, false, {}};
      }
  }

  Manifest m = load_manifest(manifest_path(spec));
  if (m.created.empty()) m.created = now_utc();
  for (const auto& id : discarded) m.runs.erase(id);  // its attempts and times were of another config
  if (changed.empty() && !m.study_hash.empty() && m.study_hash != hash_text(spec.text))
    log << fmt::format("study: {} changed since the last run (hash {} -> {}); no run's config changed, so finished "
                       "runs stand\n", spec.path, m.study_hash, hash_text(spec.text));
  m.study = spec.name;
  m.study_file = spec.path;
  m.study_hash = hash_text(spec.text);
  m.commit = util::source_commit();
  m.dirty = util::source_dirty();
  m.versions_json = util::versions_json();
  for (const auto& st : states) {
    auto& r = m.runs[st.run->id];
    r.config = st.run->config;
    r.seed = st.run->seed;
    r.config_hash = hash_text(st.run->config_yaml);
    if (st.status == RunStatus::kRunning) r.status = RunStatus::kPending;  // no one holds the lock: stale
    else r.status = st.status;
  }
  m.updated = now_utc();
  save_manifest(manifest_path(spec), m);
  return {std::move(lock), std::move(states), std::move(m)};
}


namespace {

// The local backend: ppo-train processes, `workers` at a time, in seed-major order, each run's
// start and end recorded in the manifest, with a progress line every opt.progress_every_s.
class LocalRunner {
 public:
  LocalRunner(const StudySpec& spec, const RunOptions& opt, std::ostream& log, PreparedStudy& prep)
      : spec_(spec), opt_(opt), log_(log), m_(prep.m), t0_(Clock::now()), last_progress_(t0_) {
    // Seed-major order: every config gets its first seed before any gets its second, so a study
    // cut short still compares all configs.
    for (const auto seed : spec.seeds)
      for (const auto& st : prep.states)
        if (st.run->seed == seed && !finished(st.status)) queue_.push_back(st.run);
    for (const auto& st : prep.states) {
      done_before_ += finished(st.status);
      steps_last_ += finished(st.status) ? spec.budget : st.step;
    }
  }

  // Runs the queue to the end, or until SIGINT/SIGTERM; returns the study's exit code.
  int run() {
    log_ << fmt::format("study {}: {}; {} finished, {} to run, {} at a time ({} threads each) -> {}\n", spec_.name,
                        describe_runs(spec_), done_before_, queue_.size(), spec_.workers, spec_.threads, spec_.out);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    while (next_ < queue_.size() || !children_.empty()) {
      while (!g_stop && next_ < queue_.size() && int(children_.size()) < spec_.workers) start(queue_[next_++]);
      int wstatus = 0;
      const pid_t pid = ::waitpid(-1, &wstatus, WNOHANG);
      if (pid > 0 && children_.count(pid)) {
        finish(pid, wstatus);
        continue;
      }
      if (g_stop) return stop_all();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      report_progress();
    }
    log_ << fmt::format("study {}: {}/{} runs finished, {} failed\n", spec_.name, done_before_ + finished_now_,
                        spec_.runs.size(), failed_);
    if (opt_.report) write_report(spec_, log_);
    return failed_ ? 2 : 0;
  }

 private:
  struct Child {
    const StudyRun* run;
    Clock::time_point start;
    long start_step;
  };

  void save() {
    m_.updated = now_utc();
    save_manifest(manifest_path(spec_), m_);
  }

  void start(const StudyRun* run) {
    const std::string dir = run_dir(spec_, *run);
    fs::create_directories(dir);
    util::write_file_atomic(dir + "/study.yaml", run->config_yaml);
    const std::vector<std::string> args = ppo_train_args(train_program(opt_, *run), dir);
    const bool resume = args[1] == "--resume";
    auto& r = m_.runs[run->id];
    r.status = RunStatus::kRunning;
    r.attempts += 1;
    // A fresh start trains from step 0, so an earlier attempt's time (a run that failed before its
    // first checkpoint, or whose directory was removed) is no part of this run's.
    if (!resume) r.wall_s = 0;
    r.started = now_utc();
    r.message.clear();
    const pid_t pid = spawn(args, dir + "/log.txt", spec_.workers > 1);
    children_[pid] = {run, Clock::now(), last_update(dir).first};
    save();
    log_ << fmt::format("study: start {} ({}) [pid {}]\n", run->id, resume ? "resume" : "fresh", pid);
  }

  // Records how a run's process ended: done or diverged (exit 0 or 3 with a learning curve),
  // pending again when the study was interrupted, failed otherwise (with its log's last lines).
  void finish(pid_t pid, int wstatus) {
    const Child c = children_.at(pid);
    children_.erase(pid);
    const std::string dir = run_dir(spec_, *c.run);
    auto& r = m_.runs[c.run->id];
    const double wall = std::chrono::duration<double>(Clock::now() - c.start).count();
    r.wall_s += wall;
    r.ended = now_utc();
    r.exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    const bool ok = WIFEXITED(wstatus) && (WEXITSTATUS(wstatus) == 0 || WEXITSTATUS(wstatus) == 3);
    if (ok && fs::exists(dir + "/eval.csv")) {
      r.status = WEXITSTATUS(wstatus) == 0 ? RunStatus::kDone : RunStatus::kDiverged;
      write_result(dir, *c.run, r.status, r.exit_code, r.wall_s, r.attempts, r.ended);
      ++finished_now_;
      log_ << fmt::format("study: {} {} in {} ({}/{} finished)\n", to_string(r.status), c.run->id, fmt_duration(wall),
                          done_before_ + finished_now_, spec_.runs.size());
    } else if (g_stop) {
      r.status = RunStatus::kPending;
      r.message = "interrupted";
    } else {
      r.status = RunStatus::kFailed;
      r.message = (WIFEXITED(wstatus) ? fmt::format("exit code {}", WEXITSTATUS(wstatus))
                                      : fmt::format("killed by signal {}", WTERMSIG(wstatus))) +
                  ": " + log_tail(dir + "/log.txt", 3);
      ++failed_;
      log_ << fmt::format("study: FAILED {}: {} (log: {}/log.txt)\n", c.run->id, r.message, dir);
    }
    save();
  }

  // SIGTERM to every run (each checkpoints and exits), then wait for them all.
  int stop_all() {
    for (const auto& [p, c] : children_) ::kill(p, SIGTERM);
    int wstatus = 0;
    while (!children_.empty()) {
      const pid_t p = ::waitpid(-1, &wstatus, 0);
      if (p > 0 && children_.count(p))
        finish(p, wstatus);
      else if (p < 0)
        break;
    }
    log_ << "study: interrupted; rerun the same command to continue from the checkpoints\n";
    return 130;
  }

  void report_progress() {
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() < opt_.progress_every_s) return;
    last_progress_ = now;
    long steps = 0;
    for (const auto& st : scan_runs(spec_)) steps += finished(st.status) ? spec_.budget : st.step;
    // A resumed run first rolls back to its checkpoint, so the step total can drop: count only
    // forward progress between reports.
    steps_done_here_ += std::max(0L, steps - steps_last_);
    steps_last_ = steps;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = steps_done_here_ / std::max(1e-9, el);
    const long total_steps = long(spec_.runs.size()) * spec_.budget;
    log_ << fmt::format("study: {}/{} runs finished, {} running, {} failed; {:.0f} agent steps/s; {:.1f}% of steps; "
                        "ETA {}\n",
                        done_before_ + finished_now_, spec_.runs.size(), children_.size(), failed_, rate,
                        100.0 * steps / double(total_steps), fmt_duration((total_steps - steps) / rate));
  }

  const StudySpec& spec_;
  const RunOptions& opt_;
  std::ostream& log_;
  Manifest& m_;
  std::vector<const StudyRun*> queue_;
  std::size_t next_ = 0;
  std::map<pid_t, Child> children_;
  int done_before_ = 0, failed_ = 0, finished_now_ = 0;
  const Clock::time_point t0_;
  Clock::time_point last_progress_;
  long steps_last_ = 0, steps_done_here_ = 0;  // steps seen at the last report; progress made by this command
};

}  // namespace

int run_study(const StudySpec& spec, const RunOptions& opt, std::ostream& log) {
  for (const auto& run : spec.runs) {
    const bool dqn = run.learner == "dqn";
    if (!fs::exists(train_program(opt, run)))
      throw std::invalid_argument(fmt::format("{} not found at '{}'; build it or pass {} PATH", dqn ? "dqn-train" : "ppo-train",
                                              train_program(opt, run), dqn ? "--dqn-train" : "--ppo-train"));
  }
  if (spec.backend == "slurm") return run_study_slurm(spec, opt, log);
  PreparedStudy prep = prepare_study(spec, opt, log);
  return LocalRunner(spec, opt, log, prep).run();
}

void print_status(const StudySpec& spec, std::ostream& out) {
  const auto states = scan_runs(spec);
  const bool active = !lock_directory(spec.out).held();  // a running study holds the lock
  std::map<std::string, std::map<RunStatus, int>> counts;
  double done_wall = 0, remaining = 0;
  int done = 0;
  for (const auto& st : states) {
    RunStatus s = st.status;
    if (s == RunStatus::kRunning && !active) s = RunStatus::kPending;
    counts[st.run->config][s] += 1;
    if (finished(s) && st.step > 0) done_wall += st.elapsed_s * double(spec.budget) / double(st.step), ++done;
  }
  const double per_run = done ? done_wall / done : 0;
  for (const auto& st : states) {
    if (finished(st.status)) continue;
    const double rate = st.step > 0 && st.elapsed_s > 0 ? st.step / st.elapsed_s : (per_run > 0 ? spec.budget / per_run : 0);
    remaining += rate > 0 ? double(spec.budget - st.step) / rate : 0;
  }
  out << fmt::format("study {} ({}), {} runs, {}\n", spec.name, spec.out, spec.runs.size(),
                     active ? "a `study run` is working on it" : "no `study run` active");
  out << fmt::format("{:<40} {:>5} {:>8} {:>8} {:>7} {:>8}\n", "config", "done", "diverged", "running", "failed",
                     "pending");
  for (const auto& c : spec.configs) {
    auto& k = counts[c.name];
    out << fmt::format("{:<40} {:>5} {:>8} {:>8} {:>7} {:>8}\n", c.name, k[RunStatus::kDone], k[RunStatus::kDiverged],
                       k[RunStatus::kRunning], k[RunStatus::kFailed], k[RunStatus::kPending]);
  }
  for (const auto& st : states)
    if (!finished(st.status) && st.step > 0)
      out << fmt::format("  {}: {}/{} steps ({:.0f}%)\n", st.run->id, st.step, spec.budget, 100.0 * st.step / spec.budget);
  for (const auto& st : states)
    if (st.changed) out << fmt::format("  {}: the study file changed its config ({})\n", st.run->id, st.diff);
  if (spec.backend == "slurm") print_slurm_status(spec, out);
  out << fmt::format("ETA {} of training at {} worker(s) (from the runs' own steps/s)\n",
                     remaining > 0 ? fmt_duration(remaining / spec.workers) : std::string("0s"), spec.workers);
}

std::string self_path(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0).string() : self.string();
}

namespace {
// $VAR, else the program built beside this one (build/<folder>/<name>) or in its folder.
std::string program_beside(const char* argv0, const char* var, const std::string& folder, const std::string& name) {
  if (const char* e = std::getenv(var)) return e;
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  const fs::path base = ec ? fs::path(argv0).parent_path() : self.parent_path();
  for (const fs::path& p : {base / ".." / folder / name, base / name})
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  return (base / ".." / folder / name).string();
}
}  // namespace

std::string default_ppo_train(const char* argv0) { return program_beside(argv0, "KERB_PPO_TRAIN", "ppo", "ppo-train"); }
std::string default_dqn_train(const char* argv0) { return program_beside(argv0, "KERB_DQN_TRAIN", "dqn", "dqn-train"); }

const std::string& train_program(const RunOptions& opt, const StudyRun& run) {
  return run.learner == "dqn" ? opt.dqn_train : opt.ppo_train;
}

}  // namespace kerb::studies
