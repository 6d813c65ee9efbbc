#pragma once
// Every hyperparameter of a DQN run, through the same kind of key registry as PPO's: YAML files,
// `--set key=value` and `--print-config`, with errors naming the key. Defaults: Double DQN with
// 3-step returns and proportional prioritized replay on the report's pipeline (CarRacing's five
// actions, zoom skipped, gray 84x84, frame skip 4, stack 4), Adam, Huber loss, a hard target sync.
#include <cstdint>
#include <string>
#include <vector>

#include "util/config_registry.h"

namespace kerb::dqn {

struct DqnConfig {
  // task: CarRacing's five discrete actions through the report's pipeline
  std::string env = "carracing";
  std::uint64_t seed = 1;
  long total_steps = 1'000'000;  // agent steps over all envs
  int num_envs = 4;
  int threads = 2;
  int frame_skip = 4;
  int frame_stack = 4;
  int zoom_frames = 50;
  int no_progress_steps = 0;  // training aids, as ppo-train's (never in evaluation)
  double grass_penalty = 0;
  double reward_clip = 0;  // clip the learner's reward to [-c, c] (0 off)
  // replay
  long buffer_size = 200'000;  // transitions (one 84x84 frame each)
  bool prioritized = true;
  double priority_alpha = 0.6;
  double priority_beta0 = 0.4;  // importance-weight exponent, annealed linearly to 1 over the run
  double priority_eps = 1e-6;
  // learning
  long learning_starts = 20'000;  // agent steps of ε-greedy play before the first update
  int train_every = 4;            // agent steps per gradient step
  int batch_size = 32;
  double gamma = 0.99;
  int n_step = 3;
  bool double_dqn = true;
  long target_sync_every = 8'000;  // agent steps between target updates
  double tau = 1.0;                // 1: copy the online network; < 1: Polyak averaging at each sync
  double huber_delta = 1.0;
  double max_grad_norm = 10;  // 0 off
  std::string optimizer = "adam";  // adam | rmsprop (Mnih et al. 2015's constants apart from lr)
  double lr = 1e-4;
  double adam_eps = 1.5e-4;  // Rainbow's
  // exploration
  double eps_start = 1.0, eps_end = 0.01;
  double eps_fraction = 0.1;  // of total_steps over which ε decays linearly
  // network: the half-width Nature CNN, as ppo-train's default (4x fewer FLOPs than the full one,
  // ~2x the agent steps per second here while learning)
  double cnn_width = 0.5;
  int hidden = 256;
  // evaluation and checkpoints
  long eval_every = 100'000;
  int eval_episodes = 10;
  std::uint64_t eval_seed = 1'000'000'000;  // held-out tracks, as ppo-train's
  long checkpoint_every = 100'000;
  bool checkpoint_replay = true;  // save the replay buffer in checkpoint.bin (exact resume); false: refill after a resume
};

const std::vector<util::KeyInfo>& config_keys();
void set_key(DqnConfig& cfg, const std::string& key, const std::string& value);
std::string get_key(const DqnConfig& cfg, const std::string& key);
void apply_yaml_text(DqnConfig& cfg, const std::string& text, const std::string& source);
void apply_yaml_file(DqnConfig& cfg, const std::string& path);
// Checks ranges and combinations; throws std::invalid_argument naming the key and the allowed range.
void validate(const DqnConfig& cfg);
std::string to_yaml(const DqnConfig& cfg);

// ε at an agent step: eps_start, falling linearly to eps_end over eps_fraction * total_steps.
double epsilon_at(const DqnConfig& cfg, long step);
// The importance-weight exponent β at an agent step: beta0, rising linearly to 1 at total_steps.
double beta_at(const DqnConfig& cfg, long step);

}  // namespace kerb::dqn
