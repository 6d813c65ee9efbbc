#include "ppo/run_log.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "util/file_io.h"
#include "util/run_files.h"

namespace kerb::ppo {
namespace fs = std::filesystem;
namespace {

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
  util::write_file_atomic(dir_ + "/episodes.csv", std::string(util::kEpisodesHeader) + "\n");
  util::write_file_atomic(dir_ + "/eval.csv", std::string(util::kEvalHeader) + "\n");
  write_metadata(command, model_description);
}

void RunLog::write_metadata(const std::string& command, const std::string& model_description) {
  util::write_file_atomic(dir_ + "/config.yaml", to_yaml(cfg_));
  util::write_run_json(dir_, command, model_description);
}

void RunLog::resume(const std::string& command, const std::string& model_description, long update, long step) {
  for (const char* f : {"/updates.csv", "/episodes.csv", "/eval.csv"}) util::truncate_rows(dir_ + f, update, false);
  add_missing_columns(dir_ + "/updates.csv", updates_header());
  util::truncate_rows(dir_ + "/updates.jsonl", update, true);
  if (!fs::exists(dir_ + "/run.json")) {  // a run directory that lost its run.json gets a new one
    write_metadata(command, model_description);
    return;
  }
  // run.json keeps how the run began; each continuation adds a line (its commit may differ).
  util::append_resume(dir_, command, update, step);
}

void RunLog::episode(long update, const FinishedEpisode& e) {
  util::append_line(dir_ + "/episodes.csv", util::episode_row(update, e.step, e.env, e.ret, e.length, e.lap_finished));
}

void RunLog::update(const UpdateRecord& r) {
  const auto& l = r.stats.loss;
  const auto& d = r.stats.diag;
  const PlasticityStats& p = r.plasticity;
  std::string weights;
  for (double w : p.mean_abs_w) weights += fmt::format(",{:.6g}", w);
  for (double w : r.value_abs_w) weights += fmt::format(",{:.6g}", w);
  util::append_line(dir_ + "/updates.csv",
         fmt::format("{},{},{:.2f},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},"
                     "{:.4f},{},{:.4f},{:.4f},{:.6g},{},{:.6g},{:.6g}{}\n",
                     r.update, r.step, r.time_s, r.steps_per_s, r.lr, l.policy_loss, l.value_loss, l.entropy, l.approx_kl,
                     l.clip_frac, r.stats.explained_var, r.stats.grad_norm, d.update_norm, d.max_step_over_lr,
                     d.frac_step_exceeds_lr, r.stats.epochs_done, r.recent_return, r.episodes, r.rollout_s, r.learn_s,
                     p.dead_frac, p.approx_rank, p.effective_rank, r.weight_change, weights));
  util::append_line(dir_ + "/updates.jsonl",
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
  util::append_line(dir_ + "/eval.csv", util::eval_row(update, step, e.returns, e.lap_rate()));
  plot();
}

void RunLog::plot() const {
  util::plot_learning_curve(dir_, fmt::format("PPO on {} ({}), seed {}", cfg_.env, cfg_.optimizer, cfg_.seed));
}

}  // namespace kerb::ppo
