#pragma once
// Gymnasium's Pendulum-v1: the same dynamics (g = 10, m = l = 1, dt = 0.05), reward
// -(angle^2 + 0.1 thdot^2 + 0.001 u^2), bounds (|u| <= 2, |thdot| <= 8), a 200-step time limit
// (Env's, as Gymnasium's TimeLimit wraps it), and reset from numpy's stream: theta ~ U(-pi, pi), thdot ~ U(-1, 1).
// Observations are [cos theta, sin theta, thdot] as float32. A task PPO learns in seconds.
#include "env/core/env.h"
#include "env/core/numpy_rng.h"

namespace kerb::env {

class Pendulum final : public Env {
 public:
  explicit Pendulum(int max_episode_steps = 200);
  const EnvSpec& spec() const override { return spec_; }

  double theta() const { return th_; }
  double theta_dot() const { return thdot_; }
  void set_state(double th, double thdot) { th_ = th, thdot_ = thdot; }

 private:
  void reset_episode(std::optional<std::uint64_t> seed, void* obs) override;
  EnvStep step_episode(const float* action, void* obs) override;
  void write_obs(void* obs) const;
  EnvSpec spec_;
  NumpyRng rng_;
  double th_ = 0, thdot_ = 0;
};

// ((x + pi) mod 2pi) - pi with Python's non-negative modulo.
double angle_normalize(double x);

}  // namespace kerb::env
