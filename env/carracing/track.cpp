#include "env/carracing/track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "env/core/numpy_rng.h"

namespace kerb::env {
namespace {

struct Checkpoint {
  double alpha, x, y;
};

// Python's negative indexing on a list of length n.
std::size_t wrap(long i, std::size_t n) {
  const long m = static_cast<long>(n);
  return static_cast<std::size_t>(((i % m) + m) % m);
}

}  // namespace

bool try_generate_track(NumpyRng& rng, Track& out) {
  std::array<Checkpoint, kCheckpoints> checkpoints{};
  double start_alpha = 0;
  for (int c = 0; c < kCheckpoints; ++c) {
    const double noise = rng.uniform(0, 2 * kPi * 1 / kCheckpoints);
    double alpha = 2 * kPi * c / kCheckpoints + noise;
    double rad = rng.uniform(kTrackRad / 3, kTrackRad);
    if (c == 0) {
      alpha = 0;
      rad = 1.5 * kTrackRad;
    }
    if (c == kCheckpoints - 1) {
      alpha = 2 * kPi * c / kCheckpoints;
      start_alpha = 2 * kPi * (-0.5) / kCheckpoints;
      rad = 1.5 * kTrackRad;
    }
    checkpoints[c] = {alpha, rad * std::cos(alpha), rad * std::sin(alpha)};
  }

  double x = 1.5 * kTrackRad, y = 0, beta = 0;
  long dest_i = 0;
  int laps = 0;
  int no_freeze = 2500;
  bool visited_other_side = false;
  std::vector<TrackPoint> track;
  track.reserve(2600);
  while (true) {
    double alpha = std::atan2(y, x);
    if (visited_other_side && alpha > 0) {
      laps += 1;
      visited_other_side = false;
    }
    if (alpha < 0) {
      visited_other_side = true;
      alpha += 2 * kPi;
    }
    double dest_x = 0, dest_y = 0;
    while (true) {
      bool failed = true;
      while (true) {
        const Checkpoint& cp = checkpoints[dest_i % kCheckpoints];
        dest_x = cp.x;
        dest_y = cp.y;
        if (alpha <= cp.alpha) {
          failed = false;
          break;
        }
        dest_i += 1;
        if (dest_i % kCheckpoints == 0) break;
      }
      if (!failed) break;
      alpha -= 2 * kPi;
    }
    const double r1x = std::cos(beta), r1y = std::sin(beta);
    const double p1x = -r1y, p1y = r1x;
    const double dest_dx = dest_x - x, dest_dy = dest_y - y;
    double proj = r1x * dest_dx + r1y * dest_dy;
    while (beta - alpha > 1.5 * kPi) beta -= 2 * kPi;
    while (beta - alpha < -1.5 * kPi) beta += 2 * kPi;
    const double prev_beta = beta;
    proj *= kScale;
    if (proj > 0.3) beta -= std::min(kTrackTurnRate, std::abs(0.001 * proj));
    if (proj < -0.3) beta += std::min(kTrackTurnRate, std::abs(0.001 * proj));
    x += p1x * kTrackDetailStep;
    y += p1y * kTrackDetailStep;
    track.push_back({alpha, prev_beta * 0.5 + beta * 0.5, x, y});
    if (laps > 4) break;
    no_freeze -= 1;
    if (no_freeze == 0) break;
  }

  // Cut one lap out: the two latest passes through start_alpha.
  long i1 = -1, i2 = -1;
  long i = static_cast<long>(track.size());
  while (true) {
    i -= 1;
    if (i == 0) return false;
    const bool pass = track[i].alpha > start_alpha && track[i - 1].alpha <= start_alpha;
    if (pass && i2 == -1) {
      i2 = i;
    } else if (pass && i1 == -1) {
      i1 = i;
      break;
    }
  }
  if (i2 - 1 <= i1) return false;
  std::vector<TrackPoint> lap(track.begin() + i1, track.begin() + (i2 - 1));

  const double first_perp_x = std::cos(lap.front().beta);
  const double first_perp_y = std::sin(lap.front().beta);
  const double gx = first_perp_x * (lap.front().x - lap.back().x);
  const double gy = first_perp_y * (lap.front().y - lap.back().y);
  const double well_glued_together = std::sqrt(gx * gx + gy * gy);
  if (well_glued_together > kTrackDetailStep) return false;

  out.border = kerb_flags(lap);
  out.points = std::move(lap);
  return true;
}

Track generate_track(NumpyRng& rng) {
  Track t;
  int attempts = 1;
  while (!try_generate_track(rng, t)) ++attempts;
  t.attempts = attempts;
  return t;
}

std::vector<bool> kerb_flags(const std::vector<TrackPoint>& track) {
  const std::size_t n = track.size();
  std::vector<bool> border(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    bool good = true;
    double oneside = 0;
    for (int neg = 0; neg < kBorderMinCount; ++neg) {
      const double beta1 = track[wrap(static_cast<long>(i) - neg, n)].beta;
      const double beta2 = track[wrap(static_cast<long>(i) - neg - 1, n)].beta;
      good = good && std::abs(beta1 - beta2) > kTrackTurnRate * 0.2;
      oneside += np_sign(beta1 - beta2);
    }
    good = good && std::abs(oneside) == kBorderMinCount;
    border[i] = good;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int neg = 0; neg < kBorderMinCount; ++neg) {
      const std::size_t j = wrap(static_cast<long>(i) - neg, n);
      border[j] = border[j] || border[i];
    }
  return border;
}

Quad tile_quad(const Track& t, std::size_t i) {
  const TrackPoint& a = t.points[i];
  const TrackPoint& b = t.points[wrap(static_cast<long>(i) - 1, t.size())];
  const double c1 = std::cos(a.beta), s1 = std::sin(a.beta);
  const double c2 = std::cos(b.beta), s2 = std::sin(b.beta);
  return {Vec2d{a.x - kTrackWidth * c1, a.y - kTrackWidth * s1}, Vec2d{a.x + kTrackWidth * c1, a.y + kTrackWidth * s1},
          Vec2d{b.x + kTrackWidth * c2, b.y + kTrackWidth * s2}, Vec2d{b.x - kTrackWidth * c2, b.y - kTrackWidth * s2}};
}

Quad kerb_quad(const Track& t, std::size_t i) {
  const TrackPoint& a = t.points[i];
  const TrackPoint& b = t.points[wrap(static_cast<long>(i) - 1, t.size())];
  const double side = np_sign(b.beta - a.beta);
  const double c1 = std::cos(a.beta), s1 = std::sin(a.beta);
  const double c2 = std::cos(b.beta), s2 = std::sin(b.beta);
  const double w = kTrackWidth, wb = kTrackWidth + kBorder;
  return {Vec2d{a.x + side * w * c1, a.y + side * w * s1}, Vec2d{a.x + side * wb * c1, a.y + side * wb * s1},
          Vec2d{b.x + side * wb * c2, b.y + side * wb * s2}, Vec2d{b.x + side * w * c2, b.y + side * w * s2}};
}

std::string track_to_json(const Track& t, std::int64_t seed) {
  nlohmann::ordered_json j;
  if (seed >= 0) j["seed"] = seed;
  j["n_tiles"] = t.size();
  nlohmann::ordered_json pts = nlohmann::ordered_json::array();
  for (const TrackPoint& p : t.points) pts.push_back({p.alpha, p.beta, p.x, p.y});
  j["track"] = std::move(pts);
  return j.dump();
}

Track track_from_json(const std::string& text, const std::string& source) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(source + ": " + what);
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number beyond double's range
    fail(std::string("not valid JSON (") + e.what() + "); a track file is {\"track\": [[alpha, beta, x, y], ...]}");
  }
  if (!j.is_object() || !j.contains("track") || !j["track"].is_array())
    fail("missing the \"track\" array; a track file is {\"track\": [[alpha, beta, x, y], ...]}");
  const auto& arr = j["track"];
  constexpr std::size_t kMinPoints = 16;
  if (arr.size() < kMinPoints)
    fail("track has " + std::to_string(arr.size()) + " points; at least " + std::to_string(kMinPoints) +
         " are needed for a closed lap");
  Track t;
  t.points.reserve(arr.size());
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const auto& row = arr[i];
    if (!row.is_array() || row.size() != 4)
      fail("track[" + std::to_string(i) + "] must be [alpha, beta, x, y]");
    std::array<double, 4> v{};
    for (int k = 0; k < 4; ++k) {
      if (!row[k].is_number()) fail("track[" + std::to_string(i) + "][" + std::to_string(k) + "] is not a number");
      v[k] = row[k].get<double>();
      if (!std::isfinite(v[k])) fail("track[" + std::to_string(i) + "] has a non-finite value");
    }
    if (std::abs(v[2]) > kPlayfield || std::abs(v[3]) > kPlayfield)
      fail("track[" + std::to_string(i) + "] at (" + std::to_string(v[2]) + ", " + std::to_string(v[3]) +
           ") lies outside the playfield |x|,|y| <= " + std::to_string(kPlayfield));
    t.points.push_back({v[0], v[1], v[2], v[3]});
  }
  if (j.contains("n_tiles") && j["n_tiles"].is_number_integer() && j["n_tiles"].get<std::size_t>() != t.size())
    fail("n_tiles says " + std::to_string(j["n_tiles"].get<std::size_t>()) + " but the track has " +
         std::to_string(t.size()) + " points");
  // Consecutive points (and the closing pair) must be about one tile length apart, or tiles degenerate.
  for (std::size_t i = 0; i < t.size(); ++i) {
    const TrackPoint& a = t.points[i];
    const TrackPoint& b = t.points[wrap(static_cast<long>(i) - 1, t.size())];
    const double d = std::hypot(a.x - b.x, a.y - b.y);
    if (d < 0.1 * kTrackDetailStep || d > 3 * kTrackDetailStep)
      fail("points " + std::to_string(wrap(static_cast<long>(i) - 1, t.size())) + " and " + std::to_string(i) +
           " are " + std::to_string(d) + " apart; consecutive points (and the last to the first) must be about " +
           std::to_string(kTrackDetailStep) + " apart (between 0.35 and 10.5)");
  }
  t.border = kerb_flags(t.points);
  t.attempts = 1;
  return t;
}

Track load_track_file(const std::string& path) { return track_from_json(util::read_file(path), path); }

void save_track_file(const Track& t, const std::string& path, std::int64_t seed) {
  util::write_file_atomic(path, track_to_json(t, seed) + "\n");
}

double along_track_speed(const Track& track, double x, double y, double vx, double vy) {
  const std::size_t n = track.size();
  if (n < 2) return 0;
  double best = INFINITY, along = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const TrackPoint& a = track.points[i];
    const TrackPoint& b = track.points[(i + 1) % n];
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    if (len2 == 0) continue;
    const double t = std::clamp(((x - a.x) * dx + (y - a.y) * dy) / len2, 0.0, 1.0);
    const double ex = a.x + t * dx - x, ey = a.y + t * dy - y, d2 = ex * ex + ey * ey;
    if (d2 < best) best = d2, along = (vx * dx + vy * dy) / std::sqrt(len2);
  }
  return along;
}

}  // namespace kerb::env
