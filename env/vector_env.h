#pragma once
// N envs stepped together on a persistent thread pool (no thread is made per step), writing into
// pre-allocated batch buffers. Auto-reset: when env i ends, its final observation and episode
// statistics are kept (bootstrapping on truncation needs the final observation) and obs row i is
// already the first observation of the next episode. Env i is seeded seed + i on the first reset
// and continues its own stream after; results do not depend on the number of threads.
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "env/env.h"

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

  int size() const { return n_; }
  const EnvSpec& spec() const { return envs_[0]->spec(); }
  // Batch buffers, valid until the next step.
  const std::uint8_t* obs() const { return obs_.data(); }  // n x obs_bytes
  const std::uint8_t* final_obs(int i) const { return final_obs_.data() + i * spec().obs_bytes(); }
  const std::vector<EnvStep>& results() const { return results_; }  // per env, last step
  Env& env(int i) { return *envs_[i]; }

 private:
  void run(const std::function<void(int)>& job);
  void worker(int t);

  int n_, threads_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<std::uint8_t> obs_, final_obs_;
  std::vector<EnvStep> results_;
  const float* actions_ = nullptr;
  std::size_t action_width_ = 0;

  std::vector<std::thread> pool_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* job_ = nullptr;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace kerb::env
