// Pendulum-v1 against hand-computed dynamics, numpy's reset draws and the time limit.
#include <cmath>

#include <gtest/gtest.h>

#include "env/carracing/constants.h"
#include "env/pendulum/pendulum.h"

using namespace kerb::env;

TEST(Pendulum, ResetDrawsNumpysStream) {
  Pendulum p;
  float obs[3];
  p.reset(0, obs);
  // default_rng(0).random() = 0.6369616873214543, 0.2697867137638703
  const double th = -kPi + 2 * kPi * 0.6369616873214543, thdot = -1 + 2 * 0.2697867137638703;
  EXPECT_NEAR(p.theta(), th, 1e-15);
  EXPECT_NEAR(p.theta_dot(), thdot, 1e-15);
  EXPECT_FLOAT_EQ(obs[0], static_cast<float>(std::cos(th)));
  EXPECT_FLOAT_EQ(obs[2], static_cast<float>(thdot));
}

TEST(Pendulum, StepMatchesHandComputedDynamics) {
  Pendulum p;
  float obs[3];
  p.reset(1, obs);
  p.set_state(0.5, -0.3);
  const float u = 1.5f;
  const EnvStep r = p.step(&u, obs);
  const double newthdot = -0.3 + (3 * 10.0 / 2 * std::sin(0.5) + 3.0 * 1.5) * 0.05;
  EXPECT_NEAR(p.theta_dot(), newthdot, 1e-12);
  EXPECT_NEAR(p.theta(), 0.5 + newthdot * 0.05, 1e-12);
  EXPECT_NEAR(r.reward, -(0.25 + 0.1 * 0.09 + 0.001 * 2.25), 1e-12);
  // Torque is clipped to 2 and speed to 8; angles are normalised in the cost.
  p.set_state(3 * kPi, 7.9);
  const float big = 100.f;
  const EnvStep r2 = p.step(&big, obs);
  EXPECT_EQ(p.theta_dot(), 8.0);
  EXPECT_NEAR(r2.reward, -(std::pow(angle_normalize(3 * kPi), 2) + 0.1 * 7.9 * 7.9 + 0.001 * 4), 1e-9);
  EXPECT_NEAR(angle_normalize(-kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(angle_normalize(2 * kPi + 0.1), 0.1, 1e-12);
}

TEST(Pendulum, TruncatesAt200WithEpisodeStatistics) {
  Pendulum p;
  float obs[3];
  p.reset(3, obs);
  const float u = 0;
  double sum = 0;
  for (int i = 0; i < 200; ++i) {
    const EnvStep r = p.step(&u, obs);
    sum += r.reward;
    ASSERT_FALSE(r.terminated);
    ASSERT_EQ(r.truncated, i == 199);
    if (i == 199) {
      EXPECT_TRUE(r.episode_done);
      EXPECT_NEAR(r.episode_return, sum, 1e-9);
      EXPECT_EQ(r.episode_length, 200);
    }
  }
  const float nan = NAN;
  EXPECT_THROW(p.step(&nan, obs), std::invalid_argument);
}
