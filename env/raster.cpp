#include "env/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace kerb::env {
namespace {

struct Edge {
  // d(x, y) = a x + b y + c >= 0 inside, |(a, b)| = 1.
  double a, b, c;
  double inv_a;      // 1 / a, for the per-row span ends
  double ylo, yhi;   // the edge's vertical extent
  double lo, hi, w;  // coverage shape and half-extent of the pixel's projection on the normal
  bool hard;
  // Hard edges: canonical endpoints (p below q, ties by x) so both polygons sharing the edge get the
  // same crossing arithmetic.
  Pt p, q;
};

inline void blend(std::uint8_t* px, Rgb8 c, double cov) {
  px[0] = static_cast<std::uint8_t>(px[0] + (c.r - px[0]) * cov + 0.5);
  px[1] = static_cast<std::uint8_t>(px[1] + (c.g - px[1]) * cov + 0.5);
  px[2] = static_cast<std::uint8_t>(px[2] + (c.b - px[2]) * cov + 0.5);
}

}  // namespace

Raster::Raster(cv::Mat& image) : img_(image), w_(image.cols), h_(image.rows) {}

void Raster::clear(Rgb8 c) {
  for (int y = 0; y < h_; ++y) solid_span(img_.ptr<std::uint8_t>(y), 0, w_ - 1, c);
}

void Raster::solid_span(std::uint8_t* row, int x0, int x1, Rgb8 c) {
  if (x1 < x0) return;
  if (!pattern_valid_ || pattern_color_.r != c.r || pattern_color_.g != c.g || pattern_color_.b != c.b) {
    pattern_.resize(3 * static_cast<std::size_t>(w_));
    for (int i = 0; i < w_; ++i) pattern_[3 * i] = c.r, pattern_[3 * i + 1] = c.g, pattern_[3 * i + 2] = c.b;
    pattern_color_ = c;
    pattern_valid_ = true;
  }
  std::memcpy(row + 3 * x0, pattern_.data(), 3 * static_cast<std::size_t>(x1 - x0 + 1));
}

void Raster::blit(const cv::Mat& src, int x, int y) {
  const cv::Rect dst_rect = cv::Rect(x, y, src.cols, src.rows) & cv::Rect(0, 0, w_, h_);
  if (dst_rect.empty()) return;
  src(cv::Rect(dst_rect.x - x, dst_rect.y - y, dst_rect.width, dst_rect.height)).copyTo(img_(dst_rect));
}

void Raster::fill_convex(const Pt* v, int n, Rgb8 color, unsigned hard_edges) {
  if (n < 3 || n > 8) return;
  double area2 = 0, xmin = v[0].x, xmax = v[0].x, ymin = v[0].y, ymax = v[0].y;
  for (int i = 0; i < n; ++i) {
    const Pt& p = v[i];
    const Pt& q = v[(i + 1) % n];
    area2 += p.x * q.y - q.x * p.y;
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  if (area2 == 0 || !std::isfinite(area2)) return;
  if (xmax < -1 || ymax < -1 || xmin > w_ + 1 || ymin > h_ + 1) return;
  const double orient = area2 > 0 ? 1.0 : -1.0;

  Edge edges[8];
  int ne = 0;
  for (int i = 0; i < n; ++i) {
    const Pt& p = v[i];
    const Pt& q = v[(i + 1) % n];
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double len = std::sqrt(dx * dx + dy * dy);
    if (len < 1e-12) continue;
    Edge& e = edges[ne++];
    e.a = -dy / len * orient;
    e.b = dx / len * orient;
    e.c = -(e.a * p.x + e.b * p.y);
    e.inv_a = std::abs(e.a) < 1e-9 ? 0.0 : 1.0 / e.a;
    e.hard = (hard_edges >> i) & 1u;
    e.lo = std::min(std::abs(e.a), std::abs(e.b));
    e.hi = std::max(std::abs(e.a), std::abs(e.b));
    e.w = e.hard ? 0.0 : 0.5 * (e.lo + e.hi);
    e.ylo = std::min(p.y, q.y);
    e.yhi = std::max(p.y, q.y);
    const bool p_first = p.y < q.y || (p.y == q.y && p.x < q.x);
    e.p = p_first ? p : q;
    e.q = p_first ? q : p;
  }

  const int y0 = std::max(0, static_cast<int>(std::floor(ymin)));
  const int y1 = std::min(h_ - 1, static_cast<int>(std::ceil(ymax)) - 1);
  const int bx0 = std::max(0, static_cast<int>(std::floor(xmin)));
  const int bx1 = std::min(w_ - 1, static_cast<int>(std::ceil(xmax)) - 1);
  const int kBig = std::numeric_limits<int>::max() / 2;
  for (int yi = y0; yi <= y1; ++yi) {
    const double yc = yi + 0.5;
    double row_factor = 1.0;
    int lo_any = bx0, hi_any = bx1;   // pixels with any coverage
    int lo_full = -kBig, hi_full = kBig;  // pixels covered fully by every non-horizontal edge
    bool empty = false;
    // On a row of a convex polygon only the edges crossing it bound the span; edges more than a
    // couple of pixels away vertically are implied by them (up to slivers thinner than a pixel).
    int active[8];
    int na = 0;
    for (int k = 0; k < ne; ++k)
      if (edges[k].ylo <= yi + 3 && edges[k].yhi >= yi - 2) active[na++] = k;
    for (int ka = 0; ka < na && !empty; ++ka) {
      const Edge& e = edges[active[ka]];
      if (e.hard) {
        if (e.p.y == e.q.y) {  // horizontal: the whole row is on one side
          const bool above = yc > e.p.y;
          if ((e.b > 0) != above) empty = true;
          continue;
        }
        const double xs = e.p.x + (yc - e.p.y) * (e.q.x - e.p.x) / (e.q.y - e.p.y);
        const double kf = std::floor(xs - 0.5);
        if (e.a > 0) {  // inside: xc > xs
          const int lim = kf < -kBig ? -kBig : (kf > kBig ? kBig : static_cast<int>(kf) + 1);
          lo_any = std::max(lo_any, lim);
          lo_full = std::max(lo_full, lim);
        } else {  // inside: xc <= xs
          const int lim = kf < -kBig ? -kBig : (kf > kBig ? kBig : static_cast<int>(kf));
          hi_any = std::min(hi_any, lim);
          hi_full = std::min(hi_full, lim);
        }
        continue;
      }
      const double base = e.b * yc + e.c;
      if (std::abs(e.a) < 1e-9) {
        const double cov = halfplane_coverage(base, e.lo, e.hi);
        if (cov <= 0) empty = true;
        row_factor *= cov;
        continue;
      }
      // Any coverage: a xc + base > -w. Full coverage: a xc + base >= w.
      const double x_any = (-e.w - base) * e.inv_a - 0.5;
      const double x_full = (e.w - base) * e.inv_a - 0.5;
      auto clampi = [&](double f) { return f < -kBig ? -kBig : (f > kBig ? kBig : static_cast<int>(f)); };
      if (e.a > 0) {
        lo_any = std::max(lo_any, clampi(std::floor(x_any)));
        lo_full = std::max(lo_full, clampi(std::ceil(x_full)));
      } else {
        hi_any = std::min(hi_any, clampi(std::ceil(x_any)));
        hi_full = std::min(hi_full, clampi(std::floor(x_full)));
      }
    }
    if (empty || lo_any > hi_any || row_factor <= 0) continue;
    std::uint8_t* row = img_.ptr<std::uint8_t>(yi);
    auto edge_pixel = [&](int xi) {
      const double xc = xi + 0.5;
      double cov = row_factor;
      for (int ka = 0; ka < na && cov > 0; ++ka) {
        const Edge& e = edges[active[ka]];
        if (e.hard || std::abs(e.a) < 1e-9) continue;
        cov *= halfplane_coverage(e.a * xc + e.b * yc + e.c, e.lo, e.hi);
      }
      if (cov <= 0) return;
      std::uint8_t* px = row + 3 * xi;
      if (cov >= 1) {
        px[0] = color.r, px[1] = color.g, px[2] = color.b;
      } else {
        blend(px, color, cov);
      }
    };
    if (row_factor < 1.0 || lo_full > hi_full) {
      for (int xi = lo_any; xi <= hi_any; ++xi) edge_pixel(xi);
      continue;
    }
    const int fa = std::max(lo_full, lo_any), fb = std::min(hi_full, hi_any);
    if (fa > fb) {
      for (int xi = lo_any; xi <= hi_any; ++xi) edge_pixel(xi);
      continue;
    }
    for (int xi = lo_any; xi < fa; ++xi) edge_pixel(xi);
    solid_span(row, fa, fb, color);
    for (int xi = std::max(fb + 1, lo_any); xi <= hi_any; ++xi) edge_pixel(xi);
  }
}

}  // namespace kerb::env
