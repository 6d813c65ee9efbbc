// VectorEnv: determinism across thread counts, auto-reset, the final observation kept.
#include <cmath>
#include <cstring>
#include <sstream>

#include <gtest/gtest.h>

#include "env/carracing/carracing_agent_env.h"
#include "env/pendulum/pendulum.h"
#include "env/core/vector_env.h"

using namespace kerb::env;

namespace {
std::vector<std::uint8_t> run_carracing(int threads, int steps) {
  VectorEnv v(4, [](int) { return std::make_unique<CarRacingEnv>(); }, threads);
  v.reset(10);
  std::vector<float> act(4 * 3);
  std::vector<std::uint8_t> trace;
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < 4; ++i) act[3 * i] = 0.3f * static_cast<float>(i - 1), act[3 * i + 1] = 0.6f;
    v.step(act.data());
    trace.insert(trace.end(), v.obs(), v.obs() + 4 * v.spec().obs_bytes());
  }
  return trace;
}
}  // namespace

TEST(VectorEnv, SameResultsForOneAndTwoThreads) {
  EXPECT_EQ(run_carracing(1, 12), run_carracing(2, 12));
}

TEST(VectorEnv, SeedsArePerEnvAndMatchASingleEnv) {
  VectorEnv v(3, [](int) { return std::make_unique<CarRacingEnv>(); }, 2);
  v.reset(7);
  CarRacingEnv single;
  std::vector<std::uint8_t> o(single.spec().obs_bytes());
  single.reset(9, o.data());  // env 2 of the vector gets seed 7 + 2
  EXPECT_EQ(std::memcmp(o.data(), v.obs() + 2 * o.size(), o.size()), 0);
  EXPECT_NE(std::memcmp(v.obs(), v.obs() + o.size(), o.size()), 0);
}

TEST(VectorEnv, AutoResetKeepsTheFinalObservationAndStatistics) {
  VectorEnv v(2, [](int) { return std::make_unique<Pendulum>(200); }, 2);
  v.reset(0);
  Pendulum ref;
  float ro[3];
  ref.reset(1, ro);  // env 1
  std::vector<float> act = {0.5f, -0.5f};
  for (int t = 0; t < 200; ++t) {
    v.step(act.data());
    const float u = -0.5f;
    const EnvStep r = ref.step(&u, ro);
    if (t < 199) {
      ASSERT_FALSE(v.results()[1].truncated);
    } else {
      ASSERT_TRUE(v.results()[1].truncated);
      EXPECT_TRUE(v.results()[1].episode_done);
      EXPECT_NEAR(v.results()[1].episode_return, r.episode_return, 1e-9);
      // The final observation is the pre-reset one; obs() already holds the next episode's first.
      EXPECT_EQ(std::memcmp(v.final_obs(1), ro, sizeof ro), 0);
      EXPECT_NE(std::memcmp(v.obs() + 12, ro, sizeof ro), 0);
    }
  }
  // Episode 1 of env 1 is seeded 0 + 1 + 1 * 2.
  ref.reset(3, ro);
  EXPECT_EQ(std::memcmp(v.obs() + 12, ro, sizeof ro), 0);
  EXPECT_EQ(v.episode_seed(1), 3u);
}

// With the progress plane too: its count is the replayed episode's, not stored.
TEST(VectorEnv, SaveLoadRebuildsTheExactStateByReplay) {
  for (const int plane : {0, 30}) {
    SCOPED_TRACE("progress_plane " + std::to_string(plane));
    auto make = [plane](int) {
      return std::make_unique<CarRacingEnv>(PipelineConfig{}, TrainingAids{}, AgentObs{plane});
    };
    VectorEnv a(2, make, 2), b(2, make, 1);
    a.reset(5);
    std::vector<float> act(6);
    auto actions = [&](int t) {
      for (int i = 0; i < 2; ++i) act[3 * i] = 0.4f * std::sin(0.3f * t + i), act[3 * i + 1] = 0.7f, act[3 * i + 2] = 0;
      return act.data();
    };
    for (int t = 0; t < 30; ++t) a.step(actions(t));
    std::stringstream ss;
    a.save_state(ss);
    b.load_state(ss);
    const std::size_t ob = a.spec().obs_bytes();
    EXPECT_EQ(std::memcmp(a.obs(), b.obs(), 2 * ob), 0);
    for (int t = 30; t < 60; ++t) {
      a.step(actions(t));
      b.step(actions(t));
      ASSERT_EQ(std::memcmp(a.obs(), b.obs(), 2 * ob), 0) << "step " << t;
      ASSERT_EQ(a.results()[0].reward, b.results()[0].reward);
    }
    std::stringstream bad("xx");
    EXPECT_THROW(b.load_state(bad), std::runtime_error);
  }
}

TEST(VectorEnv, ErrorsInWorkersReachTheCaller) {
  VectorEnv v(2, [](int) { return std::make_unique<Pendulum>(); }, 2);
  v.reset(0);
  std::vector<float> act = {0.f, NAN};
  EXPECT_THROW(v.step(act.data()), std::invalid_argument);
}

// A saved state whose actions the envs refuse (found by fuzzing checkpoint.bin: a NaN torque among
// Pendulum's replayed actions) is a corrupted state, std::runtime_error, not the env's own
// invalid_argument escaping a checkpoint load.
TEST(VectorEnv, AStateWithActionsTheEnvsRefuseIsCorrupted) {
  VectorEnv a(2, [](int) { return std::make_unique<Pendulum>(); }, 1);
  a.reset(3);
  std::vector<float> act = {0.5f, -0.5f};
  for (int t = 0; t < 5; ++t) a.step(act.data());
  std::stringstream ss;
  a.save_state(ss);
  std::string state = ss.str();
  const float nan = NAN;
  std::memcpy(state.data() + 4 * sizeof(std::uint64_t), &nan, sizeof nan);  // env 0's first action
  std::stringstream corrupted(state);
  try {
    a.load_state(corrupted);
    FAIL() << "a NaN action in the saved state was replayed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}
