// The observation pipeline, one wrapper at a time, and the whole of it.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "env/carracing/carracing_agent_env.h"
#include "env/carracing/track.h"
#include "env/carracing/wrappers.h"

using namespace kerb::env;

namespace {
std::unique_ptr<FrameEnv> base(CarRacingConfig c = {}) { return std::make_unique<CarRacingFrames>(c); }
}  // namespace

TEST(SkipZoom, ResetReturnsTheFrameAfterTheZoomFrames) {
  SkipZoom z(base(), 50);
  const cv::Mat f = z.reset(0).clone();
  CarRacing ref;
  ref.reset(0);
  double r = 0;
  for (int i = 0; i < 50; ++i) r += ref.step(Action{}).reward;
  EXPECT_EQ(cv::norm(f, ref.observation(), cv::NORM_L1), 0.0);
  EXPECT_NEAR(z.reset_reward(), r, 1e-12);  // 2000/N - 5.0 for seed 0
  EXPECT_NEAR(z.reset_reward(), 2000.0 / 319 - 0.1 * 50, 1e-9);
  EXPECT_THROW(SkipZoom(base(), -1), std::invalid_argument);
}

TEST(FrameSkip, SumsRewardsAndRendersTheLastFrame) {
  FrameSkip fs(base(), 4);
  fs.reset(0);
  CarRacing ref;
  ref.reset(0);
  for (int step = 0; step < 30; ++step) {
    const Action a{0.1 * std::sin(step), 0.8, 0.0};
    const StepResult r = fs.step(a, true);
    double sum = 0;
    for (int k = 0; k < 4; ++k) sum += ref.step(a).reward;
    ASSERT_NEAR(r.reward, sum, 1e-12) << "agent step " << step;
    ASSERT_EQ(fs.frames_last_step(), 4);
  }
  EXPECT_EQ(cv::norm(fs.frame(), ref.observation(), cv::NORM_L1), 0.0);
}

TEST(FrameSkip, StopsEarlyOnTerminationInsideASkip) {
  // Script D leaves the playfield on frame 310 (index 309); with skip 4 from reset that is agent
  // step 77 (frames 308..311), which must stop after 2 frames with the -100.
  FrameSkip fs(base(), 4);
  fs.reset(0);
  StepResult r;
  int agent_steps = 0;
  do {
    r = fs.step(Action{0, static_cast<float>(0.3), 0}, true);
    ++agent_steps;
  } while (!r.terminated && agent_steps < 200);
  ASSERT_TRUE(r.terminated);
  EXPECT_EQ(agent_steps, 78);
  EXPECT_EQ(fs.frames_last_step(), 2);
  EXPECT_NEAR(r.reward, -100 + -0.1, 1e-9);  // frame 308's -0.1, then the -100 replacing frame 309's
  // The frame shown is the one where the episode ended.
  CarRacing ref;
  ref.reset(0);
  for (int i = 0; i < 310; ++i) ref.step(Action{0, static_cast<float>(0.3), 0});
  EXPECT_EQ(cv::norm(fs.frame(), ref.observation(), cv::NORM_L1), 0.0);
}

TEST(GrayResize, LuminanceAndBothLayouts) {
  GrayResize crop(base(), GrayLayout::kCrop);
  const cv::Mat g = crop.reset(0).clone();
  CarRacing ref;
  const cv::Mat& rgb = ref.reset(0);
  ASSERT_EQ(g.rows, 84);
  ASSERT_EQ(g.cols, 84);
  ASSERT_EQ(g.type(), CV_8UC1);
  for (int y = 0; y < 84; y += 7)
    for (int x = 0; x < 84; x += 7) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(y, x + 6);
      const double lum = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      ASSERT_NEAR(g.at<std::uint8_t>(y, x), lum, 0.6) << x << "," << y;
    }
  // Grass (102, 204, 102) -> 0.299*102 + 0.587*204 + 0.114*102 = 162.5
  GrayResize full(base(), GrayLayout::kResize, true);
  const cv::Mat f = full.reset(0);
  ASSERT_EQ(f.type(), CV_32FC1);
  double mx = 0;
  cv::minMaxLoc(f, nullptr, &mx);
  EXPECT_LE(mx, 1.0);
  // The bar is kept in this layout: the bottom rows are black.
  EXPECT_LT(f.at<float>(83, 40), 0.05f);
}

TEST(FrameStack, ResetFillsAndStepsShiftOldestOut) {
  auto gray = std::make_unique<GrayResize>(base());
  FrameStack st(std::move(gray), 4);
  const cv::Mat s0 = st.reset(0).clone();
  ASSERT_EQ(s0.rows, 4);
  ASSERT_EQ(s0.cols, 84 * 84);
  for (int k = 1; k < 4; ++k) EXPECT_EQ(cv::norm(s0.row(0), s0.row(k), cv::NORM_L1), 0.0);
  std::vector<cv::Mat> seen = {s0.row(3).clone()};
  for (int i = 0; i < 5; ++i) {
    st.step(Action{0.5, 1.0, 0}, true);
    seen.push_back(st.frame().row(3).clone());
  }
  // After 5 steps: rows hold frames 2, 3, 4, 5 (oldest first).
  for (int k = 0; k < 4; ++k) EXPECT_EQ(cv::norm(st.frame().row(k), seen[2 + k], cv::NORM_L1), 0.0) << k;
  EXPECT_GT(cv::norm(seen[1], seen[5], cv::NORM_L1), 0.0);
}

TEST(CarRacingEnv, PipelineShapesStatisticsAndTrueReward) {
  CarRacingEnv env;
  const EnvSpec& s = env.spec();
  EXPECT_EQ(s.obs_shape, (std::vector<int>{4, 84, 84}));
  EXPECT_EQ(s.obs_type, ObsType::kU8);
  EXPECT_EQ(s.max_episode_steps, 238);  // (1000 - 50) / 4 rounded up
  std::vector<std::uint8_t> obs(s.obs_bytes());
  env.reset(0, obs.data());
  const float a[3] = {0, 0, 0};
  EnvStep r;
  int steps = 0;
  double sum = 0;
  do {
    r = env.step(a, obs.data());
    sum += r.true_reward;
    ++steps;
  } while (!r.episode_done);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(steps, 238);
  EXPECT_EQ(r.episode_length, 238);
  // The do-nothing episode's true return counts every one of the 1000 frames: -93.7304 (Gymnasium).
  EXPECT_NEAR(r.episode_return, -93.73040752350991, 1e-6);
  EXPECT_NEAR(sum, r.episode_return - (2000.0 / 319 - 5.0), 1e-6);
  const float nan_action[3] = {NAN, 0, 0};
  EXPECT_THROW(env.step(nan_action, obs.data()), std::invalid_argument);
}

TEST(CarRacingEnv, TrainingAidsChangeOnlyTheLearnersReward) {
  TrainingAids aids;
  aids.no_progress_steps = 10;
  aids.grass_penalty = 0.5;
  CarRacingEnv env({}, aids), plain;
  std::vector<std::uint8_t> o1(env.spec().obs_bytes()), o2(o1.size());
  env.reset(0, o1.data());
  plain.reset(0, o2.data());
  const float a[3] = {0, 0, 0};
  EnvStep r, p;
  int steps = 0;
  do {
    r = env.step(a, o1.data());
    p = plain.step(a, o2.data());
    EXPECT_EQ(r.true_reward, p.true_reward);
    ++steps;
  } while (!r.episode_done);
  // Standing still: the first step reports tiles 0 and 1 (the reset-step quirk) as new, then ten
  // steps without a new tile end the episode.
  EXPECT_EQ(steps, 11);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(p.episode_done);
}

TEST(Track, AlongTrackSpeedIsTheVelocityAlongTheNearestSegment) {
  Track t;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 10}, {0, 10}})
    t.points.push_back({0, 0, x, y});
  EXPECT_NEAR(along_track_speed(t, 5, 0.5, 3, 1), 3, 1e-12);
  EXPECT_NEAR(along_track_speed(t, 5, -0.5, -3, 0), -3, 1e-12);
  EXPECT_NEAR(along_track_speed(t, 10.5, 5, 0, 2), 2, 1e-12);
  EXPECT_NEAR(along_track_speed(t, 0.4, 5, 0, 2), -2, 1e-12);  // the closing segment, (0,10) -> (0,0)
}

namespace {
// The env's current track with the lap's order reversed, the start and the car's heading kept: the
// car's first straight is then driven backwards.
void reverse_the_lap(CarRacingEnv& env) {
  Track reversed = env.car_racing().track();
  std::reverse(reversed.points.begin() + 1, reversed.points.end());
  std::reverse(reversed.border.begin() + 1, reversed.border.end());
  env.car_racing().set_custom_track(reversed);
}
}  // namespace

// Off the road, driving backwards and standing still, as the eval commands count them: the car
// stands until it is given gas, then drives its first straight on the road and the right way; at
// full lock it ends on the grass. On the same track with the lap's order reversed (the start and
// the car's heading kept), the same straight is driven backwards.
TEST(CarRacingEnv, ReportsOffRoadWrongWayAndStandingSteps) {
  const float still[3] = {0, 0, 0}, gas[3] = {0, 0.5f, 0}, lock[3] = {1, 0.3f, 0};
  CarRacingEnv env;
  std::vector<std::uint8_t> o(env.spec().obs_bytes());
  env.reset(0, o.data());
  for (int t = 0; t < 5; ++t) {
    const EnvStep r = env.step(still, o.data());
    EXPECT_FALSE(r.off_road || r.wrong_way) << t;
    EXPECT_TRUE(r.standing) << t;
  }
  for (int t = 0; t < 8; ++t) {
    const EnvStep r = env.step(gas, o.data());
    EXPECT_FALSE(r.off_road || r.wrong_way) << t;
    if (t >= 2) {
      EXPECT_FALSE(r.standing) << t;
    }
  }
  int off = 0;
  for (int t = 0; t < 150; ++t) {
    const EnvStep r = env.step(lock, o.data());
    off += r.off_road;
    EXPECT_FALSE(r.off_road && r.wrong_way);
  }
  EXPECT_GT(off, 0);

  reverse_the_lap(env);
  env.reset(0, o.data());
  int backwards = 0;
  for (int t = 0; t < 8; ++t) backwards += env.step(gas, o.data()).wrong_way;
  EXPECT_GE(backwards, 5);  // all but the first steps, below the speed threshold
}

// The wrong-way aid ends the learner's episode as a crash (terminated) at the step that makes its
// count of consecutive backwards steps; the true reward and the frames are the plain env's.
TEST(CarRacingEnv, WrongWayAidEndsTheEpisodeAfterItsCountOfBackwardsSteps) {
  TrainingAids aids;
  aids.wrong_way_steps = 3;
  CarRacingEnv env({}, aids), plain;
  for (CarRacingEnv* e : {&env, &plain}) {
    std::vector<std::uint8_t> o(e->spec().obs_bytes());
    e->reset(0, o.data());
    reverse_the_lap(*e);
  }
  std::vector<std::uint8_t> o1(env.spec().obs_bytes()), o2(o1.size());
  env.reset(0, o1.data());
  plain.reset(0, o2.data());
  const float gas[3] = {0, 0.5f, 0};
  int run = 0, ended_at = -1;
  for (int t = 0; t < 12 && ended_at < 0; ++t) {
    const EnvStep r = env.step(gas, o1.data()), p = plain.step(gas, o2.data());
    ASSERT_EQ(r.true_reward, p.true_reward) << t;
    ASSERT_EQ(std::memcmp(o1.data(), o2.data(), o1.size()), 0) << t;
    ASSERT_EQ(r.wrong_way, p.wrong_way) << t;
    ASSERT_FALSE(p.episode_done) << t;
    run = p.wrong_way ? run + 1 : 0;
    ASSERT_EQ(r.episode_done, run >= 3) << t;
    if (r.episode_done) {
      EXPECT_TRUE(r.terminated);
      EXPECT_FALSE(r.truncated);
      ended_at = t;
    }
  }
  EXPECT_GE(ended_at, 0) << "the aid never ended the backwards drive";
}

// The progress plane: a fifth channel, uniform, the steps since the last new tile scaled to
// 0..255 and saturating; the four frames are the plain env's, byte for byte.
TEST(CarRacingEnv, ProgressPlaneCountsTheStepsSinceTheLastNewTile) {
  AgentObs extra;
  extra.progress_plane = 5;
  CarRacingEnv env({}, {}, extra), plain;
  EXPECT_EQ(env.spec().obs_shape, (std::vector<int>{5, 84, 84}));
  const std::size_t frames = plain.spec().obs_bytes(), plane = 84 * 84;
  ASSERT_EQ(env.spec().obs_bytes(), frames + plane);
  std::vector<std::uint8_t> o(env.spec().obs_bytes()), p(frames);
  auto plane_value = [&]() -> int {
    for (std::size_t i = 1; i < plane; ++i)
      if (o[frames + i] != o[frames]) return -1;  // not uniform
    return o[frames];
  };
  env.reset(0, o.data());
  plain.reset(0, p.data());
  EXPECT_EQ(std::memcmp(o.data(), p.data(), frames), 0);
  EXPECT_EQ(plane_value(), 0);
  // Standing still: the first step reports tiles 0 and 1 as new (the reset-step quirk), then none.
  const float still[3] = {0, 0, 0};
  const int expected[] = {0, 51, 102, 153, 204, 255, 255, 255};
  for (int t = 0; t < 8; ++t) {
    env.step(still, o.data());
    plain.step(still, p.data());
    ASSERT_EQ(std::memcmp(o.data(), p.data(), frames), 0) << t;
    ASSERT_EQ(plane_value(), expected[t]) << t;
  }
  // Full gas: the step that reaches a new tile clears the count.
  const float gas[3] = {0, 1, 0};
  int tiles = -1, cleared_at = -1;
  for (int t = 0; t < 40 && cleared_at < 0; ++t) {
    const EnvStep r = env.step(gas, o.data());
    if (tiles >= 0 && r.tiles_visited > tiles) cleared_at = t;
    tiles = r.tiles_visited;
    if (cleared_at < 0) {
      ASSERT_GT(plane_value(), 0) << t;
    }
  }
  ASSERT_GE(cleared_at, 0) << "no new tile under full gas";
  EXPECT_EQ(plane_value(), 0);
  extra.progress_plane = -1;
  EXPECT_THROW(CarRacingEnv({}, {}, extra), std::invalid_argument);
}

// The discrete agent env steps the 5 actions as their continuous equivalents: gas (3) is
// {0, 0.2, 0}, steering right (1) {+0.6, 0, 0}. (The continuous API takes floats, 0.2f != 0.2, so
// the two runs agree to float precision, not bit for bit.)
TEST(CarRacingEnv, DiscreteActionsAreTheirContinuousEquivalents) {
  PipelineConfig dc;
  dc.car.continuous = false;
  CarRacingEnv disc(dc), cont;
  EXPECT_TRUE(disc.spec().discrete());
  EXPECT_EQ(disc.spec().num_actions, 5);
  std::vector<std::uint8_t> od(disc.spec().obs_bytes()), oc(od.size());
  disc.reset(3, od.data());
  cont.reset(3, oc.data());
  for (int t = 0; t < 40; ++t) {
    const bool turn = t >= 20;
    const float da[1] = {turn ? 1.f : 3.f};
    const float ca[3] = {turn ? 0.6f : 0.f, turn ? 0.f : 0.2f, 0.f};
    const EnvStep a = disc.step(da, od.data()), b = cont.step(ca, oc.data());
    ASSERT_NEAR(a.true_reward, b.true_reward, 1e-6) << t;
    ASSERT_EQ(a.tiles_visited, b.tiles_visited) << t;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < od.size(); ++i) differ += od[i] != oc[i];
    ASSERT_LE(differ, od.size() / 100) << "observation differs at step " << t;
  }
  const float bad[1] = {NAN};
  EXPECT_THROW(disc.step(bad, od.data()), std::invalid_argument);
}
