// Videos and contact sheets are written, complete and readable.
#include <cstdio>
#include <filesystem>
#include <fstream>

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
