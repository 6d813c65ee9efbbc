#include "studies/slurm.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace kerb::studies {

CommandResult run_command(const std::vector<std::string>& argv) {
  int out[2], err[2];
  if (::pipe(out) != 0 || ::pipe(err) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    ::close(out[0]), ::close(err[0]), ::close(out[1]), ::close(err[1]);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execvp(a[0], a.data());
    ::_exit(127);
  }
  ::close(out[1]), ::close(err[1]);
  CommandResult r;
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open = 2;
  char buf[4096];
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

CommandResult slurm(const std::vector<std::string>& argv) {
  CommandResult r = run_command(argv);
  if (r.exit_code == 127)
    throw std::runtime_error("'" + argv[0] + "' is not on PATH: the Slurm backend needs Slurm's client tools "
                             "(Debian: slurm-client; a local one-node Slurm: scripts/slurm-local.sh start)");
  return r;
}

}  // namespace

void check_slurm() {
  for (const char* tool : {"sbatch", "squeue", "scontrol"}) slurm({tool, "--version"});
  const CommandResult r = slurm({"scontrol", "ping"});
  if (r.exit_code != 0 || r.out.find("UP") == std::string::npos)
    throw std::runtime_error("the Slurm controller does not answer (`scontrol ping`: " +
                             trim(r.out.empty() ? r.err : r.out) +
                             "); start it (a local one: scripts/slurm-local.sh start) or use --backend local");
}

std::vector<SlurmTask> squeue_tasks(const std::string& job_name) {
  const CommandResult r = slurm({"squeue", "-h", "-r", "--name=" + job_name, "-o", "%F|%K|%T|%r|%k"});
  if (r.exit_code != 0) throw std::runtime_error("squeue failed: " + trim(r.err));
  std::vector<SlurmTask> tasks;
  std::stringstream ss(r.out);
  std::string line;
  while (std::getline(ss, line)) {
    std::stringstream row(line);
    SlurmTask t;
    std::string index;
    std::getline(row, t.array_job, '|'), std::getline(row, index, '|'), std::getline(row, t.state, '|');
    std::getline(row, t.reason, '|'), std::getline(row, t.comment);
    try {
      t.index = std::stoi(index);
    } catch (const std::exception&) {
      continue;  // not an array task: not one of ours
    }
    tasks.push_back(t);
  }
  return tasks;
}

std::string sbatch(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandResult r = slurm(argv);
  if (r.exit_code != 0) throw std::runtime_error("sbatch refused the study's job array: " + trim(r.err));
  std::string id = trim(r.out);
  if (const auto semi = id.find(';'); semi != std::string::npos) id = id.substr(0, semi);  // "id;cluster"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch answered '" + trim(r.out) + "', not a job id");
  return id;
}

bool requeue(const std::string& job) { return slurm({"scontrol", "requeue", job}).exit_code == 0; }
bool start_now(const std::string& job) {
  return slurm({"scontrol", "update", "JobId=" + job, "StartTime=now"}).exit_code == 0;
}

}  // namespace kerb::studies
