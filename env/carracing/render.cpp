#include "env/carracing/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace kerb::env {
namespace {

constexpr Rgb kKerbWhiteF{255, 255, 255}, kKerbRedF{255, 0, 0};
constexpr Rgb8 kHullColor{204, 0, 0}, kWheelColor{0, 0, 0}, kWheelStripe{77, 77, 77};
constexpr Rgb8 kMudColor{102, 102, 0};

Rgb8 to8(const Rgb& c) {  // Gymnasium truncates with int()
  return {static_cast<std::uint8_t>(c.r), static_cast<std::uint8_t>(c.g), static_cast<std::uint8_t>(c.b)};
}

// World -> output pixels: the 1000x800 pygame surface transform, then the vertical flip, then the
// scale to the output size (area sampling maps output pixel i to surface [i/sx, (i+1)/sx)).
struct Camera {
  double zoom, cos_a, sin_a, cx, cy, sx, sy;
  Pt map(double wx, double wy) const {
    const double dx = wx - cx, dy = wy - cy;
    return view(dx * cos_a - dy * sin_a, dx * sin_a + dy * cos_a);
  }
  // A point given in the camera's own frame: centred on (cx, cy) and turned by the camera's angle.
  Pt view(double rx, double ry) const {
    const double px = kWindowW / 2.0 + zoom * rx;
    const double py = kWindowH / 4.0 + zoom * ry;
    return {px * sx, (kWindowH - py) * sy};
  }
  Vec2d unmap(double ox, double oy) const {
    const double rx = (ox / sx - kWindowW / 2.0) / zoom, ry = (kWindowH - oy / sy - kWindowH / 4.0) / zoom;
    return {cx + rx * cos_a + ry * sin_a, cy - rx * sin_a + ry * cos_a};
  }
};

// An axis-aligned rectangle given in 1000x800 surface coordinates after the flip (the HUD's frame).
// pygame truncates the vertices to integers and fills spans end to end inclusive, so the rectangle
// covers surface pixels [floor(x0), floor(x1)] x [floor(y0), floor(y1)]: a bar of height 0.01 is a
// pixel high there, 0.12 of a pixel after the area-averaging to 96x96.
void hud_rect(Raster& r, double sx, double sy, double x0, double y0, double x1, double y1, Rgb8 c) {
  r.fill_rect(std::floor(x0) * sx, std::floor(y0) * sy, (std::floor(x1) + 1) * sx, (std::floor(y1) + 1) * sy, c);
}

}  // namespace

RoadMesh build_road_mesh(const Track& track, const std::vector<Tile>& tiles) {
  RoadMesh mesh;
  std::vector<RoadPoly>& out = mesh.polys;
  out.reserve(track.size() * 2);
  auto add = [&](const Quad& q, const Rgb* color, bool kerb) {
    Vec2d c{0, 0};
    for (const Vec2d& v : q) c.x += v.x / 4, c.y += v.y / 4;
    double r = 0;
    for (const Vec2d& v : q) r = std::max(r, std::hypot(v.x - c.x, v.y - c.y));
    out.push_back({q, color, kerb, c, r});
  };
  for (std::size_t i = 0; i < track.size(); ++i) {
    add(tile_quad(track, i), &tiles[i].color, false);
    if (track.border[i]) add(kerb_quad(track, i), i % 2 == 0 ? &kKerbWhiteF : &kKerbRedF, true);
  }
  // Runs of 16: a visible run costs 16 polygon tests, and ~30 runs span a track.
  constexpr std::size_t kRun = 16;
  for (std::size_t b = 0; b < out.size(); b += kRun) {
    RoadMesh::Run run{b, std::min(out.size(), b + kRun), {0, 0}, 0};
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t i = run.begin; i < run.end; ++i) {
      x0 = std::min(x0, out[i].centre.x), x1 = std::max(x1, out[i].centre.x);
      y0 = std::min(y0, out[i].centre.y), y1 = std::max(y1, out[i].centre.y);
    }
    run.centre = {(x0 + x1) / 2, (y0 + y1) / 2};
    for (std::size_t i = run.begin; i < run.end; ++i)
      run.radius = std::max(run.radius, std::hypot(out[i].centre.x - run.centre.x, out[i].centre.y - run.centre.y) +
                                            out[i].radius);
    mesh.runs.push_back(run);
  }
  return mesh;
}

// The score is pygame's FreeSans Bold 42 px, centred at (60, 750) on the 1000x800 surface. FreeSans
// digits all have the same advance, so the string is laid out monospaced and each (character,
// position, length) is drawn once at surface resolution, area-averaged to the output and cached;
// a frame's score is the per-pixel max of its glyphs. A Hershey font stands in for FreeSans.
const cv::Mat& Renderer::glyph(char c, int pos, int len, int w, int h) {
  for (const Glyph& g : glyphs_)
    if (g.c == c && g.pos == pos && g.len == len && g.w == w && g.h == h) return g.patch;
  constexpr double kAdvance = 23.4, kCentreX = 60, kCentreY = 50;
  const int font = cv::FONT_HERSHEY_SIMPLEX, thickness = 4;
  const double scale = 1.0;
  hi_res_.create(100, 125, CV_8UC3);
  hi_res_.setTo(cv::Scalar(0, 0, 0));
  const std::string one(1, c);
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(one, font, scale, thickness, &baseline);
  const double cell_x = kCentreX - kAdvance * len / 2 + kAdvance * pos;
  const cv::Point org(static_cast<int>(std::lround(cell_x + (kAdvance - sz.width) / 2)),
                      static_cast<int>(std::lround(kCentreY + sz.height / 2.0)));
  cv::putText(hi_res_, one, org, font, scale, cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
  Glyph g{c, pos, len, w, h, {}};
  cv::resize(hi_res_, g.patch, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  glyphs_.push_back(std::move(g));
  return glyphs_.back().patch;
}

void Renderer::draw_score(const std::string& text, cv::Mat& out) {
  const double sx = static_cast<double>(out.cols) / kWindowW, sy = static_cast<double>(out.rows) / kWindowH;
  const int w = static_cast<int>(std::lround(125 * sx)), h = static_cast<int>(std::lround(100 * sy));
  // The shown score changes a few times a second at most: composite its glyphs only then.
  if (text != score_text_ || score_.cols != w || score_.rows != h) {
    // A few hundred bytes: a plain loop, where OpenCV's per-call overhead would cost more than the work.
    score_.create(h, w, CV_8UC3);
    Raster(score_).clear({0, 0, 0});
    const std::size_t row_bytes = 3 * static_cast<std::size_t>(w);
    const int len = static_cast<int>(text.size());
    for (int i = 0; i < len; ++i) {
      const cv::Mat& g = glyph(text[i], i, len, w, h);
      for (int y = 0; y < h; ++y) {
        std::uint8_t* d = score_.ptr<std::uint8_t>(y);
        const std::uint8_t* src = g.ptr<std::uint8_t>(y);
        for (std::size_t k = 0; k < row_bytes; ++k) d[k] = std::max(d[k], src[k]);
      }
    }
    score_text_ = text;
  }
  Raster(out).blit(score_, 0, static_cast<int>(std::lround(700 * sy)));
}

void Renderer::fill_cached(Raster& r, int slot, const Pt* q, int n, Rgb8 color) {
  CachedShape* entry = nullptr;
  for (CachedShape& c : shapes_)  // entries are unique per (slot, size): added only when none matched
    if (c.slot == slot && c.mask.width == r.width() && c.mask.height == r.height()) {
      entry = &c;
      break;
    }
  if (!entry) {
    if (shapes_.size() >= 32) shapes_.clear();  // many image sizes in turn: start over
    entry = &shapes_.emplace_back();
    entry->slot = slot;
  }
  const bool same = entry->n == n && entry->mask.y_end == r.row_limit() &&
                    std::equal(q, q + n, entry->v, [](const Pt& a, const Pt& b) { return a.x == b.x && a.y == b.y; });
  if (!same) {
    r.record_convex(q, n, entry->mask);
    entry->n = n;
    std::copy(q, q + n, entry->v);
  }
  r.fill_mask(entry->mask, color);
}

void Renderer::draw(const Scene& s, cv::Mat& out, bool draw_particles) {
  Raster r(out);
  const double sx = static_cast<double>(out.cols) / kWindowW;
  const double sy = static_cast<double>(out.rows) / kWindowH;
  const double zoom = 0.1 * kScale * std::max(1 - s.t, 0.0) + kZoom * kScale * std::min(s.t, 1.0);
  const double angle = -s.hull.angle;
  const Camera cam{zoom, std::cos(angle), std::sin(angle), s.hull.x, s.hull.y, sx, sy};
  // The indicator bar's black rectangle covers every pixel at or below its top edge fully, and is drawn
  // after the world, so the world is drawn only above it. (A row whose coverage rounds to full gets the
  // bar's colour exactly, so the bound may sit a hair below the exact top.)
  const double W = kWindowW, H = kWindowH, su = W / 40.0, h = H / 40.0;
  const double bar_top = (H - 5 * h) * sy;
  const int world_rows = std::clamp(static_cast<int>(std::ceil(bar_top - 1e-6)), 0, out.rows);
  r.clip_rows(world_rows);

  // The world-space bounding box of what the image shows.
  double vx0 = 1e300, vx1 = -1e300, vy0 = 1e300, vy1 = -1e300;
  for (const Pt corner : {Pt{0, 0}, Pt{double(out.cols), 0}, Pt{0, double(world_rows)}, Pt{double(out.cols), double(world_rows)}}) {
    const Vec2d w = cam.unmap(corner.x, corner.y);
    vx0 = std::min(vx0, w.x), vx1 = std::max(vx1, w.x), vy0 = std::min(vy0, w.y), vy1 = std::max(vy1, w.y);
  }

  // Background square (never culled), then grass patches, then road and kerbs. When the square
  // covers the whole image (almost always), filling it is a plain clear.
  const double inner = kPlayfield - 1;
  const bool bg_covers = vx0 > -inner && vx1 < inner && vy0 > -inner && vy1 < inner;
  if (bg_covers) {
    r.clear(to8(s.bg_color));
  } else {
    r.clear({0, 0, 0});
    const double b = kPlayfield;
    const Pt q[4] = {cam.map(b, b), cam.map(b, -b), cam.map(-b, -b), cam.map(-b, b)};
    r.fill_convex(q, 4, to8(s.bg_color));
  }
  // A shape whose bounding circle, mapped to the output, misses the image cannot show. Most shapes
  // are far away, so a world-space box test (a superset of the exact one) rejects them before the
  // camera transform.
  const double px_per_unit = zoom * std::max(sx, sy);
  auto visible = [&](double wx, double wy, double radius) {
    const Pt c = cam.map(wx, wy);
    const double m = radius * px_per_unit + 1;
    return c.x > -m && c.y > -m && c.x < out.cols + m && c.y < world_rows + m;
  };
  // An output-space margin of m pixels is at most m * world_per_px world units in any direction.
  const double world_per_px = std::sqrt(1 / (sx * sx) + 1 / (sy * sy)) / zoom;
  auto margin = [&](double radius) { return (radius * px_per_unit + 1) * world_per_px; };
  auto near_x = [&](double wx, double m) { return wx > vx0 - m && wx < vx1 + m; };
  auto near_y = [&](double wy, double m) { return wy > vy0 - m && wy < vy1 + m; };
  const Rgb8 grass = to8(s.grass_color);
  const double grass_margin = margin(kGrassDim * 0.7072);
  for (int gx = -20; gx < 20; gx += 2) {
    if (!near_x(kGrassDim * gx + kGrassDim / 2, grass_margin)) continue;
    for (int gy = -20; gy < 20; gy += 2) {
      const double x0 = kGrassDim * gx, y0 = kGrassDim * gy;
      const double ccx = x0 + kGrassDim / 2, ccy = y0 + kGrassDim / 2;
      if (!near_y(ccy, grass_margin) || !visible(ccx, ccy, kGrassDim * 0.7072)) continue;
      const Pt q[4] = {cam.map(x0 + kGrassDim, y0), cam.map(x0, y0), cam.map(x0, y0 + kGrassDim),
                       cam.map(x0 + kGrassDim, y0 + kGrassDim)};
      r.fill_convex(q, 4, grass);
    }
  }
  auto near = [&](const Vec2d& c, double radius) {
    const double m = margin(radius);
    return near_x(c.x, m) && near_y(c.y, m) && visible(c.x, c.y, radius);
  };
  if (s.road) {
    for (const RoadMesh::Run& run : s.road->runs) {
      if (!near(run.centre, run.radius)) continue;
      for (std::size_t i = run.begin; i < run.end; ++i) {
        const RoadPoly& p = s.road->polys[i];
        if (!near(p.centre, p.radius)) continue;
        const Pt q[4] = {cam.map(p.quad[0].x, p.quad[0].y), cam.map(p.quad[1].x, p.quad[1].y),
                         cam.map(p.quad[2].x, p.quad[2].y), cam.map(p.quad[3].x, p.quad[3].y)};
        // Seams between consecutive tiles (edges 0 and 2) are hard so the strip has no cracks;
        // a kerb's inner edge (3) lies on the road's edge and is hard too.
        const unsigned hard = p.kerb ? 0b1101u : 0b0101u;
        r.fill_convex(q, 4, to8(*p.color), hard);
      }
    }
  }

  if (draw_particles && s.particles) {
    for (const Particle& p : *s.particles) {
      std::vector<cv::Point> pts;
      for (const Vec2d& v : p.poly) {
        const Pt m = cam.map(v.x, v.y);
        pts.emplace_back(static_cast<int>(m.x), static_cast<int>(m.y));
      }
      const Rgb8 c = p.grass ? kMudColor : Rgb8{0, 0, 0};
      cv::polylines(out, pts, false, cv::Scalar(c.r, c.g, c.b), std::max(1, static_cast<int>(2 * sx + 0.5)),
                    cv::LINE_AA);
    }
  }

  // Car: wheels first, hull on top, as Gymnasium's drawlist.
  struct Frame {  // a body's pose with its rotation's cosine and sine, taken once per body
    const BodyPose& b;
    double cb, sb;
    explicit Frame(const BodyPose& pose) : b(pose), cb(std::cos(pose.angle)), sb(std::sin(pose.angle)) {}
  };
  auto body_poly = [&](const Frame& f, const Pt* local, int n, Rgb8 c) {
    const BodyPose& b = f.b;
    const double cb = f.cb, sb = f.sb;
    Pt q[8];
    for (int i = 0; i < n; ++i) {
      const double wx = b.x + cb * local[i].x - sb * local[i].y;
      const double wy = b.y + sb * local[i].x + cb * local[i].y;
      q[i] = cam.map(wx, wy);
    }
    r.fill_convex(q, n, c);
  };
  const double hw = kWheelW * kSize, hr = kWheelR * kSize;
  for (int k = 0; k < 4; ++k) {
    const Pt box[4] = {{-hw, +hr}, {+hw, +hr}, {+hw, -hr}, {-hw, -hr}};
    const Frame wheel(s.wheels[k]);
    body_poly(wheel, box, 4, kWheelColor);
    const double a1 = s.wheel_phase[k], a2 = s.wheel_phase[k] + 1.2;
    const double s1 = std::sin(a1), s2 = std::sin(a2);
    double c1 = std::cos(a1), c2 = std::cos(a2);
    if (s1 > 0 && s2 > 0) continue;
    if (s1 > 0) c1 = np_sign(c1);
    if (s2 > 0) c2 = np_sign(c2);
    const Pt stripe[4] = {{-hw, hr * c1}, {+hw, hr * c1}, {+hw, hr * c2}, {-hw, hr * c2}};
    body_poly(wheel, stripe, 4, kWheelStripe);
  }
  // The camera is centred on the hull and turns with it, so the hull's own frame is the camera's:
  // its polygons map straight to pixels, the same every frame once the zoom settles, and their
  // coverage is recorded once.
  int slot = 0;
  for (const auto& poly : Car::hull_polygons()) {
    Pt q[8];
    const int n = static_cast<int>(poly.size());
    for (int i = 0; i < n; ++i) q[i] = cam.view(poly[i].x, poly[i].y);
    fill_cached(r, slot++, q, n, kHullColor);
  }

  // Indicator bar, in flipped surface coordinates (W = 1000, H = 800, s = 25, h = 20).
  r.clip_rows(out.rows);
  if (std::abs(bar_top - world_rows) < 1e-6) {
    r.fill_rows(world_rows, out.rows, {0, 0, 0});  // the bar starts on a row boundary: whole rows
  } else {
    hud_rect(r, sx, sy, 0, H - 5 * h, W, H, {0, 0, 0});
  }
  auto vertical = [&](double place, double val, Rgb8 c) {
    const double ya = H - (h + h * val), yb = H - h;
    hud_rect(r, sx, sy, place * su, std::min(ya, yb), (place + 1) * su, std::max(ya, yb), c);
  };
  auto horizontal = [&](double place, double val, Rgb8 c) {
    const double xa = place * su, xb = (place + val) * su;
    hud_rect(r, sx, sy, std::min(xa, xb), H - 4 * h, std::max(xa, xb), H - 2 * h, c);
  };
  if (std::abs(s.hull_speed) > 1e-4) vertical(5, 0.02 * s.hull_speed, {255, 255, 255});
  if (std::abs(s.wheel_omega[0]) > 1e-4) vertical(7, 0.01 * s.wheel_omega[0], {0, 0, 255});
  if (std::abs(s.wheel_omega[1]) > 1e-4) vertical(8, 0.01 * s.wheel_omega[1], {0, 0, 255});
  if (std::abs(s.wheel_omega[2]) > 1e-4) vertical(9, 0.01 * s.wheel_omega[2], {51, 0, 255});
  if (std::abs(s.wheel_omega[3]) > 1e-4) vertical(10, 0.01 * s.wheel_omega[3], {51, 0, 255});
  if (std::abs(s.steer_joint_angle) > 1e-4) horizontal(20, -10.0 * s.steer_joint_angle, {0, 255, 0});
  if (std::abs(s.hull_angular_velocity) > 1e-4) horizontal(30, -0.8 * s.hull_angular_velocity, {255, 0, 0});

  // "%04.0f" rounds to the nearest integer, so every reward strictly within half a point of the
  // same non-zero integer prints the same: format only when the reward leaves that interval (around
  // zero the sign shows, as "-000", so no interval is kept there).
  if (!(s.reward > score_lo_ && s.reward < score_hi_)) {
    std::snprintf(score_buf_, sizeof score_buf_, "%04.0f", s.reward);
    const double k = std::nearbyint(s.reward);
    const bool keep = std::isfinite(k) && k != 0;
    score_lo_ = keep ? k - 0.5 : 1.0;
    score_hi_ = keep ? k + 0.5 : 0.0;
  }
  draw_score(score_buf_, out);
}

}  // namespace kerb::env
