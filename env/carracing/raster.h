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

// What one fill_convex call writes: each anti-aliased pixel with its coverage weight (0..256] and
// the fully covered spans. A polygon that lands on the same pixels frame after frame (the car's
// hull, which the camera follows) is recorded once and replayed over any background at the cost of
// its blends alone, with the same result as drawing it. Valid for the image size and row limit it
// was recorded at (images up to 65535 pixels a side).
struct CoverageMask {
  struct Pixel {
    std::uint16_t x, y, w;
  };
  struct Span {
    int y, x0, x1;  // pixels [x0, x1] of row y
  };
  std::vector<Pixel> pixels;
  std::vector<Span> spans;
  int width = -1, height = -1, y_end = -1;
};

class Raster {
 public:
  explicit Raster(cv::Mat& image);  // CV_8UC3, channels in RGB order

  // Drawing (clear and fill_convex) touches only rows [0, y_end) until the limit is changed: the
  // world under the opaque indicator bar need not be drawn.
  void clip_rows(int y_end);
  void clear(Rgb8 c);
  // Rows [y0, y1) in full, within the row limit.
  void fill_rows(int y0, int y1, Rgb8 c);
  // v: n <= 8 vertices of a convex polygon in pixel coordinates (pixel (i, j) covers [i,i+1)x[j,j+1)),
  // either winding. Bit k of hard_edges makes edge v[k] -> v[k+1] hard.
  void fill_convex(const Pt* v, int n, Rgb8 color, unsigned hard_edges = 0);
  // The axis-aligned rectangle [x0, x1) x [y0, y1) in pixel coordinates, each pixel weighted by its
  // exact overlap with it (so a bar thinner than a pixel keeps its area), within the row limit.
  // For the indicator bar: a quarter of fill_convex's cost, which sets up four general edges.
  void fill_rect(double x0, double y0, double x1, double y1, Rgb8 color);
  // mask := what fill_convex(v, n, any colour, hard_edges) would write on this image now.
  void record_convex(const Pt* v, int n, CoverageMask& mask, unsigned hard_edges = 0);
  // Draws a recorded polygon in colour c. A mask recorded on another image size or row limit draws
  // nothing and returns false.
  bool fill_mask(const CoverageMask& mask, Rgb8 color);
  // Copies src (same type) into the rectangle at (x, y), clipped to the image (not to the row limit).
  void blit(const cv::Mat& src, int x, int y);

  int width() const { return w_; }
  int height() const { return h_; }
  int row_limit() const { return y_end_; }

 private:
  // 32 pixels of one colour (96 bytes: whole pixels and whole vector registers), copied span by span.
  struct SolidRun {
    explicit SolidRun(Rgb8 c);
    alignas(32) std::uint8_t bytes[96];
  };
  void solid_span(std::uint8_t* row, int x0, int x1, const SolidRun& run);  // pixels [x0, x1]
  // fill_convex, or with rec set, record_convex.
  void convex(const Pt* v, int n, Rgb8 color, unsigned hard_edges, CoverageMask* rec);

  cv::Mat& img_;
  int w_, h_;
  int y_end_;
};

// Fraction of a unit pixel square on the inside of a line at signed distance d from its centre, for
// a line whose unit normal has components of magnitude lo <= hi. The reciprocals are taken once per
// edge: this runs for every anti-aliased pixel.
struct PixelCoverage {
  PixelCoverage() = default;
  PixelCoverage(double lo, double hi)
      : lo(lo), hi(hi), w(0.5 * (lo + hi)), axis(lo < 1e-6), inv_hi(1 / hi), inv_2lohi(axis ? 0.0 : 1 / (2 * lo * hi)) {}
  double operator()(double d) const {
    const double t = d + w;
    if (t <= 0) return 0;
    if (t >= 2 * w) return 1;
    if (axis) return d + 0.5 < 0 ? 0 : (d + 0.5 > 1 ? 1 : d + 0.5);
    if (t < lo) return t * t * inv_2lohi;
    if (t < hi) return (t - 0.5 * lo) * inv_hi;
    const double u = 2 * w - t;
    return 1 - u * u * inv_2lohi;
  }
  double lo = 0, hi = 1, w = 0.5;  // w: half the pixel's extent along the normal
  bool axis = true;
  double inv_hi = 1, inv_2lohi = 0;
};

inline double halfplane_coverage(double d, double lo, double hi) { return PixelCoverage(lo, hi)(d); }

}  // namespace kerb::env
