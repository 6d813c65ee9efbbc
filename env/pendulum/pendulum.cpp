#include "env/pendulum/pendulum.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kerb::env {

namespace {
constexpr double kPi = std::numbers::pi;
}

double angle_normalize(double x) {
  double m = std::fmod(x + kPi, 2 * kPi);
  if (m < 0) m += 2 * kPi;
  return m - kPi;
}

Pendulum::Pendulum(int max_episode_steps) {
  spec_.name = "pendulum";
  spec_.obs_shape = {3};
  spec_.obs_type = ObsType::kF32;
  spec_.action_dim = 1;
  spec_.action_low = {-2.f};
  spec_.action_high = {2.f};
  spec_.max_episode_steps = max_episode_steps;
  set_time_limit(max_episode_steps);
}

void Pendulum::write_obs(void* obs) const {
  float* o = static_cast<float*>(obs);
  o[0] = static_cast<float>(std::cos(th_));
  o[1] = static_cast<float>(std::sin(th_));
  o[2] = static_cast<float>(thdot_);
}

void Pendulum::reset_episode(std::optional<std::uint64_t> seed, void* obs) {
  rng_.reseed_for_reset(seed);
  th_ = rng_.uniform(-kPi, kPi);
  thdot_ = rng_.uniform(-1.0, 1.0);
  write_obs(obs);
}

EnvStep Pendulum::step_episode(const float* action, void* obs) {
  if (!std::isfinite(action[0]))
    throw std::invalid_argument("pendulum action is " + std::string(std::isnan(action[0]) ? "NaN" : "infinite") +
                                "; it must be a finite torque (clipped to [-2, 2])");
  constexpr double g = 10.0, m = 1.0, l = 1.0, dt = 0.05, max_speed = 8, max_torque = 2;
  const double u = std::clamp(static_cast<double>(action[0]), -max_torque, max_torque);
  const double an = angle_normalize(th_);
  const double costs = an * an + 0.1 * thdot_ * thdot_ + 0.001 * (u * u);
  double newthdot = thdot_ + (3 * g / (2 * l) * std::sin(th_) + 3.0 / (m * l * l) * u) * dt;
  newthdot = std::clamp(newthdot, -max_speed, max_speed);
  th_ = th_ + newthdot * dt;
  thdot_ = newthdot;
  EnvStep r;
  r.reward = r.true_reward = -costs;
  write_obs(obs);
  return r;
}

}  // namespace kerb::env
