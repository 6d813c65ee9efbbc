#pragma once
// A small anti-aliased rasteriser for convex polygons into an 8-bit RGB image, written for
// CarRacing's frames: it draws at the target size (96x96 or 600x400) with per-pixel area coverage,
// which is what Gymnasium's draw-at-1000x800-then-area-average produces, at a fraction of the cost.
//
// Each edge is either anti-aliased (coverage from the exact half-plane/pixel-square overlap) or
// hard (pixel-centre test with a tie rule that depends only on the edge's two vertices). Hard edges
// are for seams between adjacent polygons: two quads sharing a hard edge partition the pixels
// exactly, so no background bleeds through the seam and nothing is covered twice.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace kerb::env {

struct Pt {
  double x = 0, y = 0;
};

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Raster {
 public:
  explicit Raster(cv::Mat& image);  // CV_8UC3, channels in RGB order

  void clear(Rgb8 c);
  // v: n <= 8 vertices of a convex polygon in pixel coordinates (pixel (i, j) covers [i,i+1)x[j,j+1)),
  // either winding. Bit k of hard_edges makes edge v[k] -> v[k+1] hard.
  void fill_convex(const Pt* v, int n, Rgb8 color, unsigned hard_edges = 0);
  // Copies src (same type) into the rectangle at (x, y), clipped to the image.
  void blit(const cv::Mat& src, int x, int y);

  int width() const { return w_; }
  int height() const { return h_; }

 private:
  void solid_span(std::uint8_t* row, int x0, int x1, Rgb8 c);  // pixels [x0, x1]

  cv::Mat& img_;
  int w_, h_;
  // One row of the last solid colour, so spans are memcpy'd rather than stored byte by byte.
  std::vector<std::uint8_t> pattern_;
  Rgb8 pattern_color_{};
  bool pattern_valid_ = false;
};

// Fraction of a unit pixel square on the inside of a line at signed distance d from its centre,
// the line's unit normal having components of magnitude lo <= hi.
inline double halfplane_coverage(double d, double lo, double hi) {
  const double w = 0.5 * (lo + hi);
  const double t = d + w;
  if (t <= 0) return 0;
  if (t >= 2 * w) return 1;
  if (lo < 1e-6) return d + 0.5 < 0 ? 0 : (d + 0.5 > 1 ? 1 : d + 0.5);
  if (t < lo) return t * t / (2 * lo * hi);
  if (t < hi) return (t - 0.5 * lo) / hi;
  const double u = 2 * w - t;
  return 1 - u * u / (2 * lo * hi);
}

}  // namespace kerb::env
