#include "dqn/config.h"

#include <algorithm>
#include <stdexcept>

namespace kerb::dqn {
namespace {

const util::KeyRegistry<DqnConfig>& registry() {
  static const util::KeyRegistry<DqnConfig> r({
      KERB_KEY_STRING(DqnConfig, env, "task: carracing (its 5 discrete actions)"),
      KERB_KEY_INT(DqnConfig, seed, "run seed: network init, exploration, replay sampling, training tracks seed+i+k*num_envs"),
      KERB_KEY_INT(DqnConfig, total_steps, "agent steps to train, over all envs"),
      KERB_KEY_INT(DqnConfig, num_envs, "parallel envs"),
      KERB_KEY_INT(DqnConfig, threads, "threads for the envs and the networks"),
      KERB_KEY_INT(DqnConfig, frame_skip, "frames per agent step"),
      KERB_KEY_INT(DqnConfig, frame_stack, "stacked 84x84 frames"),
      KERB_KEY_INT(DqnConfig, zoom_frames, "no-op frames skipped at reset"),
      KERB_KEY_INT(DqnConfig, no_progress_steps, "training aid: end an episode after N agent steps without a new tile (0 off)"),
      KERB_KEY_FLOAT(DqnConfig, grass_penalty, "training aid: reward penalty per agent step on grass (0 off)"),
      KERB_KEY_FLOAT(DqnConfig, reward_clip, "training aid: clip the learner's reward to [-c, c] (0 off)"),
      KERB_KEY_INT(DqnConfig, buffer_size, "replay capacity in transitions (7 KB each: one 84x84 frame)"),
      KERB_KEY_BOOL(DqnConfig, prioritized, "proportional prioritized replay (false: uniform)"),
      KERB_KEY_FLOAT(DqnConfig, priority_alpha, "priority exponent: p = (|TD error| + eps)^alpha"),
      KERB_KEY_FLOAT(DqnConfig, priority_beta0, "importance-weight exponent at the start, annealed linearly to 1"),
      KERB_KEY_FLOAT(DqnConfig, priority_eps, "added to |TD error| so no transition's priority is 0"),
      KERB_KEY_INT(DqnConfig, learning_starts, "agent steps before the first gradient step"),
      KERB_KEY_INT(DqnConfig, train_every, "agent steps per gradient step"),
      KERB_KEY_INT(DqnConfig, batch_size, "transitions per gradient step"),
      KERB_KEY_FLOAT(DqnConfig, gamma, "discount"),
      KERB_KEY_INT(DqnConfig, n_step, "steps of reward summed before bootstrapping"),
      KERB_KEY_BOOL(DqnConfig, double_dqn, "Double DQN: the online network picks the next action, the target network values it"),
      KERB_KEY_INT(DqnConfig, target_sync_every, "agent steps between target-network updates"),
      KERB_KEY_FLOAT(DqnConfig, tau, "target update: 1 copies the online network, < 1 moves it that far (Polyak)"),
      KERB_KEY_FLOAT(DqnConfig, huber_delta, "Huber loss: quadratic within delta of the target, linear beyond"),
      KERB_KEY_FLOAT(DqnConfig, max_grad_norm, "global gradient-norm clip (0 off)"),
      KERB_KEY_STRING(DqnConfig, optimizer, "adam | rmsprop"),
      KERB_KEY_FLOAT(DqnConfig, lr, "learning rate"),
      KERB_KEY_FLOAT(DqnConfig, adam_eps, "Adam's eps"),
      KERB_KEY_FLOAT(DqnConfig, eps_start, "exploration: epsilon at the start"),
      KERB_KEY_FLOAT(DqnConfig, eps_end, "exploration: epsilon after the decay"),
      KERB_KEY_FLOAT(DqnConfig, eps_fraction, "exploration: fraction of total_steps over which epsilon decays linearly"),
      KERB_KEY_FLOAT(DqnConfig, cnn_width, "nature CNN channel multiplier (0.5 = half width)"),
      KERB_KEY_INT(DqnConfig, hidden, "nature CNN fully connected width"),
      KERB_KEY_INT(DqnConfig, eval_every, "evaluate every N agent steps (0: only at the end)"),
      KERB_KEY_INT(DqnConfig, eval_episodes, "episodes per evaluation (held-out tracks)"),
      KERB_KEY_INT(DqnConfig, eval_seed, "first held-out evaluation track"),
      KERB_KEY_INT(DqnConfig, checkpoint_every, "checkpoint every N agent steps"),
      KERB_KEY_BOOL(DqnConfig, checkpoint_replay, "save the replay buffer in checkpoint.bin, so --resume is exact (false: a resume refills it)"),
  });
  return r;
}

}  // namespace

const std::vector<util::KeyInfo>& config_keys() { return registry().keys(); }
void set_key(DqnConfig& cfg, const std::string& key, const std::string& value) { registry().set(cfg, key, value); }
std::string get_key(const DqnConfig& cfg, const std::string& key) { return registry().get(cfg, key); }
void apply_yaml_text(DqnConfig& cfg, const std::string& text, const std::string& source) {
  registry().apply_yaml_text(cfg, text, source);
}
void apply_yaml_file(DqnConfig& cfg, const std::string& path) { registry().apply_yaml_file(cfg, path); }
std::string to_yaml(const DqnConfig& cfg) { return registry().to_yaml(cfg); }

void validate(const DqnConfig& c) {
  auto need = [](bool ok, const std::string& key, const std::string& what) {
    if (!ok) throw std::invalid_argument("config key '" + key + "' " + what);
  };
  need(c.env == "carracing", "env", "must be carracing (DQN needs discrete actions: CarRacing's five), got '" + c.env + "'");
  need(c.total_steps > 0 && c.total_steps <= 1'000'000'000'000, "total_steps", "must be in [1, 1e12]");
  need(c.num_envs >= 1 && c.num_envs <= 256, "num_envs", "must be in [1, 256]");
  need(c.threads >= 1 && c.threads <= 64, "threads", "must be in [1, 64]");
  need(c.frame_skip >= 1 && c.frame_skip <= 1000, "frame_skip", "must be in [1, 1000]");
  need(c.frame_stack >= 1 && c.frame_stack <= 16, "frame_stack", "must be in [1, 16]");
  need(c.zoom_frames >= 0 && c.zoom_frames <= 100'000, "zoom_frames", "must be in [0, 100000]");
  need(c.no_progress_steps >= 0, "no_progress_steps", "must be >= 0 (0 off)");
  need(c.reward_clip >= 0, "reward_clip", "must be >= 0 (0 off)");
  need(c.buffer_size >= 1000 && c.buffer_size <= 100'000'000, "buffer_size", "must be in [1000, 1e8]");
  need(c.buffer_size / c.num_envs > c.n_step + c.frame_stack + 1, "buffer_size",
       "must leave each env more than n_step + frame_stack + 1 transitions");
  need(c.priority_alpha >= 0 && c.priority_alpha <= 1, "priority_alpha", "must be in [0, 1]");
  need(c.priority_beta0 >= 0 && c.priority_beta0 <= 1, "priority_beta0", "must be in [0, 1]");
  need(c.priority_eps > 0 && c.priority_eps <= 1, "priority_eps", "must be in (0, 1]");
  need(c.learning_starts >= 0 && c.learning_starts <= c.buffer_size, "learning_starts", "must be in [0, buffer_size]");
  need(c.train_every >= 1 && c.train_every <= 100'000, "train_every", "must be in [1, 100000]");
  need(c.batch_size >= 1 && c.batch_size <= 65'536, "batch_size", "must be in [1, 65536]");
  need(c.gamma > 0 && c.gamma <= 1, "gamma", "must be in (0, 1]");
  need(c.n_step >= 1 && c.n_step <= 100, "n_step", "must be in [1, 100]");
  need(c.target_sync_every >= 1 && c.target_sync_every <= 1'000'000'000, "target_sync_every", "must be in [1, 1e9]");
  need(c.tau > 0 && c.tau <= 1, "tau", "must be in (0, 1]");
  need(c.huber_delta > 0, "huber_delta", "must be > 0");
  need(c.max_grad_norm >= 0, "max_grad_norm", "must be >= 0 (0 off)");
  need(c.optimizer == "adam" || c.optimizer == "rmsprop", "optimizer", "must be adam or rmsprop");
  need(c.lr > 0 && c.lr < 1, "lr", "must be in (0, 1)");
  need(c.adam_eps > 0 && c.adam_eps < 1, "adam_eps", "must be in (0, 1)");
  need(c.eps_start >= 0 && c.eps_start <= 1, "eps_start", "must be in [0, 1]");
  need(c.eps_end >= 0 && c.eps_end <= 1, "eps_end", "must be in [0, 1]");
  need(c.eps_fraction >= 0 && c.eps_fraction <= 1, "eps_fraction", "must be in [0, 1]");
  need(c.cnn_width > 0 && c.cnn_width <= 4, "cnn_width", "must be in (0, 4]");
  need(c.hidden >= 1 && c.hidden <= 65'536, "hidden", "must be in [1, 65536]");
  need(c.eval_every >= 0 && c.eval_every <= 1'000'000'000'000, "eval_every", "must be in [0, 1e12]");
  need(c.eval_episodes >= 1 && c.eval_episodes <= 100'000, "eval_episodes", "must be in [1, 100000]");
  need(c.checkpoint_every >= 0 && c.checkpoint_every <= 1'000'000'000'000, "checkpoint_every", "must be in [0, 1e12]");
}

double epsilon_at(const DqnConfig& c, long step) {
  const double span = c.eps_fraction * static_cast<double>(c.total_steps);
  if (span <= 0 || step >= span) return c.eps_end;
  return c.eps_start + (c.eps_end - c.eps_start) * (static_cast<double>(step) / span);
}

double beta_at(const DqnConfig& c, long step) {
  const double f = std::clamp(static_cast<double>(step) / static_cast<double>(c.total_steps), 0.0, 1.0);
  return c.priority_beta0 + (1.0 - c.priority_beta0) * f;
}

}  // namespace kerb::dqn
