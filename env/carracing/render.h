#pragma once
// Draws a CarRacing frame the way Gymnasium's _render does — camera zoom over the first second,
// rotation with the car, background, grass, road with stripes, kerbs, car, indicator bar and score —
// but straight at the output size with area-coverage anti-aliasing (see raster.h). It reads no Box2D
// state: the env hands it a Scene of plain numbers (only the car's polygon table comes from car_dynamics.h).
#include <array>
#include <deque>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "env/carracing/car_dynamics.h"
#include "env/carracing/constants.h"
#include "env/carracing/raster.h"
#include "env/carracing/track.h"

namespace kerb::env {

struct RoadPoly {
  Quad quad;
  const Rgb* color;  // points at the tile's live colour (flattens on contact) or a kerb colour
  bool kerb;
  Vec2d centre;
  double radius;
};

// The road's polygons in Gymnasium's road_poly order, and bounding circles over runs of consecutive
// polygons, so a frame tests a few dozen runs instead of every polygon for visibility.
struct RoadMesh {
  struct Run {
    std::size_t begin, end;  // polys[begin, end)
    Vec2d centre;
    double radius;  // encloses every polygon of the run
  };
  std::vector<RoadPoly> polys;
  std::vector<Run> runs;
};

struct BodyPose {
  double x = 0, y = 0, angle = 0;
};

struct Scene {
  double t = 0;  // seconds since reset: drives the zoom
  Rgb bg_color = kBgColor, grass_color = kGrassColor;
  const RoadMesh* road = nullptr;
  BodyPose hull;
  std::array<BodyPose, 4> wheels{};
  std::array<double, 4> wheel_phase{}, wheel_omega{};
  double hull_speed = 0, hull_angular_velocity = 0, steer_joint_angle = 0;
  double reward = 0;  // the accumulated reward shown as the score
  const std::deque<Particle>* particles = nullptr;
};

// Road polygons of a track in Gymnasium's road_poly order (tile i, then its kerb).
RoadMesh build_road_mesh(const Track& track, const std::vector<Tile>& tiles);

class Renderer {
 public:
  // out must be CV_8UC3 of the wanted size (96x96 observations, 600x400 videos); RGB channel order.
  void draw(const Scene& scene, cv::Mat& out, bool draw_particles);

 private:
  void draw_score(const std::string& text, cv::Mat& out);
  // fill_convex of polygon q through a mask kept per (slot, image size), re-recorded only when q or
  // the row limit changed since the last frame.
  void fill_cached(Raster& r, int slot, const Pt* q, int n, Rgb8 color);
  struct CachedShape {
    int slot = -1, n = 0;
    Pt v[8];
    CoverageMask mask;
  };
  std::vector<CachedShape> shapes_;
  const cv::Mat& glyph(char c, int pos, int len, int w, int h);
  struct Glyph {
    char c;
    int pos, len, w, h;
    cv::Mat patch;  // the glyph alone, area-averaged to the output's [0,125)x[700,800) corner
  };
  std::vector<Glyph> glyphs_;
  cv::Mat hi_res_, score_;
  std::string score_text_;  // what score_ shows
  char score_buf_[32] = "";  // the formatted reward, valid for rewards in (score_lo_, score_hi_)
  double score_lo_ = 1, score_hi_ = 0;
};

}  // namespace kerb::env
