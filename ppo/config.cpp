#include "ppo/config.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "env/core/data_dir.h"
#include "env/mujoco/locomotion.h"
#include "util/config_registry.h"

namespace kerb::ppo {
namespace {

bool listed(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joined(const std::vector<std::string>& names) { return fmt::format("{}", fmt::join(names, ", ")); }

// The config holds a task's canonical name only, so run directories and study files name it one way.
bool is_locomotion(const std::string& env) { return listed(env::locomotion_task_names(), env); }

const util::KeyRegistry<PpoConfig>& registry() {
  static const util::KeyRegistry<PpoConfig> r({
      KERB_KEY_STRING(PpoConfig, env, "task: carracing | pendulum | hopper | walker2d | halfcheetah | ant"),
      KERB_KEY_BOOL(PpoConfig, continuous, "carracing: continuous actions (false: the 5 discrete actions)"),
      KERB_KEY_INT(PpoConfig, seed, "run seed: network init, sampling, training tracks seed+i+k*num_envs"),
      KERB_KEY_INT(PpoConfig, total_steps, "agent steps to train, over all envs"),
      KERB_KEY_INT(PpoConfig, num_envs, "parallel envs"),
      KERB_KEY_INT(PpoConfig, threads, "threads: envs step in parallel, and from 2 each minibatch is split in two halves computed side by side"),
      KERB_KEY_INT(PpoConfig, frame_skip, "carracing: frames per agent step"),
      KERB_KEY_INT(PpoConfig, frame_stack, "carracing: stacked 84x84 frames"),
      KERB_KEY_INT(PpoConfig, zoom_frames, "carracing: no-op frames skipped at reset"),
      KERB_KEY_FLOAT(PpoConfig, floor_friction, "MuJoCo tasks: the floor's friction (scales every geom's sliding friction; 1 = the model's)"),
      KERB_KEY_INT(PpoConfig, friction_change_every, "MuJoCo tasks: draw a new floor friction every N steps of each env, at its next reset (0 off; Dohare's SlipperyAnt: 2000000)"),
      KERB_KEY_FLOAT(PpoConfig, friction_low, "MuJoCo tasks: lower end of the log-uniform friction draw"),
      KERB_KEY_FLOAT(PpoConfig, friction_high, "MuJoCo tasks: upper end of the log-uniform friction draw"),
      KERB_KEY_INT(PpoConfig, no_progress_steps, "training aid: end an episode after N agent steps without a new tile (0 off)"),
      KERB_KEY_INT(PpoConfig, wrong_way_steps,
                   "training aid: end an episode, as a crash, after N agent steps driving the lap backwards (0 off)"),
      KERB_KEY_FLOAT(PpoConfig, grass_penalty, "training aid: reward penalty per agent step on grass (0 off)"),
      KERB_KEY_FLOAT(PpoConfig, skip_penalty,
                     "training aid: the learner loses this many tile rewards per tile the car skips, as when it cuts a corner (0 off)"),
      KERB_KEY_INT(PpoConfig, progress_plane, "carracing: an input channel of the agent steps since the last new tile, saturating at N (0 off; also in evaluation)"),
      KERB_KEY_BOOL(PpoConfig, indicator_bar,
                    "carracing: keep the indicator bar (speed, ABS, steering, gyro), the whole frame resized to 84x84 (false: cropped away; also in evaluation)"),
      KERB_KEY_INT(PpoConfig, rollout_steps, "steps per env per update"),
      KERB_KEY_INT(PpoConfig, epochs, "passes over each rollout"),
      KERB_KEY_INT(PpoConfig, minibatches, "minibatches per epoch"),
      KERB_KEY_FLOAT(PpoConfig, gamma, "discount"),
      KERB_KEY_FLOAT(PpoConfig, gae_lambda, "GAE lambda"),
      KERB_KEY_FLOAT(PpoConfig, clip, "PPO ratio clip"),
      KERB_KEY_BOOL(PpoConfig, clip_value, "clip the value loss around the old values"),
      KERB_KEY_FLOAT(PpoConfig, value_coef, "value loss weight"),
      KERB_KEY_FLOAT(PpoConfig, entropy_coef, "entropy bonus weight"),
      KERB_KEY_FLOAT(PpoConfig, max_grad_norm, "global gradient-norm clip (0 off)"),
      KERB_KEY_FLOAT(PpoConfig, target_kl, "stop the update's epochs when approx KL exceeds this (0 off)"),
      KERB_KEY_BOOL(PpoConfig, norm_adv, "normalise advantages (to mean 0, std 1)"),
      KERB_KEY_STRING(PpoConfig, norm_adv_over, "what advantages are normalised over: minibatch (CleanRL) | batch (the rollout, Dohare's)"),
      KERB_KEY_BOOL(PpoConfig, scale_rewards, "divide rewards by the running std of discounted returns"),
      KERB_KEY_FLOAT(PpoConfig, reward_clip, "clip the (scaled) learner's reward to [-c, c] (0 off)"),
      KERB_KEY_BOOL(PpoConfig, norm_obs, "normalise float observations by a running mean and variance (saved with the model)"),
      KERB_KEY_FLOAT(PpoConfig, obs_clip, "clip normalised observations to [-c, c]"),
      KERB_KEY_STRING(PpoConfig, distribution,
                      "continuous policy: gaussian (clipped outside) | tanh_gaussian (squashed) | beta (on the bounds)"),
      KERB_KEY_STRING(PpoConfig, beta_action,
                      "a Beta policy's deterministic action (evaluation): mean a/(a+b) | mode (a-1)/(a+b-2), which reaches the bounds"),
      KERB_KEY_FLOAT(PpoConfig, log_std_init, "initial log std of the Gaussian policy"),
      KERB_KEY_STRING(PpoConfig, log_std_schedule,
                      "learned (a trained parameter) | linear (not trained: log_std_init to log_std_final over the run)"),
      KERB_KEY_FLOAT(PpoConfig, log_std_final, "the Gaussian's log std at the end of a linear log_std_schedule"),
      KERB_KEY_STRING(PpoConfig, trunk, "network trunk: nature (CNN) | mlp"),
      KERB_KEY_FLOAT(PpoConfig, cnn_width, "nature CNN channel multiplier (0.5 = half width)"),
      KERB_KEY_INT(PpoConfig, hidden, "nature CNN fully connected width"),
      KERB_KEY_INT_LIST(PpoConfig, mlp_hidden, "mlp trunk hidden sizes, e.g. 64,64"),
      KERB_KEY_STRING(PpoConfig, activation, "mlp trunk activation: tanh | relu"),
      KERB_KEY_STRING(PpoConfig, init, "weight init: orthogonal (CleanRL's gains) | lecun (N(0, 1/fan_in), zero bias)"),
      KERB_KEY_BOOL(PpoConfig, shared_trunk, "one trunk for policy and value (false: two)"),
      KERB_KEY_STRING(PpoConfig, optimizer, "adam | adam_ppo | nonstationary_adam"),
      KERB_KEY_FLOAT(PpoConfig, lr, "learning rate"),
      KERB_KEY_STRING(PpoConfig, lr_schedule, "constant | linear | cosine"),
      KERB_KEY_FLOAT(PpoConfig, beta1, "Adam beta1 (negative: the preset's)"),
      KERB_KEY_FLOAT(PpoConfig, beta2, "Adam beta2 (negative: the preset's)"),
      KERB_KEY_FLOAT(PpoConfig, eps, "Adam eps (negative: the preset's)"),
      KERB_KEY_FLOAT(PpoConfig, weight_decay, "Adam L2 weight decay"),
      KERB_KEY_INT(PpoConfig, eval_every, "evaluate every N agent steps (0: only at the end)"),
      KERB_KEY_INT(PpoConfig, eval_episodes, "episodes per evaluation (held-out tracks or reset seeds)"),
      KERB_KEY_INT(PpoConfig, eval_seed, "first held-out evaluation seed"),
      KERB_KEY_INT(PpoConfig, checkpoint_every, "checkpoint every N agent steps"),
      KERB_KEY_STRING(PpoConfig, fault, "deliberate breakage for the collapse tests: none | flip_advantage | no_truncation_bootstrap"),
  });
  return r;
}

}  // namespace

const std::vector<KeyInfo>& config_keys() { return registry().keys(); }

void set_key(PpoConfig& cfg, const std::string& key, const std::string& value) { registry().set(cfg, key, value); }

std::string get_key(const PpoConfig& cfg, const std::string& key) { return registry().get(cfg, key); }

void apply_yaml_text(PpoConfig& cfg, const std::string& text, const std::string& source) {
  registry().apply_yaml_text(cfg, text, source);
}

std::vector<std::string> recipe_names() {
  return {"cleanrl", "dohare", "carracing_4m", "carracing_cnn", "carracing_cnn_skips"};
}

std::string recipe_path(const std::string& name) {
  if (!listed(recipe_names(), name))
    throw std::invalid_argument("unknown recipe '" + name + "'; the recipes are " + joined(recipe_names()));
  return env::data_dir(env::DataKind::kRecipes) + "/" + name + ".yaml";
}

std::string resolve_config_path(const std::string& arg) {
  std::error_code ec;
  if (std::filesystem::exists(arg, ec)) return arg;
  if (listed(recipe_names(), arg)) return recipe_path(arg);
  throw std::invalid_argument("cannot open config file '" + arg + "' (nor is it a recipe: " + joined(recipe_names()) + ")");
}

void apply_yaml_file(PpoConfig& cfg, const std::string& path) { registry().apply_yaml_file(cfg, path); }

void validate(const PpoConfig& c) {
  auto need = [](bool ok, const std::string& key, const std::string& what) {
    if (!ok) throw std::invalid_argument("config key '" + key + "' " + what);
  };
  // The CarRacing-only keys: any value but their off state on another task is an error.
  auto carracing_only = [&](bool used, const std::string& key) {
    need(!used || c.env == "carracing", key, "is for carracing, not " + c.env);
  };
  need(c.env == "carracing" || c.env == "pendulum" || is_locomotion(c.env), "env",
       "must be carracing, pendulum, hopper, walker2d, halfcheetah or ant, got '" + c.env + "'");
  need(c.total_steps > 0 && c.total_steps <= 1'000'000'000'000, "total_steps", "must be in [1, 1e12]");
  need(c.num_envs >= 1 && c.num_envs <= 1024, "num_envs", "must be in [1, 1024]");
  need(c.threads >= 1 && c.threads <= 64, "threads", "must be in [1, 64]");
  need(c.frame_skip >= 1 && c.frame_skip <= 1000, "frame_skip", "must be in [1, 1000]");
  need(c.frame_stack >= 1 && c.frame_stack <= 16, "frame_stack", "must be in [1, 16]");
  need(c.zoom_frames >= 0 && c.zoom_frames <= 100'000, "zoom_frames", "must be in [0, 100000]");
  need(c.no_progress_steps >= 0, "no_progress_steps", "must be >= 0 (0 off)");
  need(c.wrong_way_steps >= 0, "wrong_way_steps", "must be >= 0 (0 off)");
  carracing_only(c.wrong_way_steps != 0, "wrong_way_steps");
  need(c.skip_penalty >= 0 && c.skip_penalty <= 100, "skip_penalty", "must be in [0, 100] tile rewards (0 off)");
  carracing_only(c.skip_penalty != 0, "skip_penalty");
  need(c.progress_plane >= 0 && c.progress_plane <= 100'000, "progress_plane", "must be in [0, 100000] (0 off)");
  carracing_only(c.progress_plane != 0, "progress_plane");
  carracing_only(c.indicator_bar, "indicator_bar");
  need(c.floor_friction > 0 && c.floor_friction <= 100, "floor_friction", "must be in (0, 100]");
  need(c.friction_change_every >= 0, "friction_change_every", "must be >= 0 (0 off)");
  need(c.friction_low > 0 && c.friction_high >= c.friction_low && c.friction_high <= 100, "friction_low",
       "and friction_high must satisfy 0 < friction_low <= friction_high <= 100");
  need((c.floor_friction == 1.0 && c.friction_change_every == 0) || is_locomotion(c.env), "floor_friction",
       "and friction_change_every are for the MuJoCo tasks, not " + c.env);
  need(c.rollout_steps >= 1 && c.rollout_steps <= 1'000'000, "rollout_steps", "must be in [1, 1e6]");
  need(c.epochs >= 1 && c.epochs <= 10'000, "epochs", "must be in [1, 10000]");
  need(static_cast<long>(c.num_envs) * c.rollout_steps <= 100'000'000, "rollout_steps",
       "times num_envs must be at most 1e8 (one rollout is held in memory)");
  need(c.minibatches >= 1 && c.minibatches <= c.num_envs * c.rollout_steps, "minibatches",
       "must be in [1, num_envs * rollout_steps]");
  need(c.gamma > 0 && c.gamma <= 1, "gamma", "must be in (0, 1]");
  need(c.gae_lambda >= 0 && c.gae_lambda <= 1, "gae_lambda", "must be in [0, 1]");
  need(c.clip > 0, "clip", "must be > 0 (values >= 1 in effect disable the ratio clip)");
  need(c.value_coef >= 0, "value_coef", "must be >= 0");
  need(c.entropy_coef >= 0, "entropy_coef", "must be >= 0");
  need(c.max_grad_norm >= 0, "max_grad_norm", "must be >= 0 (0 off)");
  need(c.target_kl >= 0, "target_kl", "must be >= 0 (0 off)");
  need(c.norm_adv_over == "minibatch" || c.norm_adv_over == "batch", "norm_adv_over", "must be minibatch or batch");
  need(c.distribution == "gaussian" || c.distribution == "tanh_gaussian" || c.distribution == "beta", "distribution",
       "must be gaussian, tanh_gaussian or beta");
  need(c.beta_action == "mean" || c.beta_action == "mode", "beta_action", "must be mean or mode");
  need(c.log_std_init > -10 && c.log_std_init < 3, "log_std_init", "must be in (-10, 3)");
  need(c.log_std_schedule == "learned" || c.log_std_schedule == "linear", "log_std_schedule", "must be learned or linear");
  need(c.log_std_final > -10 && c.log_std_final < 3, "log_std_final", "must be in (-10, 3)");
  need(log_std_learned(c) || (c.distribution != "beta" && (c.continuous || c.env != "carracing")),
       "log_std_schedule", "linear needs a Gaussian policy (continuous actions, distribution gaussian or tanh_gaussian); "
       "with another policy set log_std_schedule=learned");
  need(c.trunk == "nature" || c.trunk == "mlp", "trunk", "must be nature or mlp");
  need(c.activation == "tanh" || c.activation == "relu", "activation", "must be tanh or relu");
  need(c.init == "orthogonal" || c.init == "lecun", "init", "must be orthogonal or lecun");
  need(c.reward_clip >= 0, "reward_clip", "must be >= 0 (0 off)");
  need(c.obs_clip > 0, "obs_clip", "must be > 0");
  need(!c.norm_obs || c.env != "carracing", "norm_obs", "is for float observations; carracing's are pixels");
  need(c.cnn_width > 0 && c.cnn_width <= 4, "cnn_width", "must be in (0, 4]");
  need(c.hidden >= 1 && c.hidden <= 65'536, "hidden", "must be in [1, 65536]");
  for (int h : c.mlp_hidden) need(h >= 1 && h <= 65'536, "mlp_hidden", "sizes must be in [1, 65536]");
  need(!c.mlp_hidden.empty() || c.trunk != "mlp", "mlp_hidden", "needs at least one hidden size for an mlp trunk");
  need(c.optimizer == "adam" || c.optimizer == "adam_ppo" || c.optimizer == "nonstationary_adam", "optimizer",
       "must be adam, adam_ppo or nonstationary_adam");
  need(c.lr > 0 && c.lr < 1, "lr", "must be in (0, 1)");
  need(c.lr_schedule == "constant" || c.lr_schedule == "linear" || c.lr_schedule == "cosine", "lr_schedule",
       "must be constant, linear or cosine");
  need(c.beta1 < 1, "beta1", "must be < 1 (negative: the preset's)");
  need(c.beta2 < 1, "beta2", "must be < 1 (negative: the preset's)");
  need(c.weight_decay >= 0, "weight_decay", "must be >= 0");
  need(c.eval_every >= 0 && c.eval_every <= 1'000'000'000'000, "eval_every", "must be in [0, 1e12]");
  need(c.eval_episodes >= 1 && c.eval_episodes <= 100'000, "eval_episodes", "must be in [1, 100000]");
  need(c.checkpoint_every >= 0 && c.checkpoint_every <= 1'000'000'000'000, "checkpoint_every", "must be in [0, 1e12]");
  need(c.friction_change_every <= 1'000'000'000'000, "friction_change_every", "must be at most 1e12");
  need(c.fault == "none" || c.fault == "flip_advantage" || c.fault == "no_truncation_bootstrap", "fault",
       "must be none, flip_advantage or no_truncation_bootstrap");
  need(c.env != "pendulum" || c.trunk == "mlp", "trunk", "must be mlp for pendulum (its observations are 3 numbers)");
  need(!is_locomotion(c.env) || c.trunk == "mlp", "trunk", "must be mlp for " + c.env + " (its observations are a state vector)");
  need(c.env != "carracing" || c.trunk == "nature", "trunk", "must be nature for carracing (pixels)");
}

std::string to_yaml(const PpoConfig& cfg) { return registry().to_yaml(cfg); }

PpoConfig defaults_for(const std::string& env, bool continuous) {
  PpoConfig c;
  c.env = env;
  c.continuous = continuous;
  if (is_locomotion(env) || env == "pendulum") {
    // CleanRL's continuous-control layout: separate 64x64 actor and critic, 10 epochs of 32
    // minibatches, log std from 0, 1M steps.
    c.trunk = "mlp";
    c.mlp_hidden = {64, 64};
    c.shared_trunk = false;
    c.total_steps = 1'000'000;
    c.epochs = 10;
    c.minibatches = 32;
    c.log_std_init = 0.0;
    c.eval_every = 50'000;
  }
  if (is_locomotion(env)) {  // and CleanRL's one env of 2048 steps at lr 3e-4
    c.num_envs = 1;
    c.threads = 1;
    c.rollout_steps = 2048;
    c.lr = 3e-4;
    c.eval_episodes = 10;
    c.checkpoint_every = 100'000;
  }
  if (env == "carracing" && continuous) {
    // The main job: a longer horizon (a spin costs every tile left, which gamma 0.99 hardly sees)
    // and the Gaussian's noise annealed to sigma 0.14 instead of learned (it stayed near 0.5, so the
    // car was trained under much more noise than the deterministic policy that is scored drives with).
    c.gamma = 0.995;
    c.log_std_schedule = "linear";
    c.log_std_final = -2.0;
  }
  if (env == "pendulum") {  // shortened rollouts with more envs
    c.num_envs = 8;
    c.rollout_steps = 256;
    c.lr = 1e-3;
    c.eval_episodes = 20;
    c.checkpoint_every = 200'000;
  }
  return c;
}

}  // namespace kerb::ppo
