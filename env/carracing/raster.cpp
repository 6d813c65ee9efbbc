#include "env/carracing/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#if defined(__AVX512BW__) && defined(__AVX512VL__) && defined(__BMI2__)
#include <immintrin.h>
#define KERB_MASKED_SPANS 1
#endif

namespace kerb::env {
namespace {

struct Edge {
  // Soft edges: d(x, y) = a x + b y + c >= 0 inside, |(a, b)| = 1. Hard edges keep (a, b) unnormalised
  // (only their signs are read) and no c.
  double a, b, c;
  int row0, row1;    // rows where the edge bounds the span (its vertical extent, widened)
  PixelCoverage cover;
  bool hard, flat;   // flat: |a| ~ 0, the edge bounds rows, not spans
  // Soft, not flat: on the row through yc, pixels xi > any0 + slope yc have some coverage and those
  // with xi >= full0 + slope yc full coverage (a > 0; reversed for a < 0).
  double any0, full0, slope;
  // Hard edges: canonical endpoints (p below q, ties by x) so both polygons sharing the edge get the
  // same crossing arithmetic.
  Pt p, q;
  double dxdy;  // (q.x - p.x) / (q.y - p.y), when not horizontal
};

// On one row, the pixels [first, last] where a soft edge covers partially (elsewhere in the span it
// covers fully), so a pixel's coverage multiplies only the edges that actually cut it.
struct Partial {
  int first, last;
  const Edge* e;
};

// Coverage in 1/256ths, rounded: within half a level of the exact blend, at integer cost. The three
// channels share one 64-bit word, a 16-bit field each: (c w + px (256 - w) + 128) >> 8 never exceeds
// 255 in a field, and equals px + ((c - px) w + 128) >> 8 (px 256 divides by 256 exactly), so at
// w = 256 the result is c exactly.
struct Blender {
  explicit Blender(Rgb8 c) : c3(std::uint64_t{c.r} | std::uint64_t{c.g} << 16 | std::uint64_t{c.b} << 32) {}
  static std::uint64_t weight(double cov) { return static_cast<std::uint64_t>(cov * 256 + 0.5); }
  void operator()(std::uint8_t* px, double cov) const { apply(px, weight(cov)); }
  void apply(std::uint8_t* px, std::uint64_t w) const {
    const std::uint64_t p3 = std::uint64_t{px[0]} | std::uint64_t{px[1]} << 16 | std::uint64_t{px[2]} << 32;
    const std::uint64_t t = (c3 * w + p3 * (256 - w) + 0x0000008000800080ull) >> 8;
    px[0] = static_cast<std::uint8_t>(t), px[1] = static_cast<std::uint8_t>(t >> 16), px[2] = static_cast<std::uint8_t>(t >> 32);
  }
  std::uint64_t c3;
};

}  // namespace

Raster::Raster(cv::Mat& image) : img_(image), w_(image.cols), h_(image.rows), y_end_(image.rows) {}

void Raster::clip_rows(int y_end) { y_end_ = std::clamp(y_end, 0, h_); }

void Raster::clear(Rgb8 c) { fill_rows(0, y_end_, c); }

void Raster::fill_rows(int y0, int y1, Rgb8 c) {
  y0 = std::max(y0, 0), y1 = std::min(y1, y_end_);
  if (y0 >= y1) return;
  const SolidRun run(c);
  for (int y = y0; y < y1; ++y) solid_span(img_.ptr<std::uint8_t>(y), 0, w_ - 1, run);  // no memcpy call per row
}

Raster::SolidRun::SolidRun(Rgb8 c) {
  for (int i = 0; i < 32; ++i) bytes[3 * i] = c.r, bytes[3 * i + 1] = c.g, bytes[3 * i + 2] = c.b;
}

// Source offsets equal destination offsets, which keeps the RGB phase (run.bytes[i] is the colour's
// byte i % 3). Without AVX-512 every copy has a constant size, so each compiles to a few vector
// moves instead of a call, and the tail is written as two overlapping copies.
void Raster::solid_span(std::uint8_t* row, int x0, int x1, const SolidRun& run) {
  if (x1 < x0) return;
  std::uint8_t* d = row + 3 * x0;
  std::size_t n = 3 * static_cast<std::size_t>(x1 - x0 + 1);
  for (; n > sizeof run.bytes; n -= sizeof run.bytes, d += sizeof run.bytes) std::memcpy(d, run.bytes, sizeof run.bytes);
#ifdef KERB_MASKED_SPANS
  // The last 1..96 bytes as two masked stores, with no branch on the length: its outcome changes
  // from span to span and mispredicted (frames 2.5% faster, same pixels). A zero mask stores nothing.
  const std::size_t head = std::min<std::size_t>(n, 64);
  _mm512_mask_storeu_epi8(d, _bzhi_u64(~0ull, static_cast<unsigned>(head)), _mm512_loadu_si512(run.bytes));
  _mm256_mask_storeu_epi8(d + 64, _bzhi_u32(~0u, static_cast<unsigned>(n - head)),
                          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(run.bytes + 64)));
#else
  const std::uint8_t* s = run.bytes;
  auto two = [&](auto size) {  // size <= n <= 2 * size
    std::memcpy(d, s, size);
    std::memcpy(d + n - size, s + n - size, size);
  };
  if (n >= 64) {
    std::memcpy(d, s, 32);
    two(std::integral_constant<std::size_t, 32>{});  // [0, 32) and [n - 32, n) around [32, 64)
    std::memcpy(d + 32, s + 32, 32);
  } else if (n >= 32) {
    two(std::integral_constant<std::size_t, 32>{});
  } else if (n >= 16) {
    two(std::integral_constant<std::size_t, 16>{});
  } else if (n >= 8) {
    two(std::integral_constant<std::size_t, 8>{});
  } else if (n >= 4) {
    two(std::integral_constant<std::size_t, 4>{});
  } else {
    d[0] = s[0], d[1] = s[1], d[2] = s[2];  // one pixel
  }
#endif
}

void Raster::blit(const cv::Mat& src, int x, int y) {
  const cv::Rect dst_rect = cv::Rect(x, y, src.cols, src.rows) & cv::Rect(0, 0, w_, h_);
  if (dst_rect.empty() || src.type() != CV_8UC3) return;
  const std::size_t bytes = 3 * static_cast<std::size_t>(dst_rect.width);
  for (int r = 0; r < dst_rect.height; ++r)
    std::memcpy(img_.ptr<std::uint8_t>(dst_rect.y + r, dst_rect.x),
                src.ptr<std::uint8_t>(dst_rect.y - y + r, dst_rect.x - x), bytes);
}

void Raster::fill_rect(double x0, double y0, double x1, double y1, Rgb8 color) {
  x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0);
  x1 = std::min(x1, static_cast<double>(w_)), y1 = std::min(y1, static_cast<double>(y_end_));
  if (!(x0 < x1 && y0 < y1)) return;  // empty, outside, or NaN
  const int ix0 = static_cast<int>(std::floor(x0)), ix1 = static_cast<int>(std::ceil(x1)) - 1;
  const int iy0 = static_cast<int>(std::floor(y0)), iy1 = static_cast<int>(std::ceil(y1)) - 1;
  auto overlap = [](double lo, double hi, int i) { return std::min(hi, i + 1.0) - std::max(lo, double(i)); };
  const double first_col = overlap(x0, x1, ix0), last_col = overlap(x0, x1, ix1);
  const SolidRun run(color);
  const Blender blend(color);
  for (int yi = iy0; yi <= iy1; ++yi) {
    std::uint8_t* row = img_.ptr<std::uint8_t>(yi);
    const double rows = overlap(y0, y1, yi);
    blend(row + 3 * ix0, first_col * rows);
    if (ix1 == ix0) continue;
    if (rows >= 1) {
      solid_span(row, ix0 + 1, ix1 - 1, run);
    } else {
      const std::uint64_t w = Blender::weight(rows);  // the inner columns are covered in x fully
      for (int xi = ix0 + 1; xi < ix1; ++xi) blend.apply(row + 3 * xi, w);
    }
    blend(row + 3 * ix1, last_col * rows);
  }
}

void Raster::fill_convex(const Pt* v, int n, Rgb8 color, unsigned hard_edges) { convex(v, n, color, hard_edges, nullptr); }

void Raster::record_convex(const Pt* v, int n, CoverageMask& mask, unsigned hard_edges) {
  mask.pixels.clear();
  mask.spans.clear();
  mask.width = w_, mask.height = h_, mask.y_end = y_end_;
  convex(v, n, {}, hard_edges, &mask);
}

bool Raster::fill_mask(const CoverageMask& mask, Rgb8 color) {
  if (mask.width != w_ || mask.height != h_ || mask.y_end != y_end_) return false;
  const SolidRun run(color);
  const Blender blend(color);
  for (const CoverageMask::Span& s : mask.spans) solid_span(img_.ptr<std::uint8_t>(s.y), s.x0, s.x1, run);
  for (const CoverageMask::Pixel& p : mask.pixels) blend.apply(img_.ptr<std::uint8_t>(p.y) + 3 * p.x, p.w);
  return true;
}

void Raster::convex(const Pt* v, int n, Rgb8 color, unsigned hard_edges, CoverageMask* rec) {
  if (n < 3 || n > 8) return;
  double area2 = 0, xmin = v[0].x, xmax = v[0].x, ymin = v[0].y, ymax = v[0].y;
  for (int i = 0; i < n; ++i) {
    const Pt& p = v[i];
    const Pt& q = v[i + 1 < n ? i + 1 : 0];  // no integer division per vertex
    area2 += p.x * q.y - q.x * p.y;
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  if (area2 == 0 || !std::isfinite(area2)) return;
  if (xmax < -1 || ymax < -1 || xmin > w_ + 1 || ymin > y_end_ + 1) return;
  const double orient = area2 > 0 ? 1.0 : -1.0;

  Edge edges[8];
  int ne = 0;
  for (int i = 0; i < n; ++i) {
    const Pt& p = v[i];
    const Pt& q = v[i + 1 < n ? i + 1 : 0];  // no integer division per vertex
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double len2 = dx * dx + dy * dy;
    if (len2 < 1e-24) continue;
    Edge& e = edges[ne++];
    e.hard = (hard_edges >> i) & 1u;
    // On a row of a convex polygon only the edges crossing it bound the span; edges more than a
    // pixel away vertically are implied by them, up to slivers near vertices: the former margins of
    // -3/+2 rows drew 6 pixels of 3,000 frames one level differently; taking only the rows an edge
    // spans would change 0.07% of pixels, by up to 9 levels.
    // Clamped to the image's rows, so the int conversion cannot overflow.
    e.row0 = static_cast<int>(std::floor(std::clamp(std::min(p.y, q.y), -8.0, h_ + 8.0))) - 1;
    e.row1 = static_cast<int>(std::ceil(std::clamp(std::max(p.y, q.y), -8.0, h_ + 8.0)));
    if (e.hard) {
      // Only the inward normal's signs are used: no square root, no coverage.
      e.a = -dy * orient;
      e.b = dx * orient;
      const bool p_first = p.y < q.y || (p.y == q.y && p.x < q.x);
      e.p = p_first ? p : q;
      e.q = p_first ? q : p;
      e.dxdy = e.p.y == e.q.y ? 0.0 : (e.q.x - e.p.x) / (e.q.y - e.p.y);
      continue;
    }
    const double inv_len = orient / std::sqrt(len2);
    e.a = -dy * inv_len;
    e.b = dx * inv_len;
    e.c = -(e.a * p.x + e.b * p.y);
    e.flat = std::abs(e.a) < 1e-9;
    e.cover = PixelCoverage(std::min(std::abs(e.a), std::abs(e.b)), std::max(std::abs(e.a), std::abs(e.b)));
    if (!e.flat) {
      // Any coverage: a xc + b yc + c > -w; full coverage: >= w; xc = xi + 0.5.
      const double inv_a = 1.0 / e.a, w = e.cover.w;
      e.any0 = (-w - e.c) * inv_a - 0.5;
      e.full0 = (w - e.c) * inv_a - 0.5;
      e.slope = -e.b * inv_a;
    }
  }

  const int y0 = std::max(0, static_cast<int>(std::floor(ymin)));
  const int y1 = std::min(y_end_ - 1, static_cast<int>(std::ceil(ymax)) - 1);
  const int bx0 = std::max(0, static_cast<int>(std::floor(xmin)));
  const int bx1 = std::min(w_ - 1, static_cast<int>(std::ceil(xmax)) - 1);
  const int kBig = std::numeric_limits<int>::max() / 2;
  const SolidRun run(color);
  const Blender blend(color);
  auto clampi = [&](double f) { return static_cast<int>(std::clamp(f, double(-kBig), double(kBig))); };
  // The row loop, compiled once for any edge list (kN = 0) and once for each quad the renderer draws
  // in bulk (kN = 4 with hard-edge mask kHard: grass, road tiles, kerbs), where the per-edge kind
  // tests unroll away.
  auto rows = [&]<int kN, unsigned kHard, bool kRecord = false>() {
    for (int yi = y0; yi <= y1; ++yi) {
      const double yc = yi + 0.5;
      double row_factor = 1.0;
      int lo_any = bx0, hi_any = bx1;   // pixels with any coverage
      int lo_full = -kBig, hi_full = kBig;  // pixels covered fully by every non-horizontal edge
      bool empty = false;
      Partial parts[8];
      int np = 0;
#pragma GCC unroll 8
      for (int k = 0; k < (kN > 0 ? kN : ne); ++k) {
        if (kN == 0 && empty) break;
        const Edge& e = edges[k];
        if (yi < e.row0 || yi > e.row1) continue;
        if (kN > 0 ? ((kHard >> k) & 1u) != 0 : e.hard) {
          if (e.p.y == e.q.y) {  // horizontal: the whole row is on one side
            const bool above = yc > e.p.y;
            if ((e.b > 0) != above) empty = true;
            continue;
          }
          const double xs = e.p.x + (yc - e.p.y) * e.dxdy;
          const double kf = std::floor(xs - 0.5);
          if (e.a > 0) {  // inside: xc > xs
            const int lim = clampi(kf) + 1;
            lo_any = std::max(lo_any, lim);
            lo_full = std::max(lo_full, lim);
          } else {  // inside: xc <= xs
            const int lim = clampi(kf);
            hi_any = std::min(hi_any, lim);
            hi_full = std::min(hi_full, lim);
          }
          continue;
        }
        if (e.flat) {
          const double cov = e.cover(e.b * yc + e.c);
          if (cov <= 0) empty = true;
          row_factor *= cov;
          continue;
        }
        const double x_any = e.any0 + e.slope * yc, x_full = e.full0 + e.slope * yc;
        if (e.a > 0) {
          // Pixel floor(x_any) has d <= -w exactly: no coverage, so the partial run starts after it.
          const int first = clampi(std::floor(x_any)) + 1, full = clampi(std::ceil(x_full));
          lo_any = std::max(lo_any, first);
          lo_full = std::max(lo_full, full);
          parts[np++] = {first, full - 1, &e};
        } else {
          const int last = clampi(std::ceil(x_any)) - 1, full = clampi(std::floor(x_full));
          hi_any = std::min(hi_any, last);
          hi_full = std::min(hi_full, full);
          parts[np++] = {full + 1, last, &e};
        }
      }
      if (empty || lo_any > hi_any || row_factor <= 0) continue;
      std::uint8_t* row = img_.ptr<std::uint8_t>(yi);
      auto edge_pixel = [&](int xi) {
        const double xc = xi + 0.5;
        double cov = row_factor;
        for (int k = 0; k < np; ++k) {
          const Partial& pp = parts[k];
          if (xi < pp.first || xi > pp.last) continue;
          const Edge& e = *pp.e;
          cov *= e.cover(e.a * xc + e.b * yc + e.c);
        }
        if (!(cov > 0)) return;
        if constexpr (kRecord) {
          rec->pixels.push_back({static_cast<std::uint16_t>(xi), static_cast<std::uint16_t>(yi),
                                 static_cast<std::uint16_t>(Blender::weight(cov))});
        } else {
          blend(row + 3 * xi, cov);
        }
      };
      const int fa = std::max(lo_full, lo_any), fb = std::min(hi_full, hi_any);
      if (row_factor < 1.0 || fa > fb) {
        for (int xi = lo_any; xi <= hi_any; ++xi) edge_pixel(xi);
        continue;
      }
      for (int xi = lo_any; xi < fa; ++xi) edge_pixel(xi);
      if constexpr (kRecord) {
        rec->spans.push_back({yi, fa, fb});
      } else {
        solid_span(row, fa, fb, run);
      }
      for (int xi = fb + 1; xi <= hi_any; ++xi) edge_pixel(xi);
    }
  };
  if (rec) {  // once per recorded shape: the generic loop serves
    rows.template operator()<0, 0u, true>();
    return;
  }
  switch (ne == 4 && n == 4 ? hard_edges & 0xFu : 0x10u) {  // edge k is v[k] -> v[k+1] only if none was dropped
    case 0b0000u: rows.template operator()<4, 0b0000u>(); break;
    case 0b0101u: rows.template operator()<4, 0b0101u>(); break;
    case 0b1101u: rows.template operator()<4, 0b1101u>(); break;
    default: rows.template operator()<0, 0u>(); break;
  }
}

}  // namespace kerb::env
