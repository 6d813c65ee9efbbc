// Videos and contact sheets are written, complete and readable.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <cmath>
#include <cstdio>

#include <gif_lib.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "env/carracing/car_racing.h"
#include "env/core/video.h"

using namespace kerb::env;

namespace {
std::string tmp(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }
}  // namespace

TEST(Video, Mp4AndGifOfAnEpisode) {
  CarRacing env;
  env.reset(0);
  VideoRecorder mp4(tmp("kerb_test.mp4"), 600, 400), gif(tmp("kerb_test.gif"), 600, 400);
  for (int i = 0; i < 30; ++i) {
    env.step(Action{0.2, 0.7, 0});
    const cv::Mat f = env.render_frame();
    mp4.add(f);
    gif.add(f);
  }
  mp4.close();
  gif.close();
  cv::VideoCapture cap(tmp("kerb_test.mp4"));
  ASSERT_TRUE(cap.isOpened());
  int n = 0, width = 0;
  for (cv::Mat frame; cap.read(frame);) ++n, width = frame.cols;
  EXPECT_EQ(n, 30);
  EXPECT_EQ(width, 600);
  std::ifstream g(tmp("kerb_test.gif"), std::ios::binary);
  char head[6];
  g.read(head, 6);
  EXPECT_EQ(std::string(head, 6), "GIF89a");
  EXPECT_GT(std::filesystem::file_size(tmp("kerb_test.gif")), 30u * 1000);
  EXPECT_THROW(VideoRecorder(tmp("x.avi"), 600, 400), std::invalid_argument);
  VideoRecorder wrong(tmp("kerb_wrong.gif"), 600, 400);
  EXPECT_THROW(wrong.add(cv::Mat(10, 10, CV_8UC3)), std::invalid_argument);
}

TEST(Video, ContactSheetLaysOutEveryFrame) {
  std::vector<cv::Mat> stacks(2, cv::Mat(4, 84 * 84, CV_8UC1, cv::Scalar(7)));
  stacks[1].row(3).setTo(200);
  write_contact_sheet(tmp("kerb_sheet.png"), stacks, 84, 84, 2);
  const cv::Mat s = cv::imread(tmp("kerb_sheet.png"), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(s.rows, 2 * (168 + 2));
  ASSERT_EQ(s.cols, 4 * (168 + 2));
  EXPECT_EQ(s.at<std::uint8_t>(10, 10), 7);
  EXPECT_EQ(s.at<std::uint8_t>(170 + 10, 3 * 170 + 10), 200);
}

// A GIF shows the env's own colours: decoded frames are within 2/255 of the frames recorded on
// average, and every gray pixel (the road) is still gray. A fixed 6x7x6 colour cube fails both:
// it turns the road's (102, 102, 102) into (102, 85, 102), and the test shows it failing.
TEST(Video, GifKeepsTheFramesColours) {
  CarRacing env;
  env.reset(2);
  std::vector<cv::Mat> frames;
  VideoRecorder gif(tmp("kerb_colours.gif"), 600, 400);
  for (int i = 0; i < 80; ++i) {
    env.step(Action{static_cast<float>(0.3 * std::sin(0.1 * i)), 0.6f, 0});
    if (i % 4) continue;
    frames.push_back(env.render_frame().clone());
    gif.add(frames.back());
  }
  gif.close();
  int err = 0;
  GifFileType* g = DGifOpenFileName(tmp("kerb_colours.gif").c_str(), &err);
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(DGifSlurp(g), GIF_OK);
  ASSERT_EQ(g->ImageCount, static_cast<int>(frames.size()));
  // The 6x7x6 cube Kerb's GIFs used before, as the check's proof that it can fail.
  auto cube = [](int v, int levels) { return ((v * (levels - 1) + 127) / 255) * 255 / (levels - 1); };
  double worst_mean = 0, cube_mean = 0;
  long grays = 0, grays_kept = 0, cube_grays_kept = 0;
  for (int k = 0; k < g->ImageCount; ++k) {
    const SavedImage& im = g->SavedImages[k];
    const ColorMapObject* cmap = im.ImageDesc.ColorMap ? im.ImageDesc.ColorMap : g->SColorMap;
    ASSERT_NE(cmap, nullptr);
    double sum = 0;
    for (int y = 0; y < 400; ++y)
      for (int x = 0; x < 600; ++x) {
        const GifColorType c = cmap->Colors[im.RasterBits[y * 600 + x]];
        const auto s = frames[k].at<cv::Vec3b>(y, x);
        sum += std::abs(c.Red - s[0]) + std::abs(c.Green - s[1]) + std::abs(c.Blue - s[2]);
        const int cr = cube(s[0], 6), cg = cube(s[1], 7), cb = cube(s[2], 6);
        cube_mean += std::abs(cr - s[0]) + std::abs(cg - s[1]) + std::abs(cb - s[2]);
        if (s[0] == s[1] && s[1] == s[2]) {
          ++grays;
          grays_kept += c.Red == c.Green && c.Green == c.Blue;
          cube_grays_kept += cr == cg && cg == cb;
        }
      }
    worst_mean = std::max(worst_mean, sum / (600.0 * 400 * 3));
  }
  DGifCloseFile(g, &err);
  cube_mean /= 600.0 * 400 * 3 * frames.size();
  std::printf("GIF colour error per channel value: worst frame %.2f / 255 (the fixed cube: %.2f on average)\n",
              worst_mean, cube_mean);
  EXPECT_LE(worst_mean, 2.0);
  EXPECT_GT(grays, 0);
  EXPECT_EQ(grays_kept, grays);
  EXPECT_GT(cube_mean, 2.0);
  EXPECT_LT(cube_grays_kept, grays);
}
