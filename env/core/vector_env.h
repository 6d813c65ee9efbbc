#pragma once
// N envs stepped together on OpenMP's persistent threads (no thread is made per step), writing into
// pre-allocated batch buffers. Auto-reset: when env i ends, its final observation and episode
// statistics are kept (bootstrapping on truncation needs the final observation) and obs row i is
// already the first observation of the next episode. Episode k of env i is seeded
// seed + i + k * num_envs, so every episode has its own track, no two envs share one, and results
// do not depend on the number of threads.
//
// Resuming: save_state() records each env's episode counter and the actions it took since its last
// reset; load_state() resets each env with that episode's seed and replays the actions. Envs are
// deterministic, so this rebuilds their exact state (physics included) without serialising it.
#include <exception>
#include <functional>
#include <iosfwd>
#include <memory>
#include <vector>

#include "env/core/env.h"

namespace kerb::env {

class VectorEnv {
 public:
  using Factory = std::function<std::unique_ptr<Env>(int index)>;
  VectorEnv(int num_envs, const Factory& make, int threads = 1);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  void reset(std::uint64_t seed);
  // actions: num_envs x action width (action_dim, or 1 for discrete), row-major.
  void step(const float* actions);
  // Steps env i alone, as step() steps each env (auto-reset, final observation, results()[i]).
  // Steps of different envs may run on different threads at once; each env on one thread at a time.
  void step_env(int i, const float* action);
  int threads() const { return threads_; }

  int size() const { return n_; }
  const EnvSpec& spec() const { return envs_[0]->spec(); }
  // Batch buffers, valid until the next step.
  const std::uint8_t* obs() const { return obs_.data(); }  // n x obs_bytes
  const std::uint8_t* final_obs(int i) const { return final_obs_.data() + i * spec().obs_bytes(); }
  const std::vector<EnvStep>& results() const { return results_; }  // per env, last step
  Env& env(int i) { return *envs_[i]; }
  std::uint64_t episode_seed(int i) const { return seed_ + static_cast<std::uint64_t>(i) + episodes_[i] * n_; }

  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);  // throws std::runtime_error on a truncated or mismatched state

 private:
  void run(const std::function<void(int)>& job);
  void step_one(int i, const float* action);

  int n_, threads_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<std::uint8_t> obs_, final_obs_;
  std::vector<EnvStep> results_;
  std::uint64_t seed_ = 0;
  std::vector<std::uint64_t> episodes_;            // episodes started per env
  std::vector<std::vector<float>> since_reset_;    // actions per env since its last reset
  const float* actions_ = nullptr;
  std::size_t action_width_ = 0;
  std::vector<std::exception_ptr> errors_;  // per env, from the last run()
};

}  // namespace kerb::env
