#pragma once
// PPO's data: a rollout of T steps from N envs, and the collector that fills it with the sampling
// policy. Row k = t * N + i is env i at step t. The collector owns what the learner sees of the
// envs: the vector env, the observation normaliser (counting every new observation, an ended
// episode's final one before the next episode's first, as a per-env wrapper would), Gymnasium's
// NormalizeReward scaling and the reward clip. Truncated steps keep V(final observation) for GAE's
// time-limit bootstrap; V(next observation) after the last step is kept in last_values.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include "env/core/vector_env.h"
#include "ppo/actor_critic.h"
#include "ppo/config.h"
#include "ppo/obs_normalizer.h"
#include "ppo/policy.h"

namespace kerb::ppo {

struct Rollout {
  int T = 0, N = 0;
  std::size_t obs_bytes = 0;
  int action_width = 1;
  std::vector<std::uint8_t> obs;                       // T*N rows, as the learner saw them
  std::vector<float> actions;                          // T*N x action_width (stored u, or the index)
  std::vector<float> logp, values, rewards, final_values;  // T*N each
  std::vector<unsigned char> terminated, truncated;   // truncated: a time limit, not a terminal state
  std::vector<float> last_values;                      // N
  // Optional (sized by the caller, T*N x the trunk's output width): the policy trunk's output on
  // each row as the sampling policy computed it, for diagnostics that would otherwise rerun it.
  nn::Mat<float> features;

  Rollout(int steps, int envs, std::size_t obs_bytes, int action_width);
  int size() const { return T * N; }
  const std::uint8_t* obs_row(int k) const { return obs.data() + static_cast<std::size_t>(k) * obs_bytes; }
};

// An episode that ended during a collection, with the true (unscaled, unaided) return.
struct FinishedEpisode {
  long step = 0;  // agent steps when it ended
  int env = 0;
  double ret = 0;
  int length = 0;
  bool lap_finished = false;
};

class RolloutCollector {
 public:
  explicit RolloutCollector(const PpoConfig& cfg);
  RolloutCollector(const RolloutCollector&) = delete;
  RolloutCollector& operator=(const RolloutCollector&) = delete;

  const env::EnvSpec& spec() const { return envs_->spec(); }
  env::VectorEnv& envs() { return *envs_; }
  const ObsNormalizer* obs_normalizer() const { return norm_.get(); }

  void reset(std::uint64_t seed);  // a fresh run: seeds the envs, counts the first observations
  // How collect runs the policy at each step. kOneBatch: on every env's observation as one batch.
  // kHalves: on each half of the envs (the first N/2, then the rest) as its own batch, one after
  // the other, each on one compute thread. kLanes: the halves on two threads, each running the policy on its own envs and
  // stepping them, with no barrier between steps; the second half runs on a replica (a network of
  // the model's architecture whose parameters collect overwrites). kLanes computes what kHalves
  // computes, bit for bit; kOneBatch differs from both in rounding only (a GEMM's rounding depends
  // on its batch).
  enum class Batches { kOneBatch, kHalves, kLanes };
  // T steps of every env with the model's sampling policy; global_step advances by N per step.
  void collect(ActorCritic& model, SamplingRng& rng, Rollout& out, long& global_step, std::vector<FinishedEpisode>& ended,
               Batches batches = Batches::kOneBatch, ActorCritic* replica = nullptr);
  // Whether kLanes can run: two env threads, at least two envs, no observation normaliser (it
  // counts observations in env order) and a policy whose draws do not depend on its output (not
  // the Beta).
  bool lanes_possible(const ActorCritic& model) const;
  // The observations the learner sees now (normalised when norm_obs is set), N rows.
  const std::uint8_t* current_obs() const { return norm_ ? norm_obs_.data() : envs_->obs(); }

  // The state a resume needs beyond the model: reward scaling, normaliser, envs. In a checkpoint
  // the reward scaling comes early and the rest after the model, so they are split.
  void save_reward_scaling(std::ostream& out) const;
  void load_reward_scaling(std::istream& in);
  void save_normaliser(std::ostream& out) const;  // nothing without norm_obs
  void load_normaliser(std::istream& in);
  void save_envs(std::ostream& out) const;
  void load_envs(std::istream& in);  // and refreshes the normalised observations

 private:
  void observe(bool after_step, bool count);
  const std::uint8_t* final_obs(int i) const { return norm_ ? norm_final_.data() + ob_ * i : envs_->final_obs(i); }
  void values_of(const std::uint8_t* rows, int n, ActorCritic& model, float* out);
  // The sampling policy's actions, log-probs and values (and features, when kept) for envs
  // [first, first + m), whose rows of net's last forward pass are 0..m-1 and whose rollout rows
  // start at row0; drawn from rng, or from the pre-drawn noise_ when rng is null.
  void act(const ActorCritic& net, int first, int m, std::size_t row0, SamplingRng* rng, Rollout& out);
  void collect_lanes(ActorCritic& model, ActorCritic& replica, SamplingRng& rng, Rollout& out);
  void bootstrap_truncated(ActorCritic& model, Rollout& out, std::size_t k0);
  void record_lanes(ActorCritic& model, Rollout& out, long& global_step, std::vector<FinishedEpisode>& ended);
  // Step t's rewards (scaled in env order), flags and ended episodes from the envs' results; the
  // time-limited envs are left in truncated_envs_, their final observations' values to fill.
  void record_step(int t, const env::EnvStep* results, Rollout& out, long& global_step, std::vector<FinishedEpisode>& ended);

  PpoConfig cfg_;
  std::unique_ptr<env::VectorEnv> envs_;
  int N_ = 0;
  std::size_t ob_ = 0;
  std::vector<float> env_actions_;
  // Gymnasium's NormalizeReward: the running variance of each env's discounted return.
  struct RunningStd {
    double mean = 0, var = 1, count = 1e-4;
    void update(double x);
  } ret_std_;
  std::vector<double> disc_ret_;
  std::unique_ptr<ObsNormalizer> norm_;
  std::vector<std::uint8_t> norm_obs_, norm_final_;  // the normalised current and final observations
  std::vector<int> truncated_envs_;  // this step's time-limited envs, their final observations and values
  std::vector<std::uint8_t> final_rows_;
  std::vector<float> final_values_;
  // Lanes: the rollout's draws, every step's results, and per lane the final observations of the
  // time-limited steps (env order within a step) with their (step, env).
  std::vector<double> noise_;
  std::vector<env::EnvStep> steps_;
  struct LaneFinals {
    std::vector<std::uint8_t> rows;
    std::vector<int> step, env;
  } lane_finals_[2];
};

}  // namespace kerb::ppo
