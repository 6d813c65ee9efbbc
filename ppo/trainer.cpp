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

#include "ppo/nn/threads.h"
#include "util/eigen.h"
#include <omp.h>
#include <fmt/format.h>

#include "env/mujoco/locomotion_env.h"
#include "optim/adam.h"
#include "optim/schedule.h"
#include "ppo/actor_critic.h"
#include "ppo/checkpoint.h"
#include "ppo/evaluate.h"
#include "ppo/faults.h"
#include "ppo/plasticity.h"
#include "ppo/policy.h"
#include "ppo/rollout.h"
#include "ppo/run_log.h"
#include "ppo/update.h"

namespace kerb::ppo {
using clock_type = std::chrono::steady_clock;

namespace {
double seconds(clock_type::time_point a, clock_type::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

struct Trainer::Impl {
  PpoConfig cfg;
  std::string dir;
  RunInfo info;
  // The learner: the model, its data-parallel replica (threads >= 2), the optimizer and its
  // schedule, and the random stream of action sampling and shuffles.
  std::unique_ptr<RolloutCollector> collector;
  std::unique_ptr<ActorCritic> model, replica;
  std::unique_ptr<optim::Adam> opt;
  optim::Schedule sched;
  SamplingRng rng;
  std::unique_ptr<Rollout> rollout;
  UpdateHooks hooks;
  long num_updates = 0;
  // The run's state beyond the networks, and its files.
  RunCounters counters;
  std::deque<double> recent;  // the last 20 training returns
  std::unique_ptr<RunLog> log;
  std::vector<float> policy_before;
  clock_type::time_point start;
  double rollout_total = 0, learn_total = 0;  // seconds collecting and updating this session
  double last_sps = 0;                        // the last update's agent steps per second

  Impl(PpoConfig c, std::string d, RunInfo i) : cfg(std::move(c)), dir(std::move(d)), info(std::move(i)) {}

  RunState state() { return {cfg, counters, rng, recent, *collector, *model, *opt}; }

  void build() {
    nn::set_compute_threads(cfg.threads);
    collector = std::make_unique<RolloutCollector>(cfg);
    const env::EnvSpec& spec = collector->spec();
    if (cfg.env == "carracing" && spec.discrete() == cfg.continuous) throw std::logic_error("spec mismatch");
    model = std::make_unique<ActorCritic>(spec, cfg);
    if (cfg.threads >= 2) {
      replica = std::make_unique<ActorCritic>(spec, cfg);
      omp_set_max_active_levels(1);  // inside a half, layers and GEMMs run on their own thread
    }
    opt = std::make_unique<optim::Adam>(model->params().size(), adam_config(cfg));
    const long batch = static_cast<long>(cfg.num_envs) * cfg.rollout_steps;
    num_updates = (cfg.total_steps + batch - 1) / batch;
    sched = {optim::parse_schedule(cfg.lr_schedule), cfg.lr, num_updates};
    rollout = std::make_unique<Rollout>(cfg.rollout_steps, cfg.num_envs, spec.obs_bytes(), model->head().action_width());
    if (units_only_in_output(model->policy_trunk()))
      rollout->features.resize(rollout->size(), model->policy_trunk().output_shape().size());
    hooks = fault_hooks(cfg.fault);
    rng = SamplingRng(cfg.seed * 1000003 + 17);
    log = std::make_unique<RunLog>(dir, cfg,
                                   mean_abs_weights(model->policy_trunk()).size() + mean_abs_weights(model->policy_head()).size(),
                                   value_weights().size());
  }

  double elapsed() const { return counters.elapsed_s + seconds(start, clock_type::now()); }

  double recent_return() const {
    if (recent.empty()) return NAN;
    return std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size();
  }

  std::vector<double> value_weights() const {
    std::vector<double> w = model->value_trunk() ? mean_abs_weights(*model->value_trunk()) : std::vector<double>{};
    for (double x : mean_abs_weights(model->value_head())) w.push_back(x);
    return w;
  }

  // The policy's hidden units on the last (up to) 1000 observations of the rollout just collected,
  // which the unchanged policy acted on: Dohare's window of recent inputs. A pixel trunk's units
  // are its output, which the rollout kept from acting (a second pass was ~11% of an iteration).
  PlasticityStats measure_policy() {
    const int rows = std::min(rollout->size(), 1000);
    if (rollout->features.rows() > 0)
      return measure_plasticity_of_output(model->policy_trunk(), model->policy_head(), rollout->features.bottomRows(rows));
    model->load_obs(rollout->obs_row(rollout->size() - rows), rows);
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

  // The config evaluations use: under a friction schedule, the friction the training env is on now.
  PpoConfig eval_config() {
    PpoConfig c = cfg;
    if (cfg.friction_change_every > 0)
      if (const auto* e = dynamic_cast<const env::LocomotionEnv*>(&collector->envs().env(0))) c.floor_friction = e->floor_friction();
    return c;
  }

  void run_eval() {
    const EvalResult e = evaluate(*model, eval_config(), cfg.eval_episodes, cfg.eval_seed, "", false, 0,
                                  collector->obs_normalizer());
    counters.last_eval = e.mean();
    counters.last_eval_step = counters.global_step;
    log->eval(counters.update, counters.global_step, e);
  }

  void checkpoint() {
    counters.elapsed_s = elapsed();
    start = clock_type::now();
    save_checkpoint(dir, state());
  }

  // Rollout, plasticity measures, update, logs: one PPO iteration. False on a non-finite loss.
  bool iterate() {
    const auto t0 = clock_type::now();
    opt->set_lr(std::max(sched.at(counters.update), 1e-12));
    if (!log_std_learned(cfg)) {  // linear, the one schedule; iterate() runs only for update < num_updates
      const double progress = static_cast<double>(counters.update) / num_updates;
      const auto v = static_cast<float>(cfg.log_std_init + (cfg.log_std_final - cfg.log_std_init) * progress);
      for (float& ls : model->log_std()) ls = v;
    }
    std::vector<FinishedEpisode> ended;
    // On two threads each runs the policy on half of the envs and steps them: no barrier per step.
    const bool lanes = replica && collector->lanes_possible(*model);
    collector->collect(*model, rng, *rollout, counters.global_step, ended,
                       lanes ? RolloutCollector::Batches::kLanes : RolloutCollector::Batches::kOneBatch, replica.get());
    for (const FinishedEpisode& e : ended) {
      ++counters.episodes;
      recent.push_back(e.ret);
      if (recent.size() > 20) recent.pop_front();
      log->episode(counters.update, e);
    }
    const auto t1 = clock_type::now();
    UpdateRecord rec;
    rec.plasticity = measure_policy();
    snapshot_policy(policy_before);
    rec.stats = ppo_update({*model, replica.get(), *opt, rng}, *rollout, cfg, counters.update, hooks);
    rec.weight_change = policy_change(policy_before);
    const auto t2 = clock_type::now();
    if (rec.stats.nonfinite) {
      std::cerr << "\nppo-train: stopped: non-finite " << rec.stats.nonfinite_what
                << ". The last good checkpoint is kept in " << dir << "/checkpoint.bin; lower lr or max_grad_norm "
                << "and resume, or restart.\n";
      return false;
    }
    ++counters.update;
    rec.update = counters.update, rec.step = counters.global_step, rec.episodes = counters.episodes;
    rec.steps_per_s = static_cast<double>(rollout->size()) / seconds(t0, clock_type::now());
    rec.rollout_s = seconds(t0, t1), rec.learn_s = seconds(t1, t2);
    rollout_total += rec.rollout_s, learn_total += rec.learn_s;
    rec.time_s = elapsed(), rec.lr = opt->lr(), rec.recent_return = recent_return();
    rec.value_abs_w = value_weights();
    log->update(rec);
    last_sps = rec.steps_per_s;
    return true;
  }

  int run(bool resume, long stop_after) {
    build();
    start = clock_type::now();
    if (resume) {
      load_checkpoint(dir, state());
      log->resume(info.command, model->describe(), counters.update, counters.global_step);
      std::cout << fmt::format("resumed '{}' at update {} (step {})\n", dir, counters.update, counters.global_step);
    } else {
      collector->reset(cfg.seed * 1000);  // training tracks: seed*1000 + i + k*num_envs
      counters.next_eval = cfg.eval_every;
      counters.next_ckpt = cfg.checkpoint_every;
      log->start(info.command, model->describe());
    }
    std::cout << fmt::format("ppo-train: {} {} | {} | {} envs x {} steps, {} epochs x {} minibatches | {} | out {}\n",
                             cfg.env, collector->spec().discrete() ? "discrete" : "continuous", model->describe(),
                             cfg.num_envs, cfg.rollout_steps, cfg.epochs, cfg.minibatches, cfg.optimizer, dir);
    const auto session_start = clock_type::now();
    start = session_start;
    Progress progress(cfg.total_steps);
    while (counters.update < num_updates) {
      if (!iterate()) return 3;
      if (cfg.eval_every > 0 && counters.global_step >= counters.next_eval) {
        run_eval();
        while (counters.next_eval <= counters.global_step) counters.next_eval += cfg.eval_every;
      }
      if (cfg.checkpoint_every > 0 && counters.global_step >= counters.next_ckpt) {
        checkpoint();
        while (counters.next_ckpt <= counters.global_step) counters.next_ckpt += cfg.checkpoint_every;
      }
      progress.print(counters.global_step, last_sps, recent_return(), counters.last_eval, false);
      const bool more = counters.update < num_updates;
      if (util::pause_requested() && more) {
        checkpoint();
        std::cout << fmt::format("\nppo-train: paused by a signal at step {}, checkpointed; continue with --resume {}\n",
                                 counters.global_step, dir);
        return kExitPaused;
      }
      if (stop_after > 0 && counters.global_step >= stop_after && more) {
        checkpoint();
        std::cout << fmt::format("\nppo-train: paused at step {} (--stop-after); continue with --resume {}\n",
                                 counters.global_step, dir);
        return 0;
      }
    }
    if (counters.last_eval_step != counters.global_step) run_eval();
    checkpoint();
    const double total = counters.elapsed_s;
    progress.print(counters.global_step, total > 0 ? counters.global_step / total : 0.0, recent_return(),
                   counters.last_eval, true);  // the final line: the run's mean rate
    std::cout << fmt::format("\nppo-train: done: {} steps in {:.1f} min; final eval {:.2f} over {} held-out {}\n",
                             counters.global_step, total / 60, counters.last_eval, cfg.eval_episodes,
                             cfg.env == "carracing" ? "tracks" : "episodes");
    const double session = seconds(session_start, clock_type::now());
    if (session > 0)
      std::cout << fmt::format("ppo-train: this session's time: rollouts {:.0f}%, PPO updates {:.0f}%, evaluations, "
                               "checkpoints and logs {:.0f}%\n",
                               100 * rollout_total / session, 100 * learn_total / session,
                               100 * (session - rollout_total - learn_total) / session);
    return 0;
  }
};

Trainer::Trainer(PpoConfig cfg, std::string out_dir, RunInfo info)
    : impl_(std::make_unique<Impl>(std::move(cfg), std::move(out_dir), std::move(info))) {
  validate(impl_->cfg);
}
Trainer::~Trainer() = default;
int Trainer::run(bool resume, long stop_after) { return impl_->run(resume, stop_after); }

PpoConfig load_run_config(const std::string& dir) {
  PpoConfig c;
  apply_yaml_file(c, dir + "/config.yaml");
  validate(c);
  return c;
}

}  // namespace kerb::ppo
