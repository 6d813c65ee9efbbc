#pragma once
// Every hyperparameter of a run in one struct, with one registry of keys that YAML files,
// `--set key=value` and `--print-config` all go through. Precedence: defaults < --config file <
// command-line flags < --set. Unknown keys, bad types and out-of-range values are errors naming
// the key (with a suggestion for a misspelt key).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "util/config_registry.h"

namespace kerb::ppo {

struct PpoConfig {
  // task
  std::string env = "carracing";  // carracing | pendulum | hopper | walker2d | halfcheetah | ant
  bool continuous = true;         // carracing only; false = the 5 discrete actions
  std::uint64_t seed = 1;
  long total_steps = 2'000'000;   // agent steps over all envs
  int num_envs = 8;
  int threads = 2;                // env threads and Eigen threads
  // carracing pipeline
  int frame_skip = 4;
  int frame_stack = 4;
  int zoom_frames = 50;
  // MuJoCo floor: its friction, or a new one drawn every friction_change_every steps of each env
  // (applied at its next reset): exp(uniform(ln low, ln high)), the k-th regime's value being the
  // k-th draw of numpy's default_rng(seed).uniform(ln low, ln high); regime 0 draws too.
  double floor_friction = 1.0;
  long friction_change_every = 0;  // 0 = a constant floor_friction
  double friction_low = 0.02, friction_high = 2.0;
  // training aids (off by default; never in evaluation scores)
  int no_progress_steps = 0;
  int wrong_way_steps = 0;
  double grass_penalty = 0;
  double skip_penalty = 0;  // carracing: tile rewards lost per tile the car skips (a cut corner)
  // carracing: an input channel holding the agent steps since the last new tile, saturating at
  // this count (env::AgentObs; 0 off). An input, so evaluation sees it too.
  int progress_plane = 0;
  // carracing: keep the frame's indicator bar (speed, the four wheels' ABS, steering, gyro) by
  // area-resizing the whole 96x96 frame to 84x84, instead of the report's crop that drops it
  // (env::GrayLayout). An input, so evaluation sees it too.
  bool indicator_bar = false;
  // PPO
  int rollout_steps = 128;  // per env
  int epochs = 4;
  int minibatches = 4;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip = 0.2;
  bool clip_value = true;
  double value_coef = 0.5;
  double entropy_coef = 0.0;
  double max_grad_norm = 0.5;
  double target_kl = 0;     // 0 = no early stop
  bool norm_adv = true;
  std::string norm_adv_over = "minibatch";  // minibatch (CleanRL) | batch (the whole rollout, Dohare's)
  bool scale_rewards = true;  // divide rewards by the running std of discounted returns
  double reward_clip = 0;     // then clip them to [-c, c] (0 off)
  bool norm_obs = false;      // running mean/variance normalisation of float observations
  double obs_clip = 10;       // clip of normalised observations
  // policy
  std::string distribution = "gaussian";  // gaussian | tanh_gaussian | beta (continuous); categorical is implied by discrete
  std::string beta_action = "mean";       // a Beta policy's deterministic action: mean | mode
  double log_std_init = -0.5;
  // learned: the log std is a trained parameter. linear: it is not trained but set before each
  // rollout to log_std_init + (log_std_final - log_std_init) * update / updates, so the noise the
  // policy is trained under shrinks towards the deterministic policy that evaluation scores.
  std::string log_std_schedule = "learned";
  double log_std_final = -1.6;
  // network
  std::string trunk = "nature";  // nature | mlp
  double cnn_width = 0.5;  // half-width Nature CNN: 4x fewer FLOPs, what 2 cores can train in an hour
  int hidden = 256;
  std::vector<int> mlp_hidden = {64, 64};
  std::string activation = "tanh";  // mlp trunk: tanh | relu
  std::string init = "orthogonal";  // orthogonal (gains sqrt 2, 0.01, 1) | lecun (every layer N(0, 1/fan_in))
  bool shared_trunk = true;
  // optimizer
  std::string optimizer = "adam_ppo";  // adam | adam_ppo | nonstationary_adam
  double lr = 2.5e-4;
  std::string lr_schedule = "linear";  // constant | linear | cosine
  double beta1 = -1, beta2 = -1, eps = -1;  // < 0: the preset's value
  double weight_decay = 0;
  // evaluation and checkpoints
  long eval_every = 100'000;  // agent steps; 0 = only at the end
  int eval_episodes = 10;
  std::uint64_t eval_seed = 1'000'000'000;  // held-out tracks: disjoint from training seeds
  long checkpoint_every = 100'000;
  // deliberate breakage, for the collapse regression tests' proof that they can fail:
  // none | flip_advantage | no_truncation_bootstrap
  std::string fault = "none";
};

// One line per key: name, type and doc, in print order.
using KeyInfo = util::KeyInfo;
const std::vector<KeyInfo>& config_keys();

// Sets one key from its text form. Throws std::invalid_argument naming the key.
void set_key(PpoConfig& cfg, const std::string& key, const std::string& value);
// The text form of one key's value (as to_yaml writes it). Throws naming an unknown key.
std::string get_key(const PpoConfig& cfg, const std::string& key);
// Applies a YAML mapping (file path); unknown keys and bad values are errors naming the line.
void apply_yaml_file(PpoConfig& cfg, const std::string& path);
void apply_yaml_text(PpoConfig& cfg, const std::string& text, const std::string& source);
// Checks ranges and combinations; throws naming the key and the allowed range.
void validate(const PpoConfig& cfg);
// Whether the Gaussian's log std is a trained parameter (else log_std_schedule sets it).
inline bool log_std_learned(const PpoConfig& cfg) { return cfg.log_std_schedule == "learned"; }
// The resolved config as YAML (what --print-config prints and config.yaml stores).
std::string to_yaml(const PpoConfig& cfg);
// Defaults per task: pendulum and the MuJoCo tasks get MLP recipes; continuous CarRacing (the main
// job) gamma 0.995 and the Gaussian's log std annealed to -2 instead of learned.
PpoConfig defaults_for(const std::string& env, bool continuous = true);

// Named recipes: YAML files in ppo/recipes/, found as env/core/data_dir.h says; the list is the one place they are named.
std::vector<std::string> recipe_names();
// The file of a recipe; throws naming the known recipes for an unknown one.
std::string recipe_path(const std::string& name);
// A --config argument: a file path as it is, or a recipe's name when no such file exists.
std::string resolve_config_path(const std::string& arg);

}  // namespace kerb::ppo
