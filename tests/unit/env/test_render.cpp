// Frames against Gymnasium's: mean absolute difference per channel value over the 96x96 frames of
// script A (seed 0). The bar is 6/255; measured here 0.9 (reset) to 2.7 (step 100).
#include <algorithm>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "env/carracing/car_racing.h"
#include "env/carracing/render.h"
#include "env/core/numpy_rng.h"
#include "env/carracing/track.h"
#include "vectors.h"

using namespace kerb::env;

TEST(Render, ObservationsAreCloseToGymnasiumsPixels) {
  const auto& run = kerb::test::vectors_json("run_seed0_scriptA.json");
  const auto actions = kerb::test::script_actions(run);
  CarRacing env;
  const double reset_mad = kerb::test::mean_abs_diff(env.reset(0), kerb::test::reference_png_rgb("seed0_scriptA_reset"));
  EXPECT_LT(reset_mad, 6.0);
  RecordProperty("mad_reset", std::to_string(reset_mad));
  const std::map<int, std::string> frames = {{0, "step000"}, {10, "step010"}, {49, "step049"},
                                             {50, "step050"}, {100, "step100"}, {200, "step200"}};
  for (std::size_t i = 0; i < actions.size(); ++i) {
    env.step(actions[i]);
    auto it = frames.find(static_cast<int>(i));
    if (it == frames.end()) continue;
    const double mad =
        kerb::test::mean_abs_diff(env.observation(), kerb::test::reference_png_rgb("seed0_scriptA_" + it->second));
    EXPECT_LT(mad, 6.0) << it->second;
    std::printf("  frame %s: mean |diff| %.2f / 255\n", it->second.c_str(), mad);
  }
}

// The indicator bar's rows alone (84..95 of 96): bars a fraction of a pixel wide or high must
// keep the area pygame fills for them (integer vertices, inclusive spans), not their exact area.
TEST(Render, IndicatorBarIsCloseToGymnasiums) {
  const auto& run = kerb::test::vectors_json("run_seed0_scriptA.json");
  const auto actions = kerb::test::script_actions(run);
  CarRacing env;
  env.reset(0);
  const cv::Rect bar(0, 84, 96, 12);
  const std::map<int, std::string> frames = {{10, "step010"}, {49, "step049"}, {50, "step050"},
                                             {100, "step100"}, {200, "step200"}};
  double worst = 0;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    env.step(actions[i]);
    auto it = frames.find(static_cast<int>(i));
    if (it == frames.end()) continue;
    const cv::Mat ref = kerb::test::reference_png_rgb("seed0_scriptA_" + it->second);
    const double mad = kerb::test::mean_abs_diff(env.observation()(bar), ref(bar));
    std::printf("  bar %s: mean |diff| %.2f / 255\n", it->second.c_str(), mad);
    worst = std::max(worst, mad);
  }
  EXPECT_LT(worst, 2.3);  // 2.01 measured; exact-area bars give 2.44
}

TEST(Render, ObservationLayoutHasTheIndicatorBar) {
  CarRacing env;
  env.reset(0);
  for (int i = 0; i < 60; ++i) env.step(Action{0, 1, 0});
  const cv::Mat& obs = env.observation();
  // Rows 84..95 are the black bar; the white speed bar grows at x 12..14 from row 94 upwards.
  EXPECT_EQ(obs.at<cv::Vec3b>(86, 40), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(obs.at<cv::Vec3b>(92, 13), cv::Vec3b(255, 255, 255));
  // The car sits around column 48, rows 67..76, red hull.
  const cv::Vec3b car = obs.at<cv::Vec3b>(72, 48);
  EXPECT_GT(car[0], 150);
  EXPECT_LT(car[1], 60);
}

TEST(Render, VideoFrameIs600x400) {
  CarRacing env;
  env.reset(0);
  for (int i = 0; i < 80; ++i) env.step(Action{0.3, 0.8, 0});
  const cv::Mat f = env.render_frame();
  EXPECT_EQ(f.cols, 600);
  EXPECT_EQ(f.rows, 400);
  // The observation and the video frame show the same scene: downscaled, they agree closely.
  cv::Mat small;
  cv::resize(f, small, cv::Size(96, 96), 0, 0, cv::INTER_AREA);
  EXPECT_LT(kerb::test::mean_abs_diff(small, env.observation()), 6.0);
}

// Visibility is tested per run of polygons first; a run's circle must enclose each of its polygons'
// circles, or a visible tile could be culled with its run.
TEST(Render, RoadRunsEncloseTheirPolygonsInOrder) {
  NumpyRng rng(0);
  const Track t = generate_track(rng);
  std::vector<Tile> tiles(t.size());
  const RoadMesh mesh = build_road_mesh(t, tiles);
  ASSERT_FALSE(mesh.runs.empty());
  std::size_t next = 0;
  for (const RoadMesh::Run& run : mesh.runs) {
    EXPECT_EQ(run.begin, next);
    ASSERT_LT(run.begin, run.end);
    next = run.end;
    for (std::size_t i = run.begin; i < run.end; ++i) {
      const RoadPoly& p = mesh.polys[i];
      EXPECT_LE(std::hypot(p.centre.x - run.centre.x, p.centre.y - run.centre.y) + p.radius, run.radius + 1e-9);
      for (const Vec2d& v : p.quad) EXPECT_LE(std::hypot(v.x - p.centre.x, v.y - p.centre.y), p.radius + 1e-9);
    }
  }
  EXPECT_EQ(next, mesh.polys.size());
}

// The score is formatted only when the reward leaves the interval that prints the same: a renderer
// that has drawn every earlier reward must draw each one as a fresh renderer does.
TEST(Render, CachedScoreMatchesAFreshRenderer) {
  Renderer cached;
  Scene s;
  s.t = 2;  // zoomed in fully; no road, no car motion needed
  for (double r : {0.0, 0.3, -0.3, -0.49, -0.51, -1.49, -1.51, 0.49, 0.51, 1.49, 1.5, 2.5, 3.49, 999.6, 1000.4,
                   -100.2, 12.51, 12.49, 12.5000001, 0.0}) {
    s.reward = r;
    cv::Mat a(96, 96, CV_8UC3), b(96, 96, CV_8UC3);
    cached.draw(s, a, false);
    Renderer().draw(s, b, false);
    ASSERT_EQ(cv::countNonZero(a.reshape(1) != b.reshape(1)), 0) << "reward " << r;
  }
}

// The hull's coverage is recorded once per image size and replayed while its pixels stay put. A
// renderer that has drawn every earlier frame, at both sizes in turn, through the zoom and after it,
// must draw each frame as a fresh renderer does.
TEST(Render, CachedHullMatchesAFreshRenderer) {
  Renderer cached;
  Scene s;
  int frames = 0;
  for (double t : {0.0, 0.5, 0.98, 1.0, 1.0, 1.3, 2.0, 0.02, 0.02, 3.0}) {
    s.t = t;
    s.hull = {3.0 * t, -2.0 + t, 0.7 * t - 1};
    for (int k = 0; k < 4; ++k) s.wheels[k] = {s.hull.x + (k % 2 ? 1.0 : -1.0), s.hull.y + (k < 2 ? 1.5 : -1.5), s.hull.angle};
    for (const cv::Size size : {cv::Size(96, 96), cv::Size(600, 400), cv::Size(96, 96)}) {
      cv::Mat a(size, CV_8UC3), b(size, CV_8UC3);
      cached.draw(s, a, false);
      Renderer().draw(s, b, false);
      ASSERT_EQ(cv::countNonZero(a.reshape(1) != b.reshape(1)), 0) << "t " << t << " size " << size;
      ++frames;
    }
  }
  // The hull is drawn: red where the car sits.
  cv::Mat a(96, 96, CV_8UC3);
  cached.draw(s, a, false);
  EXPECT_GT(a.at<cv::Vec3b>(72, 48)[0], 150);
  EXPECT_EQ(frames, 30);
}
