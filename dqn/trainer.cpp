#include "dqn/trainer.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "dqn/evaluate.h"
#include "dqn/learner.h"
#include "dqn/replay.h"
#include "env/core/vector_env.h"
#include "ppo/nn/threads.h"
#include "util/binary_io.h"
#include "util/eigen.h"
#include "util/file_io.h"
#include "util/run_files.h"

namespace kerb::dqn {
namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

namespace {

const std::string kMagic = "KERBDQN1";
constexpr long kLogEvery = 1000;  // agent steps per updates.csv row

double seconds(clock_type::time_point a, clock_type::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct Counters {
  long update = 0, step = 0, grad_steps = 0, episodes = 0;
  long next_eval = 0, next_ckpt = 0, next_sync = 0, next_log = 0;
  double elapsed_s = 0, last_eval = NAN;
  long last_eval_step = -1;
};

// Means of the gradient steps since the last updates.csv row.
struct Window {
  double loss = 0, q = 0, td = 0, grad = 0, max_step = 0, frac = 0;
  long n = 0;
  long steps_at_start = 0;
  clock_type::time_point t0 = clock_type::now();
  void add(const TrainStats& s) {
    loss += s.loss, q += s.q_mean, td += s.td_abs_mean, grad += s.grad_norm, frac += s.frac_step_exceeds_lr;
    max_step = std::max(max_step, s.max_step_over_lr);
    ++n;
  }
  double mean(double v) const { return n ? v / n : NAN; }
};

}  // namespace

struct Trainer::Impl {
  DqnConfig cfg;
  std::string dir;
  RunInfo info;
  std::unique_ptr<env::VectorEnv> venv;
  std::unique_ptr<QNetwork> online, target;
  std::unique_ptr<optim::Optimizer> opt;
  std::unique_ptr<FrameReplay> replay;
  std::unique_ptr<Learner> learner;
  std::mt19937_64 rng;
  Counters c;
  std::deque<double> recent;
  std::vector<int> actions;
  std::vector<float> env_actions;
  std::size_t refill = 0;  // transitions the replay must hold again after a resume without it
  Window win;
  clock_type::time_point start;
  double last_sps = 0;

  Impl(DqnConfig cf, std::string d, RunInfo i) : cfg(std::move(cf)), dir(std::move(d)), info(std::move(i)) {}

  void build() {
    nn::set_compute_threads(cfg.threads);
    const DqnConfig& cf = cfg;
    venv = std::make_unique<env::VectorEnv>(
        cfg.num_envs, [cf](int) { return make_env(cf, false); }, cfg.threads);
    const env::EnvSpec& spec = venv->spec();
    online = make_network(cfg, cfg.seed * 4);
    target = make_network(cfg, cfg.seed * 4);
    target->copy_from(*online, 1.0);
    opt = make_optimizer(cfg, online->params().size());
    ReplayConfig rc;
    rc.num_envs = cfg.num_envs, rc.capacity = cfg.buffer_size, rc.stack = spec.obs_shape[0];
    rc.frame_bytes = spec.obs_bytes() / static_cast<std::size_t>(spec.obs_shape[0]);
    rc.n_step = cfg.n_step, rc.gamma = cfg.gamma, rc.prioritized = cfg.prioritized;
    rc.alpha = cfg.priority_alpha, rc.eps = cfg.priority_eps;
    replay = std::make_unique<FrameReplay>(rc);
    learner = std::make_unique<Learner>(cfg, *online, *target, *opt);
    rng.seed(cfg.seed * 1000003 + 29);
    actions.assign(static_cast<std::size_t>(cfg.num_envs), 0);
    env_actions.assign(static_cast<std::size_t>(cfg.num_envs), 0.f);
  }

  double elapsed() const { return c.elapsed_s + seconds(start, clock_type::now()); }
  double recent_return() const {
    return recent.empty() ? NAN : std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size();
  }
  const std::uint8_t* obs_row(int e) const { return venv->obs() + static_cast<std::size_t>(e) * venv->spec().obs_bytes(); }

  void start_episodes() {
    for (int e = 0; e < cfg.num_envs; ++e) replay->start_episode(e, obs_row(e));
  }

  // ε-greedy over the batch of current observations: one uniform draw per env, and a random action
  // drawn only where it is used.
  void act() {
    const double eps = epsilon_at(cfg, c.step);
    online->load_obs(venv->obs(), cfg.num_envs);
    const Matf& q = online->forward(false);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::uniform_int_distribution<int> any(0, online->actions() - 1);
    for (int e = 0; e < cfg.num_envs; ++e) {
      Eigen::Index a = 0;
      q.row(e).maxCoeff(&a);
      actions[e] = u01(rng) < eps ? any(rng) : static_cast<int>(a);
      env_actions[e] = static_cast<float>(actions[e]);
    }
  }

  void record_steps() {
    for (int e = 0; e < cfg.num_envs; ++e) {
      const env::EnvStep& r = venv->results()[e];
      const bool done = r.terminated || r.truncated;
      replay->add_step(e, actions[e], static_cast<float>(r.reward), r.terminated, r.truncated,
                       done ? venv->final_obs(e) : obs_row(e));
      if (!done) continue;  // the vector env reset this one: its row is the next episode's first observation
      replay->start_episode(e, obs_row(e));
      ++c.episodes;
      recent.push_back(r.episode_return);
      if (recent.size() > 20) recent.pop_front();
      util::append_line(dir + "/episodes.csv", util::episode_row(c.update, c.step, e, r.episode_return, r.episode_length,
                                                                 r.lap_finished.value_or(false)));
    }
  }

  // Gradient steps owed at this step; skipped (not owed later) while the replay refills.
  bool learn() {
    if (c.step < cfg.learning_starts) return true;
    const long owed = (c.step - cfg.learning_starts) / cfg.train_every;
    const std::size_t need = std::max(static_cast<std::size_t>(cfg.batch_size), refill);
    if (replay->size() < need) {
      c.grad_steps = owed;
      return true;
    }
    refill = 0;
    const double beta = beta_at(cfg, c.step);
    while (c.grad_steps < owed) {
      try {
        win.add(learner->train_step(*replay, beta, rng));
      } catch (const std::runtime_error& e) {
        std::cerr << "\ndqn-train: stopped: " << e.what() << ". The last good checkpoint is kept in " << dir
                  << "/checkpoint.bin; lower lr or max_grad_norm and resume, or restart.\n";
        return false;
      }
      ++c.grad_steps;
    }
    while (c.step >= c.next_sync) {
      target->copy_from(*online, cfg.tau);
      c.next_sync += cfg.target_sync_every;
    }
    return true;
  }

  static std::string updates_header() {
    return "update,step,time_s,steps_per_s,epsilon,beta,lr,grad_steps,loss,q_mean,td_abs,grad_norm,max_step_over_lr,"
           "frac_step_exceeds_lr,replay,recent_return,episodes";
  }

  void log_row() {
    const auto now = clock_type::now();
    last_sps = static_cast<double>(c.step - win.steps_at_start) / std::max(1e-9, seconds(win.t0, now));
    util::append_line(dir + "/updates.csv",
                      fmt::format("{},{},{:.2f},{:.1f},{:.4f},{:.4f},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.4f},{}\n",
                                  c.update, c.step, elapsed(), last_sps, epsilon_at(cfg, c.step), beta_at(cfg, c.step),
                                  opt->lr(), c.grad_steps, win.mean(win.loss), win.mean(win.q), win.mean(win.td),
                                  win.mean(win.grad), win.n ? win.max_step : NAN, win.mean(win.frac), replay->size(),
                                  recent_return(), c.episodes));
    win = Window{};
    win.steps_at_start = c.step;
  }

  void run_eval() {
    const env::EpisodeScores e = evaluate(*online, cfg, cfg.eval_episodes, cfg.eval_seed);
    c.last_eval = e.mean();
    c.last_eval_step = c.step;
    util::append_line(dir + "/eval.csv", util::eval_row(c.update, c.step, e.returns, e.lap_rate()));
    util::plot_learning_curve(dir, fmt::format("DQN on {} ({}), seed {}", cfg.env, cfg.optimizer, cfg.seed));
  }

  void save_checkpoint() {
    c.elapsed_s = elapsed();
    start = clock_type::now();
    util::write_file_atomic(dir + "/checkpoint.bin", [&](std::ostream& out) {
      util::BinaryWriter w(out);
      w.bytes(kMagic.data(), kMagic.size());
      w.str(to_yaml(cfg));
      for (long v : {c.update, c.step, c.grad_steps, c.episodes, c.next_eval, c.next_ckpt, c.next_sync, c.next_log}) w.pod(v);
      w.pod(c.elapsed_s), w.pod(c.last_eval), w.pod(c.last_eval_step);
      std::ostringstream r;
      r << rng;
      w.str(r.str());
      w.pod(static_cast<std::uint64_t>(recent.size()));
      for (double d : recent) w.pod(d);
      for (double v : {win.loss, win.q, win.td, win.grad, win.max_step, win.frac}) w.pod(v);
      w.pod(win.n), w.pod(win.steps_at_start);
      for (QNetwork* q : {online.get(), target.get()}) w.bytes(q->params().data(), q->params().size() * sizeof(float));
      w.finish("checkpoint");
      opt->save_state(out);
      venv->save_state(out);
      util::BinaryWriter rw(out);
      rw.pod(static_cast<std::uint8_t>(cfg.checkpoint_replay));
      if (cfg.checkpoint_replay) replay->save(rw);
      rw.finish("checkpoint replay");
    });
    std::ostringstream weights(std::ios::binary);
    online->save_weights(weights);
    util::write_file_atomic(dir + "/model.bin", weights.str());
  }

  void load_checkpoint() {
    const std::string path = dir + "/checkpoint.bin";
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("--resume: no checkpoint.bin in '" + dir + "'");
    try {
      util::BinaryReader r(in, "the file");
      r.expect_magic(kMagic, "not a Kerb DQN checkpoint");
      if (r.str("config", 1u << 24) != to_yaml(cfg)) r.fail("made with another config than its config.yaml");
      for (long* v : {&c.update, &c.step, &c.grad_steps, &c.episodes, &c.next_eval, &c.next_ckpt, &c.next_sync, &c.next_log})
        r.get(*v, "counters");
      r.get(c.elapsed_s, "counters"), r.get(c.last_eval, "counters"), r.get(c.last_eval_step, "counters");
      if (c.step < 0 || c.step > cfg.total_steps + cfg.num_envs || c.update < 0 || c.update * cfg.num_envs != c.step ||
          c.grad_steps < 0 || c.grad_steps > c.step || c.episodes < 0 || !std::isfinite(c.elapsed_s) || c.elapsed_s < 0)
        r.fail("corrupted (its counters are impossible for this config)");
      std::istringstream rs(r.str("exploration state", 1u << 16));
      rs >> rng;
      if (!rs) r.fail("corrupted (exploration state)");
      const auto n = r.pod<std::uint64_t>("recent returns");
      if (n > 20) r.fail("corrupted (recent returns)");
      recent.clear();
      for (std::uint64_t i = 0; i < n; ++i) recent.push_back(r.pod<double>("recent returns"));
      for (double* v : {&win.loss, &win.q, &win.td, &win.grad, &win.max_step, &win.frac}) r.get(*v, "log window");
      r.get(win.n, "log window"), r.get(win.steps_at_start, "log window");
      for (QNetwork* q : {online.get(), target.get()}) r.bytes(q->params().data(), q->params().size() * sizeof(float), "weights");
      r.finish();
      opt->load_state(in);
      venv->load_state(in);
      util::BinaryReader rr(in, "the file");
      const bool with_replay = rr.pod<std::uint8_t>("replay") != 0;
      if (with_replay) replay->load(rr);
      rr.finish();
      if (!with_replay) {
        start_episodes();
        refill = static_cast<std::size_t>(std::min(cfg.learning_starts, cfg.buffer_size));
      }
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": " + e.what() + "; the run cannot resume from it");
    }
  }

  int run(bool resume, long stop_after) {
    build();
    fs::create_directories(dir);
    start = clock_type::now();
    if (resume) {
      load_checkpoint();
      for (const char* f : {"/updates.csv", "/episodes.csv", "/eval.csv"}) util::truncate_rows(dir + f, c.update, false);
      util::append_resume(dir, info.command, c.update, c.step);
      std::cout << fmt::format("resumed '{}' at step {}{}\n", dir, c.step,
                               cfg.checkpoint_replay ? "" : " (the replay buffer refills before learning goes on)");
    } else {
      venv->reset(cfg.seed * 1000);  // training tracks: seed*1000 + i + k*num_envs
      start_episodes();
      c.next_eval = cfg.eval_every, c.next_ckpt = cfg.checkpoint_every, c.next_sync = cfg.learning_starts;
      c.next_log = kLogEvery;
      util::write_file_atomic(dir + "/config.yaml", to_yaml(cfg));
      util::write_run_json(dir, info.command, online->describe());
      util::write_file_atomic(dir + "/updates.csv", updates_header() + "\n");
      util::write_file_atomic(dir + "/episodes.csv", std::string(util::kEpisodesHeader) + "\n");
      util::write_file_atomic(dir + "/eval.csv", std::string(util::kEvalHeader) + "\n");
    }
    std::cout << fmt::format("dqn-train: {} (5 actions) | {} | {} envs | replay {} ({:.2f} GB){} | {}-step {} | out {}\n",
                             cfg.env, online->describe(), cfg.num_envs, replay->capacity(),
                             replay->capacity() * (replay->obs_bytes() / cfg.frame_stack + 24) / 1e9,
                             cfg.prioritized ? " prioritized" : "", cfg.n_step, cfg.double_dqn ? "Double DQN" : "DQN", dir);
    if (!resume) win.steps_at_start = c.step;
    win.t0 = clock_type::now();
    util::Progress progress(cfg.total_steps);
    while (c.step < cfg.total_steps) {
      act();
      venv->step(env_actions.data());
      ++c.update;
      c.step += cfg.num_envs;
      record_steps();
      if (!learn()) return 3;
      if (c.step >= c.next_log) {
        log_row();
        while (c.next_log <= c.step) c.next_log += kLogEvery;
      }
      if (cfg.eval_every > 0 && c.step >= c.next_eval) {
        run_eval();
        while (c.next_eval <= c.step) c.next_eval += cfg.eval_every;
      }
      const bool more = c.step < cfg.total_steps;
      if (cfg.checkpoint_every > 0 && c.step >= c.next_ckpt && more) {
        save_checkpoint();
        while (c.next_ckpt <= c.step) c.next_ckpt += cfg.checkpoint_every;
      }
      progress.print(c.step, last_sps, recent_return(), c.last_eval, false);
      if ((util::pause_requested() || (stop_after > 0 && c.step >= stop_after)) && more) {
        save_checkpoint();
        std::cout << fmt::format("\ndqn-train: paused at step {}{}, checkpointed; continue with --resume {}\n", c.step,
                                 util::pause_requested() ? " by a signal" : " (--stop-after)", dir);
        return util::pause_requested() ? util::kExitPaused : 0;
      }
    }
    if (c.last_eval_step != c.step) run_eval();
    save_checkpoint();
    progress.print(c.step, c.elapsed_s > 0 ? c.step / c.elapsed_s : 0.0, recent_return(), c.last_eval, true);
    std::cout << fmt::format("\ndqn-train: done: {} steps in {:.1f} min; final eval {:.2f} over {} held-out tracks\n",
                             c.step, c.elapsed_s / 60, c.last_eval, cfg.eval_episodes);
    return 0;
  }
};

Trainer::Trainer(DqnConfig cfg, std::string out_dir, RunInfo info)
    : impl_(std::make_unique<Impl>(std::move(cfg), std::move(out_dir), std::move(info))) {
  validate(impl_->cfg);
}
Trainer::~Trainer() = default;
int Trainer::run(bool resume, long stop_after) { return impl_->run(resume, stop_after); }

DqnConfig load_run_config(const std::string& dir) {
  DqnConfig c;
  apply_yaml_file(c, dir + "/config.yaml");
  validate(c);
  return c;
}

}  // namespace kerb::dqn
