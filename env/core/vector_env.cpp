#include "env/core/vector_env.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "util/binary_io.h"
#include "util/subnormals.h"

namespace kerb::env {

VectorEnv::VectorEnv(int num_envs, const Factory& make, int threads) : n_(num_envs), threads_(threads) {
  if (n_ < 1) throw std::invalid_argument("num_envs must be >= 1, got " + std::to_string(n_));
  if (threads_ < 1) throw std::invalid_argument("threads must be >= 1, got " + std::to_string(threads_));
  threads_ = std::min(threads_, n_);
  for (int i = 0; i < n_; ++i) envs_.push_back(make(i));
  const EnvSpec& s = spec();
  obs_.assign(s.obs_bytes() * n_, 0);
  final_obs_.assign(s.obs_bytes() * n_, 0);
  results_.resize(n_);
  episodes_.assign(n_, 0);
  since_reset_.resize(n_);
  action_width_ = s.discrete() ? 1 : static_cast<std::size_t>(s.action_dim);
}

VectorEnv::~VectorEnv() = default;

// On OpenMP's threads, the same ones Eigen's GEMMs use: a separate pool would compete for the cores
// with OpenMP workers still spinning after the policy's forward pass (measured: with its own pool a
// 2-thread run stepped its envs no faster than a 1-thread one). Env i runs on thread i % threads_.
void VectorEnv::run(const std::function<void(int)>& job) {
  errors_.assign(n_, nullptr);  // no allocation after the first run
#pragma omp parallel for num_threads(threads_) schedule(static, 1) if (threads_ > 1)
  for (int i = 0; i < n_; ++i) {
    const util::IeeeSubnormals physics_mode;
    try {
      job(i);
    } catch (...) {
      errors_[i] = std::current_exception();
    }
  }
  for (const auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

void VectorEnv::reset(std::uint64_t seed) {
  const std::size_t ob = spec().obs_bytes();
  seed_ = seed;
  const std::function<void(int)> job = [&](int i) {
    episodes_[i] = 0;
    since_reset_[i].clear();
    envs_[i]->reset(episode_seed(i), obs_.data() + i * ob);
    results_[i] = EnvStep{};
  };
  run(job);
}

void VectorEnv::step(const float* actions) {
  actions_ = actions;
  const std::function<void(int)> job = [&](int i) { step_one(i, actions_ + i * action_width_); };
  run(job);
}

void VectorEnv::step_env(int i, const float* action) {
  const util::IeeeSubnormals physics_mode;
  step_one(i, action);
}

void VectorEnv::step_one(int i, const float* a) {
  const std::size_t ob = spec().obs_bytes();
  std::uint8_t* o = obs_.data() + i * ob;
  EnvStep r = envs_[i]->step(a, o);
  since_reset_[i].insert(since_reset_[i].end(), a, a + action_width_);
  if (r.terminated || r.truncated) {
    std::memcpy(final_obs_.data() + i * ob, o, ob);
    ++episodes_[i];
    since_reset_[i].clear();
    envs_[i]->reset(episode_seed(i), o);
  }
  results_[i] = r;
}

void VectorEnv::save_state(std::ostream& out) const {
  util::BinaryWriter w(out);
  w.pod(static_cast<std::uint64_t>(n_));
  w.pod(seed_);
  for (int i = 0; i < n_; ++i) {
    w.pod(episodes_[i]);
    w.pod(static_cast<std::uint64_t>(since_reset_[i].size()));
    w.bytes(since_reset_[i].data(), since_reset_[i].size() * sizeof(float));
    envs_[i]->save_state(out);
  }
}

void VectorEnv::load_state(std::istream& in) {
  util::BinaryReader r(in, "vector env state");
  if (r.pod<std::uint64_t>("env count") != static_cast<std::uint64_t>(n_)) r.fail("for a different number of envs");
  seed_ = r.pod<std::uint64_t>("seed");
  for (int i = 0; i < n_; ++i) {
    episodes_[i] = r.pod<std::uint64_t>("episode counter");
    const auto len = r.pod<std::uint64_t>("action count");
    if (len % action_width_ != 0 || len > (1u << 26)) r.fail("corrupted (action count)");
    since_reset_[i].resize(len);
    r.bytes(since_reset_[i].data(), len * sizeof(float), "actions");
    for (float a : since_reset_[i])
      if (!std::isfinite(a)) r.fail("corrupted (an action to replay is not finite)");
    envs_[i]->load_state(in);
  }
  const std::size_t ob = spec().obs_bytes();
  const std::function<void(int)> job = [&](int i) {
    std::uint8_t* o = obs_.data() + i * ob;
    envs_[i]->reset(episode_seed(i), o);
    for (std::size_t k = 0; k < since_reset_[i].size(); k += action_width_) envs_[i]->step(&since_reset_[i][k], o);
    results_[i] = EnvStep{};
  };
  // An action the env refuses (out of its range) means the saved state is not one this run made.
  try {
    run(job);
  } catch (const std::exception& e) {
    r.fail(std::string("corrupted (its actions do not replay: ") + e.what() + ")");
  }
}

}  // namespace kerb::env
