#pragma once
// The car of Gymnasium's car_dynamics.py on Box2D 2.4: a hull of four polygons and four wheels on
// revolute joints, a per-wheel friction model (road 400, grass 240), rear-wheel drive, and skid
// particles (drawn in videos only). Wheel state that Python keeps as floats is kept as double here.
#include <array>
#include <deque>
#include <optional>
#include <vector>

#include <box2d/box2d.h>

#include "env/carracing/constants.h"
#include "env/carracing/track.h"

namespace kerb::env {

// What a Box2D body's user data points at, so the contact listener can tell tiles from wheels.
struct ContactTag {
  enum class Kind { kTile, kWheel } kind;
};

struct Tile : ContactTag {
  Tile() : ContactTag{Kind::kTile} {}
  int idx = 0;
  Rgb color{};  // drawn colour; flattened to the road colour on any contact (as Gymnasium does)
  bool road_visited = false;
  double road_friction = 1.0;
  b2Body* body = nullptr;
};

struct Wheel : ContactTag {
  Wheel() : ContactTag{Kind::kWheel} {}
  b2Body* body = nullptr;
  b2RevoluteJoint* joint = nullptr;
  double wheel_rad = 0;
  double gas = 0, brake = 0, steer = 0, phase = 0, omega = 0;
  std::vector<Tile*> tiles;  // tiles this wheel touches (a set)
  bool skid_start = false;   // Python keeps a live position reference: only its existence matters
  int skid_particle = -1;    // index into Car::particles' id space, -1 = none
};

struct Particle {
  std::vector<Vec2d> poly;
  bool grass = false;
  long id = 0;
};

class Car {
 public:
  Car(b2World* world, double init_angle, double init_x, double init_y);
  ~Car();
  Car(const Car&) = delete;
  Car& operator=(const Car&) = delete;

  void gas(double g);    // rear wheels; rises at most 0.1 a step, drops at once
  void brake(double b);  // all wheels; >= 0.9 locks
  void steer(double s);  // front wheels' target joint angle
  void step(double dt);  // the wheel model, before world.Step

  b2Body* hull() const { return hull_; }
  std::array<Wheel, 4>& wheels() { return wheels_; }
  const std::array<Wheel, 4>& wheels() const { return wheels_; }
  const std::deque<Particle>& particles() const { return particles_; }

  // Polygons in body-local coordinates, for drawing.
  static const std::array<std::vector<b2Vec2>, 4>& hull_polygons();
  static const std::array<b2Vec2, 4>& wheel_positions();

 private:
  Particle* find_particle(long id);

  b2World* world_;
  b2Body* hull_ = nullptr;
  std::array<Wheel, 4> wheels_;
  std::deque<Particle> particles_;
  long next_particle_id_ = 0;
};

}  // namespace kerb::env
