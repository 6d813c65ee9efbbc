#include "ppo/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ppo/nn/eigen.h"
#include <omp.h>
#include <fmt/format.h>

#include "env/core/file_io.h"
#include "env/core/vector_env.h"
#include "env/mujoco/locomotion_env.h"
#include "optim/adam.h"
#include "optim/clip.h"
#include "optim/schedule.h"
#include "ppo/actor_critic.h"
#include "ppo/distributions.h"
#include "ppo/evaluate.h"
#include "ppo/gae.h"
#include "ppo/loss.h"
#include "ppo/obs_normalizer.h"
#include "ppo/csv_table.h"
#include "ppo/plasticity.h"
#include "ppo/plot.h"
#include "ppo/provenance.h"

namespace kerb::ppo {
namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

namespace {
volatile std::sig_atomic_t g_pause = 0;
}  // namespace

void request_pause() { g_pause = 1; }

namespace {

constexpr char kCkptMagic[8] = {'K', 'E', 'R', 'B', 'C', 'K', 'P', '1'};

optim::AdamConfig adam_config(const PpoConfig& c) {
  optim::AdamConfig a = optim::adam_preset(c.optimizer);
  a.lr = c.lr;
  if (c.beta1 >= 0) a.beta1 = c.beta1;
  if (c.beta2 >= 0) a.beta2 = c.beta2;
  if (c.eps > 0) a.eps = c.eps;
  a.weight_decay = c.weight_decay;
  return a;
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
  env::write_file_atomic(path, out);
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
  env::write_file_atomic(path, out);
}

// To mean 0 and (sample) std 1, as torch's (x - x.mean()) / (x.std() + 1e-8).
void standardize(std::vector<float>& x) {
  const std::size_t n = x.size();
  if (n < 2) return;
  double mean = 0, var = 0;
  for (float a : x) mean += a;
  mean /= static_cast<double>(n);
  for (float a : x) var += (a - mean) * (a - mean);
  const double sd = std::sqrt(var / static_cast<double>(n - 1));
  for (float& a : x) a = static_cast<float>((a - mean) / (sd + 1e-8));
}

struct RunningStd {  // running variance of the discounted return (Gymnasium's NormalizeReward)
  double mean = 0, var = 1, count = 1e-4;
  void update(double x) {
    const double delta = x - mean, tot = count + 1;
    mean += delta / tot;
    var = (var * count + delta * delta * count / tot) / tot;
    count = tot;
  }
};

}  // namespace

struct Trainer::Impl {
  PpoConfig cfg;
  std::string dir;
  RunInfo info;
  std::unique_ptr<env::VectorEnv> envs;
  env::EnvSpec spec;
  std::unique_ptr<ActorCritic> model;
  std::unique_ptr<ActorCritic> replica;  // the second half of each minibatch, when threads >= 2
  std::unique_ptr<optim::Adam> opt;
  optim::Schedule sched;
  std::mt19937_64 rng;
  std::normal_distribution<float> normal{0.f, 1.f};
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  int N = 0, T = 0, aw = 1;
  std::size_t ob = 0;
  long num_updates = 0;

  // rollout
  std::vector<std::uint8_t> obs;
  std::vector<float> actions, logp, values, rewards, final_values, adv, ret;
  std::vector<unsigned char> term, trunc;
  std::vector<float> env_actions;
  // reward scaling
  std::vector<double> disc_ret;
  RunningStd ret_std;
  // observation normalisation: the normalised current and final observations the learner sees
  std::unique_ptr<ObsNormalizer> obs_norm;
  std::vector<std::uint8_t> norm_obs, norm_final;
  // counters
  long update = 0, global_step = 0, episodes = 0, next_eval = 0, next_ckpt = 0;
  double elapsed_before = 0;
  double rollout_total = 0, learn_total = 0;  // seconds in collect() and learn() this session
  std::deque<double> recent;
  std::vector<float> policy_before;
  double last_eval = NAN;
  long last_eval_step = -1;
  clock_type::time_point start, last_print;

  Impl(PpoConfig c, std::string d, RunInfo i) : cfg(std::move(c)), dir(std::move(d)), info(std::move(i)) {}

  void build() {
    Eigen::setNbThreads(cfg.threads);
    omp_set_num_threads(cfg.threads);
    N = cfg.num_envs;
    T = cfg.rollout_steps;
    const PpoConfig c = cfg;
    envs = std::make_unique<env::VectorEnv>(N, [c](int) { return make_env(c, false); }, cfg.threads);
    spec = envs->spec();
    if (cfg.env == "carracing" && spec.discrete() == cfg.continuous) throw std::logic_error("spec mismatch");
    model = std::make_unique<ActorCritic>(spec, cfg);
    if (cfg.threads >= 2) {
      replica = std::make_unique<ActorCritic>(spec, cfg);
      omp_set_max_active_levels(1);  // inside a half, layers and GEMMs run on their own thread
    }
    opt = std::make_unique<optim::Adam>(model->params().size(), adam_config(cfg));
    aw = spec.discrete() ? 1 : spec.action_dim;
    ob = spec.obs_bytes();
    num_updates = (cfg.total_steps + static_cast<long>(N) * T - 1) / (static_cast<long>(N) * T);
    sched = {optim::parse_schedule(cfg.lr_schedule), cfg.lr, num_updates};
    obs.assign(ob * N * T, 0);
    actions.assign(static_cast<std::size_t>(N) * T * aw, 0.f);
    for (auto* v : {&logp, &values, &rewards, &final_values, &adv, &ret}) v->assign(static_cast<std::size_t>(N) * T, 0.f);
    term.assign(static_cast<std::size_t>(N) * T, 0);
    trunc.assign(static_cast<std::size_t>(N) * T, 0);
    env_actions.assign(static_cast<std::size_t>(N) * aw, 0.f);
    disc_ret.assign(N, 0.0);
    if (cfg.norm_obs) {
      if (spec.obs_type != env::ObsType::kF32) throw std::invalid_argument("config key 'norm_obs' needs float observations");
      obs_norm = std::make_unique<ObsNormalizer>(spec.obs_size(), cfg.obs_clip);
      norm_obs.assign(ob * N, 0);
      norm_final.assign(ob * N, 0);
    }
    rng.seed(cfg.seed * 1000003 + 17);
  }

  void write_metadata(bool resume) {
    fs::create_directories(dir);
    if (resume && fs::exists(dir + "/run.json")) {
      // run.json keeps how the run began; each continuation adds a line (its commit may differ).
      append(dir + "/resumes.jsonl",
             fmt::format("{{\"command\": \"{}\", \"commit\": \"{}\", \"dirty\": {}, \"update\": {}, \"step\": {}}}\n",
                         info.command, source_commit(), source_dirty() ? "true" : "false", update, global_step));
      return;
    }
    env::write_file_atomic(dir + "/config.yaml", to_yaml(cfg));
    std::string json = "{\n";
    json += "  \"command\": \"" + info.command + "\",\n";
    json += "  \"commit\": \"" + source_commit() + "\",\n";
    json += std::string("  \"dirty\": ") + (source_dirty() ? "true" : "false") + ",\n";
    json += "  \"versions\": " + versions_json() + ",\n";
    json += fmt::format("  \"model\": \"{}\",\n", model->describe());
    json += fmt::format("  \"hardware_threads\": {}\n}}\n", std::thread::hardware_concurrency());
    env::write_file_atomic(dir + "/run.json", json);
  }

  // updates.csv's columns; the plasticity ones follow the network (one abs_w column per layer).
  std::string updates_header() const {
    std::string h =
        "update,step,time_s,steps_per_s,lr,policy_loss,value_loss,entropy,approx_kl,clip_frac,"
        "explained_variance,grad_norm,update_norm,max_step_over_lr,frac_step_exceeds_lr,"
        "epochs_done,recent_return,episodes,rollout_s,learn_s,dead_frac,approx_rank,effective_rank,weight_change";
    const std::size_t npi = mean_abs_weights(model->policy_trunk()).size() + mean_abs_weights(model->policy_head()).size();
    for (std::size_t k = 1; k <= npi; ++k) h += ",abs_w_pi" + std::to_string(k);
    for (std::size_t k = 1; k <= value_weights().size(); ++k) h += ",abs_w_v" + std::to_string(k);
    return h;
  }

  std::vector<double> value_weights() const {
    std::vector<double> w = model->value_trunk() ? mean_abs_weights(*model->value_trunk()) : std::vector<double>{};
    for (double x : mean_abs_weights(model->value_head())) w.push_back(x);
    return w;
  }

  // The policy's hidden units on the last (up to) 1000 observations of the rollout just collected,
  // which the unchanged policy acted on: Dohare's window of recent inputs.
  PlasticityStats measure_policy() {
    const int rows = std::min(N * T, 1000);
    model->load_obs(obs.data() + static_cast<std::size_t>(N * T - rows) * ob, rows);
    return measure_plasticity(model->policy_trunk(), model->policy_head(), model->inputs());
  }

  std::array<std::span<const float>, 2> policy_params() {
    return {std::span<const float>(model->policy_trunk().params()), model->policy_head().params()};
  }

  // Sum of |change| over the policy's parameters (trunk and head, log std excluded) since `before`.
  double policy_change(const std::vector<float>& before) {
    double s = 0;
    std::size_t k = 0;
    for (const std::span<const float> p : policy_params())
      for (float x : p) s += std::abs(x - before[k++]);
    return s;
  }
  void snapshot_policy(std::vector<float>& out) {
    out.clear();
    for (const std::span<const float> p : policy_params()) out.insert(out.end(), p.begin(), p.end());
  }

  void open_logs(bool fresh) {
    if (!fresh) return;
    env::write_file_atomic(dir + "/updates.csv", updates_header() + "\n");
    env::write_file_atomic(dir + "/updates.jsonl", "");
    env::write_file_atomic(dir + "/episodes.csv", "update,step,env,return,length,lap_finished\n");
    env::write_file_atomic(dir + "/eval.csv", "update,step,mean,std,min,max,lap_rate,episodes\n");
  }

  static void append(const std::string& path, const std::string& line) {
    std::ofstream f(path, std::ios::app);
    f << line;
    if (!f) throw std::runtime_error("cannot append to '" + path + "' (disk full?)");
  }

  // The observations the learner sees: the envs' own, or normalised copies.
  const std::uint8_t* current_obs() const { return obs_norm ? norm_obs.data() : envs->obs(); }
  const std::uint8_t* final_obs(int i) const { return obs_norm ? norm_final.data() + ob * i : envs->final_obs(i); }

  // After a reset (after_step false) or a step: counts each new observation into the normaliser
  // (an ended episode's final one first, then the next episode's first, as a per-env wrapper sees
  // them) and refreshes the normalised copies. count false only refreshes them (after a resume).
  void observe(bool after_step, bool count) {
    if (!obs_norm) return;
    const std::size_t d = spec.obs_size();
    for (int i = 0; i < N; ++i) {
      const auto* o = reinterpret_cast<const float*>(envs->obs() + ob * i);
      const bool ended = after_step && (envs->results()[i].terminated || envs->results()[i].truncated);
      if (ended) {
        const auto* f = reinterpret_cast<const float*>(envs->final_obs(i));
        if (count) obs_norm->update(f);
        obs_norm->normalize(f, reinterpret_cast<float*>(norm_final.data()) + d * i);
      }
      if (count) obs_norm->update(o);
      obs_norm->normalize(o, reinterpret_cast<float*>(norm_obs.data()) + d * i);
    }
  }

  double elapsed() const { return elapsed_before + std::chrono::duration<double>(clock_type::now() - start).count(); }

  // Samples actions for the observation rows at obs_row, writing u, log p and V.
  void act(const std::uint8_t* obs_rows, float* u, float* lp, float* v) {
    model->load_obs(obs_rows, N);
    model->forward(false);
    const Matf& pi = model->policy_out();
    const int A = model->action_dim();
    for (int i = 0; i < N; ++i) {
      const float* row = pi.row(i).data();
      float* ui = u + static_cast<std::size_t>(i) * aw;
      if (spec.discrete()) {
        const double lse = log_sum_exp(row, A);
        double x = uniform(rng), acc = 0;
        int k = A - 1;
        for (int j = 0; j < A; ++j) {
          acc += std::exp(row[j] - lse);
          if (x < acc) {
            k = j;
            break;
          }
        }
        ui[0] = static_cast<float>(k);
        env_actions[i] = static_cast<float>(k);
      } else {
        const auto ls = model->log_std();
        float a[16];
        for (int j = 0; j < A; ++j) {
          ui[j] = row[j] + std::exp(ls[j]) * normal(rng);
          a[j] = cfg.distribution == "tanh_gaussian" ? std::tanh(ui[j]) : std::clamp(ui[j], -1.f, 1.f);
        }
        to_env_action(spec, a, env_actions.data() + static_cast<std::size_t>(i) * aw);
      }
      lp[i] = static_cast<float>(policy_log_prob(*model, row, ui));
      v[i] = model->values()(i, 0);
    }
  }

  void collect() {
    std::vector<int> truncated_envs;
    for (int t = 0; t < T; ++t) {
      const std::size_t k0 = static_cast<std::size_t>(t) * N;
      std::memcpy(obs.data() + k0 * ob, current_obs(), ob * N);
      act(obs.data() + k0 * ob, actions.data() + k0 * aw, logp.data() + k0, values.data() + k0);
      envs->step(env_actions.data());
      observe(true, true);
      global_step += N;
      truncated_envs.clear();
      for (int i = 0; i < N; ++i) {
        const env::EnvStep& r = envs->results()[i];
        double rew = r.reward;
        if (cfg.scale_rewards) {
          disc_ret[i] = disc_ret[i] * cfg.gamma + r.reward;
          ret_std.update(disc_ret[i]);
          rew = r.reward / std::sqrt(ret_std.var + 1e-8);
        }
        if (cfg.reward_clip > 0) rew = std::clamp(rew, -cfg.reward_clip, cfg.reward_clip);
        rewards[k0 + i] = static_cast<float>(rew);
        term[k0 + i] = r.terminated;
        trunc[k0 + i] = r.truncated && !r.terminated;
        if (r.terminated || r.truncated) disc_ret[i] = 0;
        if (r.truncated && !r.terminated) truncated_envs.push_back(i);
        if (r.episode_done) {
          ++episodes;
          recent.push_back(r.episode_return);
          if (recent.size() > 20) recent.pop_front();
          append(dir + "/episodes.csv", fmt::format("{},{},{},{:.4f},{},{}\n", update, global_step, i, r.episode_return,
                                                    r.episode_length, int(r.lap_finished.value_or(false))));
        }
      }
      if (!truncated_envs.empty()) {  // V(final observation) for the time-limit bootstrap
        std::vector<std::uint8_t> fo(ob * truncated_envs.size());
        for (std::size_t j = 0; j < truncated_envs.size(); ++j)
          std::memcpy(fo.data() + j * ob, final_obs(truncated_envs[j]), ob);
        model->load_obs(fo.data(), static_cast<int>(truncated_envs.size()));
        model->forward(false);
        for (std::size_t j = 0; j < truncated_envs.size(); ++j)
          final_values[k0 + truncated_envs[j]] = model->values()(static_cast<Eigen::Index>(j), 0);
      }
    }
  }

  struct UpdateStats {
    LossStats loss;
    optim::StepDiagnostics diag;
    double grad_norm = 0, explained_var = 0;
    int epochs_done = 0, minibatches = 0;
    bool nonfinite = false;
    std::string nonfinite_what;
    PlasticityStats plasticity;  // before the update
    double weight_change = 0;    // by the update
  };

  // The loss and gradient of one minibatch. With two or more threads the minibatch is split in two
  // halves computed side by side, one by the model and one by a replica holding a copy of its
  // parameters, each on one thread (data parallel: the GEMMs of a 128-sample half are too small to
  // gain from two threads each). The halves' gradients are summed in a fixed order, so a run is
  // deterministic for a given thread count.
  LossStats minibatch_loss(const Minibatch& batch, const LossConfig& lc) {
    model->zero_grad();
    if (!replica || batch.size < 2) return ppo_loss(*model, batch, lc, true);
    const auto p = model->params();
    std::copy(p.begin(), p.end(), replica->params().begin());
    replica->zero_grad();
    const int h = batch.size / 2;
    const Minibatch first = slice(batch, 0, h, ob, aw), second = slice(batch, h, batch.size - h, ob, aw);
    LossStats parts[2];
    std::exception_ptr error[2];
#pragma omp parallel for num_threads(2) schedule(static, 1)
    for (int t = 0; t < 2; ++t) {
      try {
        parts[t] = ppo_loss(t == 0 ? *model : *replica, t == 0 ? first : second, lc, true, batch.size);
      } catch (...) {
        error[t] = std::current_exception();
      }
    }
    for (const auto& e : error)
      if (e) std::rethrow_exception(e);
    auto g = model->grads();
    const auto g2 = replica->grads();
    for (std::size_t i = 0; i < g.size(); ++i) g[i] += g2[i];
    return parts[0] += parts[1];
  }

  UpdateStats learn() {
    std::vector<float> last_v(N);
    model->load_obs(current_obs(), N);
    model->forward(false);
    for (int i = 0; i < N; ++i) last_v[i] = model->values()(i, 0);
    if (cfg.fault == "no_truncation_bootstrap")  // breakage: a time limit treated as a terminal state
      for (std::size_t k = 0; k < trunc.size(); ++k)
        if (trunc[k]) term[k] = 1, trunc[k] = 0;
    GaeInput g{T, N, rewards.data(), values.data(), term.data(), trunc.data(), final_values.data(), last_v.data(),
               cfg.gamma, cfg.gae_lambda};
    compute_gae(g, adv.data(), ret.data());
    if (cfg.fault == "flip_advantage")  // breakage: the policy climbs away from good actions
      for (auto& a : adv) a = -a;
    std::vector<float> adv_used = adv;  // the rollout's advantages as the loss sees them
    if (cfg.norm_adv && cfg.norm_adv_over == "batch") standardize(adv_used);

    UpdateStats st;
    const int B = N * T, mb = B / cfg.minibatches;
    std::vector<int> idx(B);
    std::iota(idx.begin(), idx.end(), 0);
    std::vector<std::uint8_t> mobs(ob * mb);
    std::vector<float> mact(static_cast<std::size_t>(mb) * aw), mlogp(mb), madv(mb), mret(mb), mval(mb);
    const LossConfig lc{cfg.clip, cfg.value_coef, cfg.entropy_coef, cfg.clip_value};
    for (int epoch = 0; epoch < cfg.epochs; ++epoch) {
      std::shuffle(idx.begin(), idx.end(), rng);
      bool stop = false;
      for (int m = 0; m + mb <= B; m += mb) {
        for (int j = 0; j < mb; ++j) {
          const int k = idx[m + j];
          std::memcpy(mobs.data() + j * ob, obs.data() + static_cast<std::size_t>(k) * ob, ob);
          std::memcpy(mact.data() + static_cast<std::size_t>(j) * aw, actions.data() + static_cast<std::size_t>(k) * aw,
                      sizeof(float) * aw);
          mlogp[j] = logp[k], madv[j] = adv_used[k], mret[j] = ret[k], mval[j] = values[k];
        }
        if (cfg.norm_adv && cfg.norm_adv_over == "minibatch") standardize(madv);
        const Minibatch batch{mb, mobs.data(), mact.data(), mlogp.data(), madv.data(), mret.data(), mval.data()};
        const LossStats ls = minibatch_loss(batch, lc);
        const double gn = cfg.max_grad_norm > 0 ? optim::clip_grad_norm(model->grads(), cfg.max_grad_norm)
                                                : optim::global_norm(model->grads());
        if (!std::isfinite(ls.loss) || !std::isfinite(gn)) {
          st.nonfinite = true;
          st.nonfinite_what = fmt::format("loss {} (policy {}, value {}), gradient norm {} at update {}, epoch {}",
                                          ls.loss, ls.policy_loss, ls.value_loss, gn, update, epoch);
          return st;
        }
        const optim::StepDiagnostics d = opt->step(model->params(), model->grads());
        ++st.minibatches;
        st.loss.policy_loss += ls.policy_loss, st.loss.value_loss += ls.value_loss, st.loss.entropy += ls.entropy;
        st.loss.approx_kl += ls.approx_kl, st.loss.clip_frac += ls.clip_frac;
        st.grad_norm += gn;
        st.diag.update_norm += d.update_norm;
        st.diag.max_step_over_lr = std::max(st.diag.max_step_over_lr, d.max_step_over_lr);
        st.diag.frac_step_exceeds_lr += d.frac_step_exceeds_lr;
        if (cfg.target_kl > 0 && ls.approx_kl > cfg.target_kl) {
          stop = true;
          break;
        }
      }
      st.epochs_done = epoch + 1;
      if (stop) break;
    }
    const double n = std::max(1, st.minibatches);
    st.loss.policy_loss /= n, st.loss.value_loss /= n, st.loss.entropy /= n, st.loss.approx_kl /= n;
    st.loss.clip_frac /= n, st.grad_norm /= n, st.diag.update_norm /= n, st.diag.frac_step_exceeds_lr /= n;
    double mr = 0, vr = 0, md = 0, vd = 0;
    for (int k = 0; k < B; ++k) mr += ret[k], md += ret[k] - values[k];
    mr /= B, md /= B;
    for (int k = 0; k < B; ++k) vr += (ret[k] - mr) * (ret[k] - mr), vd += (ret[k] - values[k] - md) * (ret[k] - values[k] - md);
    st.explained_var = vr > 0 ? 1 - vd / vr : NAN;
    return st;
  }

  double recent_return() const {
    if (recent.empty()) return NAN;
    return std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size();
  }

  void log_update(const UpdateStats& s, double sps, double rollout_s, double learn_s) {
    const double time = elapsed();
    const auto& l = s.loss;
    const PlasticityStats& p = s.plasticity;
    std::string weights;
    for (double w : p.mean_abs_w) weights += fmt::format(",{:.6g}", w);
    for (double w : value_weights()) weights += fmt::format(",{:.6g}", w);
    append(dir + "/updates.csv",
           fmt::format("{},{},{:.2f},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},"
                       "{:.4f},{},{:.4f},{:.4f},{:.6g},{},{:.6g},{:.6g}{}\n",
                       update, global_step, time, sps, opt->lr(), l.policy_loss, l.value_loss, l.entropy, l.approx_kl,
                       l.clip_frac, s.explained_var, s.grad_norm, s.diag.update_norm, s.diag.max_step_over_lr,
                       s.diag.frac_step_exceeds_lr, s.epochs_done, recent_return(), episodes, rollout_s, learn_s,
                       p.dead_frac, p.approx_rank, p.effective_rank, s.weight_change, weights));
    auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("null"); };
    append(dir + "/updates.jsonl",
           fmt::format("{{\"update\":{},\"step\":{},\"time_s\":{:.2f},\"steps_per_s\":{:.1f},\"lr\":{},\"policy_loss\":{},"
                       "\"value_loss\":{},\"entropy\":{},\"approx_kl\":{},\"clip_frac\":{},\"explained_variance\":{},"
                       "\"grad_norm\":{},\"update_norm\":{},\"max_step_over_lr\":{},\"frac_step_exceeds_lr\":{},"
                       "\"recent_return\":{},\"episodes\":{},\"dead_frac\":{},\"approx_rank\":{},\"effective_rank\":{},"
                       "\"weight_change\":{}}}\n",
                       update, global_step, time, sps, num(opt->lr()), num(l.policy_loss), num(l.value_loss),
                       num(l.entropy), num(l.approx_kl), num(l.clip_frac), num(s.explained_var), num(s.grad_norm),
                       num(s.diag.update_norm), num(s.diag.max_step_over_lr), num(s.diag.frac_step_exceeds_lr),
                       num(recent_return()), episodes, num(p.dead_frac), num(p.approx_rank), num(p.effective_rank),
                       num(s.weight_change)));
  }

  // The config evaluations use: under a friction schedule, the friction the training env is on now.
  PpoConfig eval_config() {
    PpoConfig c = cfg;
    if (cfg.friction_change_every > 0)
      if (const auto* e = dynamic_cast<const env::LocomotionEnv*>(&envs->env(0))) c.floor_friction = e->floor_friction();
    return c;
  }

  void run_eval() {
    const EvalResult e = evaluate(*model, eval_config(), cfg.eval_episodes, cfg.eval_seed, "", false, 0, obs_norm.get());
    last_eval = e.mean();
    last_eval_step = global_step;
    double mn = 1e300, mx = -1e300;
    for (double r : e.returns) mn = std::min(mn, r), mx = std::max(mx, r);
    append(dir + "/eval.csv", fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{}\n", update, global_step, e.mean(),
                                          e.std(), mn, mx, e.lap_rate(), e.returns.size()));
    plot();
  }

  static std::vector<std::vector<double>> read_rows(const std::string& path) { return read_csv_table(path).rows; }

  void plot() {
    Series ev{"eval (held-out tracks, deterministic)", {}, {}, {200, 60, 30}, 2, {}, {}};
    for (const auto& v : read_rows(dir + "/eval.csv")) {
      if (v.size() < 4) continue;
      ev.x.push_back(v[1]), ev.y.push_back(v[2]), ev.y_lo.push_back(v[2] - v[3]), ev.y_hi.push_back(v[2] + v[3]);
    }
    Series tr{"training episodes (moving mean of 20)", {}, {}, {60, 160, 60}, 1, {}, {}};
    std::deque<double> win;
    for (const auto& v : read_rows(dir + "/episodes.csv")) {
      if (v.size() < 4) continue;
      win.push_back(v[3]);
      if (win.size() > 20) win.pop_front();
      tr.x.push_back(v[1]), tr.y.push_back(std::accumulate(win.begin(), win.end(), 0.0) / win.size());
    }
    write_line_plot(dir + "/curve.png", fmt::format("PPO on {} ({}), seed {}", cfg.env, cfg.optimizer, cfg.seed),
                    "agent steps", "return", {tr, ev});
  }

  void checkpoint() {
    std::ostringstream out(std::ios::binary);
    out.write(kCkptMagic, sizeof kCkptMagic);
    const std::string yaml = to_yaml(cfg);
    auto put_str = [&](const std::string& s) {
      const std::uint64_t n = s.size();
      out.write(reinterpret_cast<const char*>(&n), sizeof n);
      out.write(s.data(), static_cast<std::streamsize>(n));
    };
    auto put = [&](auto v) { out.write(reinterpret_cast<const char*>(&v), sizeof v); };
    put_str(yaml);
    put(update), put(global_step), put(episodes), put(next_eval), put(next_ckpt), put(elapsed()), put(last_eval), put(last_eval_step);
    std::ostringstream r;
    r << rng << ' ' << normal << ' ' << uniform;
    put_str(r.str());
    put(ret_std.mean), put(ret_std.var), put(ret_std.count);
    for (double d : disc_ret) put(d);
    put(static_cast<std::uint64_t>(recent.size()));
    for (double d : recent) put(d);
    if (obs_norm) obs_norm->save(out);
    model->save(out);
    opt->save_state(out);
    envs->save_state(out);
    env::write_file_atomic(dir + "/checkpoint.bin", out.str());
    std::ostringstream weights(std::ios::binary);
    model->save(weights);
    if (obs_norm) obs_norm->save(weights);  // a policy on normalised inputs needs its normaliser
    env::write_file_atomic(dir + "/model.bin", weights.str());  // what ppo-eval and results/ use
  }

  void restore() {
    std::ifstream in(dir + "/checkpoint.bin", std::ios::binary);
    if (!in) throw std::runtime_error("--resume: no checkpoint.bin in '" + dir + "'");
    auto fail = [&](const std::string& what) {
      throw std::runtime_error(dir + "/checkpoint.bin: " + what + "; the run cannot resume from it");
    };
    char magic[8];
    if (!in.read(magic, 8) || std::memcmp(magic, kCkptMagic, 8) != 0) fail("not a Kerb checkpoint");
    auto get_str = [&] {
      std::uint64_t n = 0;
      if (!in.read(reinterpret_cast<char*>(&n), sizeof n) || n > (1u << 24)) fail("truncated or corrupted");
      std::string s(n, '\0');
      if (!in.read(s.data(), static_cast<std::streamsize>(n))) fail("truncated");
      return s;
    };
    auto get = [&](auto& v) {
      if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) fail("truncated");
    };
    // A checkpoint from an older Kerb lacks the config keys added since; they take their defaults,
    // as they do when its config.yaml is read, so only a real difference stops the resume.
    std::string was = get_str();
    try {
      PpoConfig stored = defaults_for(cfg.env, cfg.continuous);
      apply_yaml_text(stored, was, dir + "/checkpoint.bin");
      was = to_yaml(stored);
    } catch (const std::exception&) {  // not a config we can read: compared as stored, and named below
    }
    const std::string now = to_yaml(cfg);
    if (was != now) {
      std::stringstream a(was), b(now);
      std::string la, lb;
      while (std::getline(a, la) && std::getline(b, lb))
        if (la != lb) fail("it was made with '" + la + "' but the config now says '" + lb + "'");
      fail("its config differs from the current one");
    }
    double el = 0;
    get(update), get(global_step), get(episodes), get(next_eval), get(next_ckpt), get(el), get(last_eval), get(last_eval_step);
    elapsed_before = el;
    std::istringstream r(get_str());
    r >> rng >> normal >> uniform;
    get(ret_std.mean), get(ret_std.var), get(ret_std.count);
    for (double& d : disc_ret) get(d);
    std::uint64_t nr = 0;
    get(nr);
    recent.clear();
    for (std::uint64_t i = 0; i < nr; ++i) {
      double d;
      get(d);
      recent.push_back(d);
    }
    try {
      if (obs_norm) obs_norm->load(in);
      model->load(in);
      opt->load_state(in);
      envs->load_state(in);
      observe(false, false);
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
    for (const char* f : {"/updates.csv", "/episodes.csv", "/eval.csv"}) truncate_rows(dir + f, update, false);
    add_missing_columns(dir + "/updates.csv", updates_header());
    truncate_rows(dir + "/updates.jsonl", update, true);
  }

  void progress(double sps, bool force) {
    const auto now = clock_type::now();
    if (!force && std::chrono::duration<double>(now - last_print).count() < 10) return;
    last_print = now;
    const double frac = std::min(1.0, static_cast<double>(global_step) / cfg.total_steps);
    const double eta = sps > 0 ? std::max(0.0, (cfg.total_steps - global_step) / sps) : 0;
    const std::string line = fmt::format("step {:>9}/{} ({:5.1f}%) | {:6.0f} steps/s | return(20) {:8.2f} | eval {:8.2f} | ETA {:.0f} min",
                                         global_step, cfg.total_steps, 100 * frac, sps, recent_return(), last_eval, eta / 60);
    if (isatty(fileno(stdout))) {
      const int w = 20, filled = static_cast<int>(frac * w);
      std::cout << "\r[" << std::string(filled, '=') << std::string(w - filled, ' ') << "] " << line << std::flush;
    } else {
      std::cout << line << std::endl;
    }
  }

  int run(bool resume, long stop_after) {
    build();
    fs::create_directories(dir);
    if (resume) {
      restore();
      std::cout << fmt::format("resumed '{}' at update {} (step {})\n", dir, update, global_step);
    } else {
      envs->reset(cfg.seed * 1000);  // training tracks: seed*1000 + i + k*num_envs
      observe(false, true);
      next_eval = cfg.eval_every;
      next_ckpt = cfg.checkpoint_every;
      open_logs(true);
    }
    write_metadata(resume);
    std::cout << fmt::format("ppo-train: {} {} | {} | {} envs x {} steps, {} epochs x {} minibatches | {} | out {}\n",
                             cfg.env, spec.discrete() ? "discrete" : "continuous", model->describe(), N, T, cfg.epochs,
                             cfg.minibatches, cfg.optimizer, dir);
    start = last_print = clock_type::now();
    while (update < num_updates) {
      const auto t0 = clock_type::now();
      opt->set_lr(std::max(sched.at(update), 1e-12));
      collect();
      const auto t1 = clock_type::now();
      const PlasticityStats plasticity = measure_policy();
      snapshot_policy(policy_before);
      UpdateStats st = learn();
      st.plasticity = plasticity;
      st.weight_change = policy_change(policy_before);
      const auto t2 = clock_type::now();
      if (st.nonfinite) {
        std::cerr << "\nppo-train: stopped: non-finite " << st.nonfinite_what
                  << ". The last good checkpoint is kept in " << dir << "/checkpoint.bin; lower lr or max_grad_norm "
                  << "and resume, or restart.\n";
        return 3;
      }
      ++update;
      const double sps = static_cast<double>(N) * T / std::chrono::duration<double>(clock_type::now() - t0).count();
      const double rollout_s = std::chrono::duration<double>(t1 - t0).count();
      const double learn_s = std::chrono::duration<double>(t2 - t1).count();
      rollout_total += rollout_s, learn_total += learn_s;
      log_update(st, sps, rollout_s, learn_s);
      if (cfg.eval_every > 0 && global_step >= next_eval) {
        run_eval();
        while (next_eval <= global_step) next_eval += cfg.eval_every;
      }
      if (cfg.checkpoint_every > 0 && global_step >= next_ckpt) {
        checkpoint();
        while (next_ckpt <= global_step) next_ckpt += cfg.checkpoint_every;
      }
      progress(sps, false);
      if (g_pause && update < num_updates) {
        checkpoint();
        std::cout << fmt::format("\nppo-train: paused by a signal at step {}, checkpointed; continue with --resume {}\n",
                                 global_step, dir);
        return kExitPaused;
      }
      if (stop_after > 0 && global_step >= stop_after && update < num_updates) {
        checkpoint();
        std::cout << fmt::format("\nppo-train: paused at step {} (--stop-after); continue with --resume {}\n",
                                 global_step, dir);
        return 0;
      }
    }
    if (last_eval_step != global_step) run_eval();
    checkpoint();
    progress(elapsed() > 0 ? global_step / elapsed() : 0.0, true);  // the final line: the run's mean rate
    std::cout << fmt::format("\nppo-train: done: {} steps in {:.1f} min; final eval {:.2f} over {} held-out {}\n",
                             global_step, elapsed() / 60, last_eval, cfg.eval_episodes,
                             cfg.env == "carracing" ? "tracks" : "episodes");
    const double session = std::chrono::duration<double>(clock_type::now() - start).count();
    if (session > 0)
      std::cout << fmt::format("ppo-train: this session's time: rollouts {:.0f}%, PPO updates {:.0f}%, evaluations, "
                               "checkpoints and logs {:.0f}%\n",
                               100 * rollout_total / session, 100 * learn_total / session,
                               100 * (session - rollout_total - learn_total) / session);
    return 0;
  }
};

Trainer::Trainer(PpoConfig cfg, std::string out_dir, RunInfo info) : impl_(new Impl(std::move(cfg), std::move(out_dir), std::move(info))) {
  validate(impl_->cfg);
}
Trainer::~Trainer() { delete impl_; }
int Trainer::run(bool resume, long stop_after) { return impl_->run(resume, stop_after); }

PpoConfig load_run_config(const std::string& dir) {
  PpoConfig c;
  apply_yaml_file(c, dir + "/config.yaml");
  validate(c);
  return c;
}

}  // namespace kerb::ppo
