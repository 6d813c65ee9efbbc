// The anti-aliased rasteriser: exact area coverage on axis-aligned edges, the half-plane coverage
// formula, and seamless hard edges between adjacent polygons.
#include <cmath>

#include <gtest/gtest.h>

#include "env/raster.h"

using namespace kerb::env;

TEST(Raster, HalfplaneCoverageIsTheSquaresArea) {
  // Axis-aligned: linear in the distance. Diagonal: quadratic ends, 0.5 through the centre.
  EXPECT_DOUBLE_EQ(halfplane_coverage(0.0, 0.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(halfplane_coverage(0.25, 0.0, 1.0), 0.75);
  EXPECT_DOUBLE_EQ(halfplane_coverage(-0.6, 0.0, 1.0), 0.0);
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(halfplane_coverage(0.0, s, s), 0.5, 1e-12);
  // At distance d along the diagonal the uncovered corner triangle has legs (w - d)*sqrt(2).
  const double d = 0.3, w = s;
  const double leg = (w - d) * std::sqrt(2.0);
  EXPECT_NEAR(halfplane_coverage(d, s, s), 1 - leg * leg / 2, 1e-12);
  // Monotone and symmetric for an arbitrary angle.
  const double a = std::cos(0.4), b = std::sin(0.4);
  double prev = 0;
  for (double x = -1; x <= 1; x += 0.01) {
    const double c = halfplane_coverage(x, std::min(a, b), std::max(a, b));
    EXPECT_GE(c, prev - 1e-12);
    EXPECT_NEAR(c + halfplane_coverage(-x, std::min(a, b), std::max(a, b)), 1.0, 1e-12);
    prev = c;
  }
}

TEST(Raster, AxisAlignedRectangleHasExactCoverage) {
  cv::Mat img(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  Raster r(img);
  const Pt q[4] = {{2.25, 3.0}, {6.5, 3.0}, {6.5, 5.75}, {2.25, 5.75}};
  r.fill_convex(q, 4, {200, 100, 40});
  double sum = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) sum += img.at<cv::Vec3b>(y, x)[0];
  EXPECT_NEAR(sum / 200.0, 4.25 * 2.75, 0.05);  // area, up to 8-bit rounding per pixel
  EXPECT_EQ(img.at<cv::Vec3b>(4, 4)[0], 200);
  EXPECT_EQ(img.at<cv::Vec3b>(4, 2)[0], 150);   // 3/4 covered
  EXPECT_EQ(img.at<cv::Vec3b>(5, 4)[0], 150);   // 3/4 covered
  EXPECT_EQ(img.at<cv::Vec3b>(4, 6)[1], 50);    // 1/2 covered
  EXPECT_EQ(img.at<cv::Vec3b>(8, 8)[0], 0);
}

TEST(Raster, HardSharedEdgesLeaveNoSeam) {
  // A strip of quads sharing slanted hard edges, drawn over black: every pixel well inside the
  // strip must be fully white, none counted twice (there is no "twice" for white on white, so the
  // second pass uses a dark colour over the first and checks the partition instead).
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  Raster r(img);
  const double xs[5] = {3.1, 11.7, 19.2, 27.9, 36.4};
  for (int i = 0; i < 4; ++i) {
    const Pt q[4] = {{xs[i], 5.3}, {xs[i] + 2.37, 34.6}, {xs[i + 1] + 2.37, 34.6}, {xs[i + 1], 5.3}};
    r.fill_convex(q, 4, {255, 255, 255}, 0b0101u);  // edges 0 and 2 are the shared ones
  }
  for (int y = 8; y < 32; ++y)
    for (int x = 8; x < 34; ++x) ASSERT_EQ(img.at<cv::Vec3b>(y, x)[0], 255) << "seam at " << x << "," << y;
  // Each pixel centre belongs to exactly one quad: count ownership with additive passes.
  cv::Mat count(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < 4; ++i) {
    cv::Mat one(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
    Raster ro(one);
    const Pt q[4] = {{xs[i], 5.3}, {xs[i] + 2.37, 34.6}, {xs[i + 1] + 2.37, 34.6}, {xs[i + 1], 5.3}};
    ro.fill_convex(q, 4, {1, 1, 1}, 0b0101u);
    count += one;
  }
  for (int y = 8; y < 32; ++y)
    for (int x = 8; x < 34; ++x) ASSERT_EQ(count.at<cv::Vec3b>(y, x)[0], 1) << "pixel " << x << "," << y;
}

TEST(Raster, ClipsToTheImage) {
  cv::Mat img(8, 8, CV_8UC3, cv::Scalar(0, 0, 0));
  Raster r(img);
  const Pt q[4] = {{-50, -50}, {60, -40}, {55, 70}, {-45, 65}};
  r.fill_convex(q, 4, {9, 9, 9});
  EXPECT_EQ(cv::countNonZero(img.reshape(1) == 9), 8 * 8 * 3);
  const Pt away[3] = {{100, 100}, {120, 100}, {110, 130}};
  r.fill_convex(away, 3, {1, 1, 1});
  EXPECT_EQ(cv::countNonZero(img.reshape(1) == 9), 8 * 8 * 3);
}
