#pragma once
// CarRacing's track: the checkpoint walk of Gymnasium's _create_track in float64 (compiled with
// -ffp-contract=off so the arithmetic rounds as Python's does), the kerb flags, and the road and
// kerb quads derived from the centre line. A Track can also be saved to and loaded from JSON.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "env/carracing/constants.h"

namespace kerb::env {

class NumpyRng;

struct TrackPoint {
  double alpha = 0, beta = 0, x = 0, y = 0;
};

struct Vec2d {
  double x = 0, y = 0;
};

using Quad = std::array<Vec2d, 4>;

struct Track {
  std::vector<TrackPoint> points;
  std::vector<bool> border;  // kerb on tile i (sharp turn), after dilation
  int attempts = 1;          // generator attempts used (1 for loaded tracks)

  std::size_t size() const { return points.size(); }
};

// The velocity (vx, vy) of a body at (x, y) resolved along the lap's direction of travel at the
// nearest segment of the centre line: negative when it drives the lap backwards.
double along_track_speed(const Track& track, double x, double y, double vx, double vy);

// Draws checkpoints from rng until a closed lap comes out (Gymnasium's retry loop).
Track generate_track(NumpyRng& rng);
// One attempt; false when the walk did not give a closed lap (rng has still advanced 24 draws).
bool try_generate_track(NumpyRng& rng, Track& out);

// The kerb flags of a centre line, as _create_track computes them (in-place wrap-around dilation).
std::vector<bool> kerb_flags(const std::vector<TrackPoint>& points);

// Tile i joins point i-1 to point i: [P1 - W r1, P1 + W r1, P2 + W r2, P2 - W r2].
Quad tile_quad(const Track& t, std::size_t i);
// Kerb of tile i on the inside of the turn; only meaningful when t.border[i].
Quad kerb_quad(const Track& t, std::size_t i);

// JSON: {"seed":S,"n_tiles":N,"track":[[alpha,beta,x,y],...]}. seed < 0 leaves it out.
std::string track_to_json(const Track& t, std::int64_t seed = -1);
// Parses and validates a track (enough points, finite, inside the playfield, steps near the tile
// length, a closed loop). Throws std::runtime_error naming the problem and the fix.
Track track_from_json(const std::string& text, const std::string& source = "track");
Track load_track_file(const std::string& path);
void save_track_file(const Track& t, const std::string& path, std::int64_t seed = -1);

}  // namespace kerb::env
