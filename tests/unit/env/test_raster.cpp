// The anti-aliased rasteriser: exact area coverage on axis-aligned edges, the half-plane coverage
// formula, and seamless hard edges between adjacent polygons.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "env/carracing/raster.h"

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

// fill_rect weighs each pixel by its exact overlap with the rectangle, also where the rectangle is
// thinner than a pixel (a product of per-edge coverages would overstate those: 0.7 x 0.6 for a bar
// 0.3 high), and draws nothing below the row limit or for an empty or NaN rectangle.
TEST(Raster, FillRectWeighsPixelsByTheirExactOverlap) {
  cv::RNG rng(4242);
  const cv::Vec3b bg(40, 80, 120);
  const Rgb8 c{240, 0, 200};
  int partial = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x0 = rng.uniform(-2.0, 13.0), y0 = rng.uniform(-2.0, 13.0);
    const double w = trial % 2 ? rng.uniform(0.05, 1.0) : rng.uniform(0.05, 8.0);
    const double h = trial % 3 ? rng.uniform(0.05, 1.0) : rng.uniform(0.05, 8.0);
    cv::Mat img(12, 12, CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
    Raster r(img);
    r.clip_rows(10);
    r.fill_rect(x0, y0, x0 + w, y0 + h, c);
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) {
        const double ox = std::max(0.0, std::min(x0 + w, x + 1.0) - std::max(x0, double(x)));
        const double oy = std::max(0.0, std::min(y0 + h, y + 1.0) - std::max(y0, double(y)));
        const double area = y < 10 ? ox * oy : 0.0;
        partial += area > 0.05 && area < 0.95;
        const cv::Vec3b got = img.at<cv::Vec3b>(y, x);
        const double want[3] = {bg[0] + (c.r - bg[0]) * area, bg[1] + (c.g - bg[1]) * area, bg[2] + (c.b - bg[2]) * area};
        for (int k = 0; k < 3; ++k)
          ASSERT_NEAR(got[k], want[k], 1.0) << "trial " << trial << " pixel " << x << "," << y << " channel " << k;
      }
  }
  EXPECT_GT(partial, 500);
  cv::Mat img(12, 12, CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
  const cv::Mat before = img.clone();
  Raster r(img);
  r.fill_rect(5, 5, 5, 8, c);
  r.fill_rect(6, 6, 4, 8, c);
  r.fill_rect(std::nan(""), 2, 8, 8, c);
  r.fill_rect(2, 2, 8, std::nan(""), c);
  EXPECT_EQ(cv::norm(img, before, cv::NORM_INF), 0.0);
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

TEST(Raster, ClipRowsLeavesTheRowsBelowUntouched) {
  cv::Mat img(10, 6, CV_8UC3, cv::Scalar(7, 7, 7));
  Raster r(img);
  r.clip_rows(4);
  r.clear({1, 2, 3});
  const Pt q[4] = {{-5, -5}, {20, -5}, {20, 20}, {-5, 20}};
  r.fill_convex(q, 4, {9, 9, 9});
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 6; ++x)
      ASSERT_EQ(img.at<cv::Vec3b>(y, x), y < 4 ? cv::Vec3b(9, 9, 9) : cv::Vec3b(7, 7, 7)) << x << "," << y;
  r.clip_rows(10);  // lifted again: the whole image
  r.fill_convex(q, 4, {5, 5, 5});
  EXPECT_EQ(cv::countNonZero(img.reshape(1) == 5), 10 * 6 * 3);
}

// Spans of every length from 1 to 70 pixels, at every start: exactly the span's pixels change, each
// to the colour in RGB order (the span writer copies in fixed-size, overlapping pieces).
TEST(Raster, SolidSpansOfEveryLengthWriteExactlyTheirPixels) {
  for (int x0 = 0; x0 < 4; ++x0)
    for (int len = 1; len <= 70; ++len) {
      cv::Mat img(1, 80, CV_8UC3, cv::Scalar(0, 0, 0));
      Raster r(img);
      // An axis-aligned rectangle on pixel boundaries is one solid span.
      const Pt q[4] = {{double(x0), 0}, {double(x0 + len), 0}, {double(x0 + len), 1}, {double(x0), 1}};
      r.fill_convex(q, 4, {10, 20, 30});
      for (int x = 0; x < 80; ++x) {
        const bool in = x >= x0 && x < x0 + len;
        ASSERT_EQ(img.at<cv::Vec3b>(0, x), in ? cv::Vec3b(10, 20, 30) : cv::Vec3b(0, 0, 0))
            << "start " << x0 << " length " << len << " pixel " << x;
      }
    }
}

namespace {
// Exact-enough coverage by supersampling: the fraction of a 32x32 grid of sample points of the
// pixel inside the convex polygon (either winding).
double supersampled(const Pt* v, int n, int px, int py) {
  constexpr int kSub = 32;
  double area2 = 0;
  for (int i = 0; i < n; ++i) area2 += v[i].x * v[(i + 1) % n].y - v[(i + 1) % n].x * v[i].y;
  int inside = 0;
  for (int sy = 0; sy < kSub; ++sy)
    for (int sx = 0; sx < kSub; ++sx) {
      const double x = px + (sx + 0.5) / kSub, y = py + (sy + 0.5) / kSub;
      bool in = true;
      for (int i = 0; i < n && in; ++i) {
        const Pt& p = v[i];
        const Pt& q = v[(i + 1) % n];
        in = ((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x)) * area2 >= 0;
      }
      inside += in;
    }
  return static_cast<double>(inside) / (kSub * kSub);
}
// A random convex n-gon: vertices on an ellipse with centre in [-4, x_max) x [-4, y_max), major radius
// in [r_min, r_max), minor radius that times [aspect_min, 1), any rotation, angles jittered. Returns
// the minor radius.
double random_convex(cv::RNG& rng, int n, double x_max, double y_max, double r_min, double r_max, double aspect_min,
                     Pt* v) {
  const double cx = rng.uniform(-4.0, x_max), cy = rng.uniform(-4.0, y_max);
  const double rx = rng.uniform(r_min, r_max), ry = rx * rng.uniform(aspect_min, 1.0), rot = rng.uniform(0.0, 6.3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * CV_PI * (i + rng.uniform(0.0, 0.4)) / n;
    const double ex = rx * std::cos(t), ey = ry * std::sin(t);
    v[i] = {cx + ex * std::cos(rot) - ey * std::sin(rot), cy + ex * std::sin(rot) + ey * std::cos(rot)};
  }
  return ry;
}
}  // namespace

// Random convex polygons (quads and octagons, thin and fat, every angle, partly off the image) against
// supersampled coverage. Where one edge alone cuts a pixel the rasteriser's coverage is exact, so
// every such pixel must match to 8-bit rounding plus sampling error. (Where two edges cut the same
// pixel it multiplies their coverages, an approximation: exact for perpendicular edges, not for a
// sliver thinner than a pixel.) The total must match the polygon's area for shapes wider than a few
// pixels.
TEST(Raster, RandomPolygonsMatchSupersampledCoverage) {
  cv::RNG rng(12345);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = trial % 2 == 0 ? 4 : 8;
    Pt v[8];
    const double ry = random_convex(rng, n, 28.0, 28.0, 0.8, 14.0, 0.15, v);
    cv::Mat img(24, 24, CV_8UC3, cv::Scalar(0, 0, 0));
    Raster r(img);
    r.fill_convex(v, n, {255, 255, 255});
    double drawn = 0, exact = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const double want = supersampled(v, n, x, y), got = img.at<cv::Vec3b>(y, x)[0] / 255.0;
        drawn += got, exact += want;
        // Edges whose line passes through the pixel square (within half its diagonal of the centre).
        int cutting = 0;
        for (int i = 0; i < n; ++i) {
          const Pt& p = v[i];
          const Pt& q = v[(i + 1) % n];
          const double len = std::hypot(q.x - p.x, q.y - p.y);
          const double d = ((q.x - p.x) * (y + 0.5 - p.y) - (q.y - p.y) * (x + 0.5 - p.x)) / len;
          cutting += std::abs(d) < 0.7072;
        }
        if (cutting > 1) continue;
        ++checked;
        ASSERT_NEAR(got, want, 0.03) << "trial " << trial << " pixel " << x << "," << y;
      }
    if (ry >= 3) {
      EXPECT_NEAR(drawn, exact, 0.02 * exact + 0.5) << "trial " << trial;
    }
  }
  EXPECT_GT(checked, 50000);
}

// A recorded mask replayed over any background writes exactly what fill_convex writes there, for
// random polygons with and without hard edges, under a row limit; recorded at another size or row
// limit it draws nothing.
TEST(Raster, RecordedMaskDrawsWhatFillConvexDraws) {
  cv::RNG rng(777);
  CoverageMask mask;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 3 + trial % 6;
    Pt v[8];
    random_convex(rng, n, 36.0, 28.0, 0.5, 16.0, 0.1, v);
    const unsigned hard = trial % 3 == 0 ? 0u : static_cast<unsigned>(rng.uniform(0, 256));
    const int limit = trial % 4 == 0 ? 17 : 24;
    const Rgb8 c{static_cast<std::uint8_t>(rng.uniform(0, 256)), static_cast<std::uint8_t>(rng.uniform(0, 256)),
                 static_cast<std::uint8_t>(rng.uniform(0, 256))};
    cv::Mat background(24, 32, CV_8UC3);
    rng.fill(background, cv::RNG::UNIFORM, 0, 256);
    cv::Mat drawn = background.clone(), replayed = background.clone();
    Raster a(drawn), b(replayed);
    a.clip_rows(limit);
    b.clip_rows(limit);
    a.fill_convex(v, n, c, hard);
    b.record_convex(v, n, mask, hard);
    ASSERT_TRUE(b.fill_mask(mask, c));
    ASSERT_EQ(cv::countNonZero(drawn.reshape(1) != replayed.reshape(1)), 0) << "trial " << trial;
    if (trial == 0) {
      EXPECT_GT(cv::countNonZero(drawn.reshape(1) != background.reshape(1)), 0);
    }
    b.clip_rows(limit - 1);
    EXPECT_FALSE(b.fill_mask(mask, c));
    cv::Mat other(24, 33, CV_8UC3, cv::Scalar(1, 2, 3));
    EXPECT_FALSE(Raster(other).fill_mask(mask, c));
    ASSERT_EQ(cv::countNonZero(other.reshape(1) != cv::Mat(24, 33, CV_8UC3, cv::Scalar(1, 2, 3)).reshape(1)), 0);
  }
}
