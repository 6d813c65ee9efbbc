#include "ppo/run_log.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "util/file_io.h"
#include "util/csv_table.h"
#include "util/plot.h"
#include "util/provenance.h"

namespace kerb::ppo {
namespace fs = std::filesystem;
namespace {

void append(const std::string& path, const std::string& line) {
  std::ofstream f(path, std::ios::app);
  f << line;
  if (!f) throw std::runtime_error("cannot append to '" + path + "' (disk full?)");
}

// A run begun by an older Kerb has an updates.csv with fewer columns than this one writes; its
// header gains the missing ones and its rows empty cells, so resumed rows line up with the header.
void add_missing_columns(const std::string& path, const std::string& header) {
  if (!fs::exists(path)) return;
  std::ifstream f(path);
  std::string line, out;
  if (!std::getline(f, line) || line == header || header.rfind(line + ",", 0) != 0) return;
  const auto missing = std::count(header.begin() + static_cast<std::ptrdiff_t>(line.size()), header.end(), ',');
  out = header + "\n";
  while (std::getline(f, line)) out += line + std::string(static_cast<std::size_t>(missing), ',') + "\n";
  util::write_file_atomic(path, out);
}

// Keeps the header and the rows whose first column (the update) is <= last_update.
void truncate_rows(const std::string& path, long last_update, bool jsonl) {
  if (!fs::exists(path)) return;
  std::ifstream f(path);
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
  util::write_file_atomic(path, out);
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("null"); }

}  // namespace

RunLog::RunLog(std::string dir, const PpoConfig& cfg, std::size_t policy_layers, std::size_t value_layers)
    : dir_(std::move(dir)), cfg_(cfg), policy_layers_(policy_layers), value_layers_(value_layers) {
  fs::create_directories(dir_);
}

// updates.csv's columns; the plasticity ones follow the network (one abs_w column per layer).
std::string RunLog::updates_header() const {
  std::string h =
      "update,step,time_s,steps_per_s,lr,policy_loss,value_loss,entropy,approx_kl,clip_frac,"
      "explained_variance,grad_norm,update_norm,max_step_over_lr,frac_step_exceeds_lr,"
      "epochs_done,recent_return,episodes,rollout_s,learn_s,dead_frac,approx_rank,effective_rank,weight_change";
  for (std::size_t k = 1; k <= policy_layers_; ++k) h += ",abs_w_pi" + std::to_string(k);
  for (std::size_t k = 1; k <= value_layers_; ++k) h += ",abs_w_v" + std::to_string(k);
  return h;
}

void RunLog::start(const std::string& command, const std::string& model_description) {
  util::write_file_atomic(dir_ + "/updates.csv", updates_header() + "\n");
  util::write_file_atomic(dir_ + "/updates.jsonl", "");
  util::write_file_atomic(dir_ + "/episodes.csv", "update,step,env,return,length,lap_finished\n");
  util::write_file_atomic(dir_ + "/eval.csv", "update,step,mean,std,min,max,lap_rate,episodes\n");
  write_metadata(command, model_description);
}

void RunLog::write_metadata(const std::string& command, const std::string& model_description) {
  util::write_file_atomic(dir_ + "/config.yaml", to_yaml(cfg_));
  std::string json = "{\n";
  json += "  \"command\": \"" + command + "\",\n";
  json += "  \"commit\": \"" + util::source_commit() + "\",\n";
  json += std::string("  \"dirty\": ") + (util::source_dirty() ? "true" : "false") + ",\n";
  json += "  \"versions\": " + util::versions_json() + ",\n";
  json += fmt::format("  \"model\": \"{}\",\n", model_description);
  json += fmt::format("  \"hardware_threads\": {}\n}}\n", std::thread::hardware_concurrency());
  util::write_file_atomic(dir_ + "/run.json", json);
}

void RunLog::resume(const std::string& command, const std::string& model_description, long update, long step) {
  for (const char* f : {"/updates.csv", "/episodes.csv", "/eval.csv"}) truncate_rows(dir_ + f, update, false);
  add_missing_columns(dir_ + "/updates.csv", updates_header());
  truncate_rows(dir_ + "/updates.jsonl", update, true);
  if (!fs::exists(dir_ + "/run.json")) {  // a run directory that lost its run.json gets a new one
    write_metadata(command, model_description);
    return;
  }
  // run.json keeps how the run began; each continuation adds a line (its commit may differ).
  append(dir_ + "/resumes.jsonl",
         fmt::format("{{\"command\": \"{}\", \"commit\": \"{}\", \"dirty\": {}, \"update\": {}, \"step\": {}}}\n", command,
                     util::source_commit(), util::source_dirty() ? "true" : "false", update, step));
}

void RunLog::episode(long update, const FinishedEpisode& e) {
  append(dir_ + "/episodes.csv",
         fmt::format("{},{},{},{:.4f},{},{}\n", update, e.step, e.env, e.ret, e.length, int(e.lap_finished)));
}

void RunLog::update(const UpdateRecord& r) {
  const auto& l = r.stats.loss;
  const auto& d = r.stats.diag;
  const PlasticityStats& p = r.plasticity;
  std::string weights;
  for (double w : p.mean_abs_w) weights += fmt::format(",{:.6g}", w);
  for (double w : r.value_abs_w) weights += fmt::format(",{:.6g}", w);
  append(dir_ + "/updates.csv",
         fmt::format("{},{},{:.2f},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},"
                     "{:.4f},{},{:.4f},{:.4f},{:.6g},{},{:.6g},{:.6g}{}\n",
                     r.update, r.step, r.time_s, r.steps_per_s, r.lr, l.policy_loss, l.value_loss, l.entropy, l.approx_kl,
                     l.clip_frac, r.stats.explained_var, r.stats.grad_norm, d.update_norm, d.max_step_over_lr,
                     d.frac_step_exceeds_lr, r.stats.epochs_done, r.recent_return, r.episodes, r.rollout_s, r.learn_s,
                     p.dead_frac, p.approx_rank, p.effective_rank, r.weight_change, weights));
  append(dir_ + "/updates.jsonl",
         fmt::format("{{\"update\":{},\"step\":{},\"time_s\":{:.2f},\"steps_per_s\":{:.1f},\"lr\":{},\"policy_loss\":{},"
                     "\"value_loss\":{},\"entropy\":{},\"approx_kl\":{},\"clip_frac\":{},\"explained_variance\":{},"
                     "\"grad_norm\":{},\"update_norm\":{},\"max_step_over_lr\":{},\"frac_step_exceeds_lr\":{},"
                     "\"recent_return\":{},\"episodes\":{},\"dead_frac\":{},\"approx_rank\":{},\"effective_rank\":{},"
                     "\"weight_change\":{}}}\n",
                     r.update, r.step, r.time_s, r.steps_per_s, num(r.lr), num(l.policy_loss), num(l.value_loss),
                     num(l.entropy), num(l.approx_kl), num(l.clip_frac), num(r.stats.explained_var), num(r.stats.grad_norm),
                     num(d.update_norm), num(d.max_step_over_lr), num(d.frac_step_exceeds_lr), num(r.recent_return),
                     r.episodes, num(p.dead_frac), num(p.approx_rank), num(p.effective_rank), num(r.weight_change)));
}

void RunLog::eval(long update, long step, const EvalResult& e) {
  double mn = 1e300, mx = -1e300;
  for (double r : e.returns) mn = std::min(mn, r), mx = std::max(mx, r);
  append(dir_ + "/eval.csv", fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{}\n", update, step, e.mean(), e.std(),
                                         mn, mx, e.lap_rate(), e.returns.size()));
  plot();
}

void RunLog::plot() const {
  util::Series ev{"eval (held-out tracks, deterministic)", {}, {}, {200, 60, 30}, 2, {}, {}};
  for (const auto& v : util::read_csv_table(dir_ + "/eval.csv").rows) {
    if (v.size() < 4) continue;
    ev.x.push_back(v[1]), ev.y.push_back(v[2]), ev.y_lo.push_back(v[2] - v[3]), ev.y_hi.push_back(v[2] + v[3]);
  }
  util::Series tr{"training episodes (moving mean of 20)", {}, {}, {60, 160, 60}, 1, {}, {}};
  std::deque<double> win;
  for (const auto& v : util::read_csv_table(dir_ + "/episodes.csv").rows) {
    if (v.size() < 4) continue;
    win.push_back(v[3]);
    if (win.size() > 20) win.pop_front();
    tr.x.push_back(v[1]), tr.y.push_back(std::accumulate(win.begin(), win.end(), 0.0) / win.size());
  }
  util::write_line_plot(dir_ + "/curve.png", fmt::format("PPO on {} ({}), seed {}", cfg_.env, cfg_.optimizer, cfg_.seed),
                  "agent steps", "return", {tr, ev});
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

}  // namespace kerb::ppo
