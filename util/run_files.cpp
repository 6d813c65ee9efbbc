#include "util/run_files.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "util/csv_table.h"
#include "util/file_io.h"
#include "util/plot.h"
#include "util/provenance.h"

namespace kerb::util {

const char* const kEvalHeader = "update,step,mean,std,min,max,lap_rate,episodes";
const char* const kEpisodesHeader = "update,step,env,return,length,lap_finished";

void append_line(const std::string& path, const std::string& line) {
  std::ofstream f(path, std::ios::app);
  f << line;
  if (!f) throw std::runtime_error("cannot append to '" + path + "' (disk full?)");
}

void truncate_rows(const std::string& path, long last_update, bool jsonl) {
  namespace fs = std::filesystem;
  const bool plain = fs::exists(path), gzipped = !plain && fs::exists(path + ".gz");
  if (!plain && !gzipped) return;
  std::istringstream f(read_file_or_gz(path));
  std::string line, out;
  bool first = true;
  while (std::getline(f, line)) {
    if (first && !jsonl) {
      out += line + "\n";
      first = false;
      continue;
    }
    first = false;
    std::string num;
    const std::size_t start = jsonl ? line.find(':') + 1 : 0;
    for (std::size_t i = start; i < line.size() && (std::isdigit(static_cast<unsigned char>(line[i])) || line[i] == '-'); ++i)
      num += line[i];
    if (!num.empty() && std::stol(num) <= last_update) out += line + "\n";
  }
  write_file_atomic(path, out);
  // The plain file now holds every kept row and further rows are appended to it.
  if (gzipped) fs::remove(path + ".gz");
}

void write_run_json(const std::string& dir, const std::string& command, const std::string& model_description) {
  std::string json = "{\n";
  json += "  \"command\": \"" + command + "\",\n";
  json += "  \"commit\": \"" + source_commit() + "\",\n";
  json += std::string("  \"dirty\": ") + (source_dirty() ? "true" : "false") + ",\n";
  json += "  \"versions\": " + versions_json() + ",\n";
  json += fmt::format("  \"model\": \"{}\",\n", model_description);
  json += fmt::format("  \"cpu\": \"{}\",\n", cpu_model());
  json += fmt::format("  \"hardware_threads\": {}\n}}\n", std::thread::hardware_concurrency());
  write_file_atomic(dir + "/run.json", json);
}

void append_resume(const std::string& dir, const std::string& command, long update, long step) {
  append_line(dir + "/resumes.jsonl",
              fmt::format("{{\"command\": \"{}\", \"commit\": \"{}\", \"dirty\": {}, \"cpu\": \"{}\", \"update\": {}, "
                          "\"step\": {}}}\n",
                          command, source_commit(), source_dirty() ? "true" : "false", cpu_model(), update, step));
}

std::string eval_row(long update, long step, const std::vector<double>& returns, double lap_rate) {
  double mn = 1e300, mx = -1e300, mean = 0, var = 0;
  for (double r : returns) mn = std::min(mn, r), mx = std::max(mx, r), mean += r;
  if (!returns.empty()) mean /= static_cast<double>(returns.size());
  for (double r : returns) var += (r - mean) * (r - mean);
  const double sd = returns.size() < 2 ? 0 : std::sqrt(var / static_cast<double>(returns.size()));
  return fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{}\n", update, step, mean, sd, mn, mx, lap_rate,
                     returns.size());
}

std::string episode_row(long update, long step, int env, double ret, int length, bool lap_finished) {
  return fmt::format("{},{},{},{:.4f},{},{}\n", update, step, env, ret, length, int(lap_finished));
}

void plot_learning_curve(const std::string& dir, const std::string& title) {
  Series ev{"eval (held-out tracks, deterministic)", {}, {}, {200, 60, 30}, 2, {}, {}};
  for (const auto& v : read_csv_table(dir + "/eval.csv").rows) {
    if (v.size() < 4) continue;
    ev.x.push_back(v[1]), ev.y.push_back(v[2]), ev.y_lo.push_back(v[2] - v[3]), ev.y_hi.push_back(v[2] + v[3]);
  }
  Series tr{"training episodes (moving mean of 20)", {}, {}, {60, 160, 60}, 1, {}, {}};
  std::deque<double> win;
  for (const auto& v : read_csv_table(dir + "/episodes.csv").rows) {
    if (v.size() < 4) continue;
    win.push_back(v[3]);
    if (win.size() > 20) win.pop_front();
    tr.x.push_back(v[1]), tr.y.push_back(std::accumulate(win.begin(), win.end(), 0.0) / win.size());
  }
  write_line_plot(dir + "/curve.png", title, "agent steps", "return", {tr, ev});
}

std::pair<std::string, std::string> split_set_argument(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--set needs key=value, got '" + kv + "'");
  return {kv.substr(0, eq), kv.substr(eq + 1)};
}

std::string new_run_dir(const std::string& out, const std::string& prefix) {
  std::string dir = out;
  if (dir.empty()) {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    dir = "runs/" + prefix + "-" + stamp;
  }
  if (std::filesystem::exists(dir + "/checkpoint.bin"))
    throw std::invalid_argument("'" + dir + "' already holds a run; continue it with --resume " + dir +
                                " or choose another --out");
  return dir;
}

void Progress::print(long step, double sps, double recent_return, double last_eval, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < 10) return;
  last_ = now;
  const double frac = std::min(1.0, static_cast<double>(step) / total_);
  const double eta = sps > 0 ? std::max(0.0, (total_ - step) / sps) : 0;
  const std::string line = fmt::format("step {:>9}/{} ({:5.1f}%) | {:6.0f} steps/s | return(20) {:8.2f} | eval {:8.2f} | ETA {:.0f} min",
                                       step, total_, 100 * frac, sps, recent_return, last_eval, eta / 60);
  if (isatty(fileno(stdout))) {
    const int w = 20, filled = static_cast<int>(frac * w);
    std::cout << "\r[" << std::string(filled, '=') << std::string(w - filled, ' ') << "] " << line << std::flush;
  } else {
    std::cout << line << std::endl;
  }
}

}  // namespace kerb::util
