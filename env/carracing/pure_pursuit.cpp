#include "env/carracing/pure_pursuit.h"

#include <algorithm>
#include <cmath>

#include "env/carracing/car_racing.h"

namespace kerb::env {

Action pure_pursuit_action(const CarRacing& env, const PurePursuitConfig& cfg) {
  const Track& track = env.track();
  const b2Body* hull = env.car().hull();
  const double x = hull->GetPosition().x, y = hull->GetPosition().y, a = hull->GetAngle();
  const std::size_t n = track.size();
  std::size_t nearest = 0;
  double best = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::hypot(track.points[i].x - x, track.points[i].y - y);
    if (d < best) best = d, nearest = i;
  }
  const TrackPoint& target = track.points[(nearest + cfg.lookahead_tiles) % n];
  // Heading of travel is (-sin a, cos a); the angle to the target relative to it, CCW positive.
  const double desired = std::atan2(-(target.x - x), target.y - y);
  double err = desired - a;
  err = std::remainder(err, 2 * kPi);
  const b2Vec2 v = hull->GetLinearVelocity();
  const double speed = std::hypot(double(v.x), double(v.y));
  Action act;
  act.steer = std::clamp(-cfg.steer_gain * err, -1.0, 1.0);  // +steer turns right (clockwise)
  act.gas = speed < cfg.target_speed ? cfg.gas : 0.0;
  act.brake = 0;
  return act;
}

}  // namespace kerb::env
