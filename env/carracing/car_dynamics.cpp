#include "env/carracing/car_dynamics.h"

#include <algorithm>
#include <cmath>

namespace kerb::env {
namespace {

constexpr std::size_t kMaxParticles = 30;

std::vector<b2Vec2> scaled(std::initializer_list<std::pair<double, double>> pts) {
  std::vector<b2Vec2> out;
  for (auto [x, y] : pts) out.emplace_back(static_cast<float>(x * kSize), static_cast<float>(y * kSize));
  return out;
}

}  // namespace

const std::array<std::vector<b2Vec2>, 4>& Car::hull_polygons() {
  static const std::array<std::vector<b2Vec2>, 4> polys = {
      scaled({{-60, +130}, {+60, +130}, {+60, +110}, {-60, +110}}),
      scaled({{-15, +120}, {+15, +120}, {+20, +20}, {-20, +20}}),
      scaled({{+25, +20}, {+50, -10}, {+50, -40}, {+20, -90}, {-20, -90}, {-50, -40}, {-50, -10}, {-25, +20}}),
      scaled({{-50, -120}, {+50, -120}, {+50, -90}, {-50, -90}}),
  };
  return polys;
}

const std::array<b2Vec2, 4>& Car::wheel_positions() {
  static const std::array<b2Vec2, 4> pos = {b2Vec2(-55, +80), b2Vec2(+55, +80), b2Vec2(-55, -82), b2Vec2(+55, -82)};
  return pos;
}

Car::Car(b2World* world, double init_angle, double init_x, double init_y) : world_(world) {
  b2BodyDef hull_def;
  hull_def.type = b2_dynamicBody;
  hull_def.position.Set(static_cast<float>(init_x), static_cast<float>(init_y));
  hull_def.angle = static_cast<float>(init_angle);
  hull_ = world_->CreateBody(&hull_def);
  for (const auto& poly : hull_polygons()) {
    b2PolygonShape shape;
    shape.Set(poly.data(), static_cast<int>(poly.size()));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = 1.0f;
    hull_->CreateFixture(&fd);
  }

  for (std::size_t k = 0; k < 4; ++k) {
    const b2Vec2 wp = wheel_positions()[k];
    Wheel& w = wheels_[k];
    b2BodyDef wd;
    wd.type = b2_dynamicBody;
    // Gymnasium offsets the wheels without rotating by the initial angle; the joints pull them in.
    wd.position.Set(static_cast<float>(init_x + wp.x * kSize), static_cast<float>(init_y + wp.y * kSize));
    wd.angle = static_cast<float>(init_angle);
    w.body = world_->CreateBody(&wd);
    b2PolygonShape shape;
    const float hw = static_cast<float>(kWheelW * kSize), hr = static_cast<float>(kWheelR * kSize);
    const b2Vec2 box[4] = {{-hw, +hr}, {+hw, +hr}, {+hw, -hr}, {-hw, -hr}};
    shape.Set(box, 4);
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = 0.1f;
    fd.restitution = 0.0f;
    fd.filter.categoryBits = 0x0020;
    fd.filter.maskBits = 0x001;
    w.body->CreateFixture(&fd);
    w.wheel_rad = kWheelR * kSize;

    b2RevoluteJointDef rjd;
    rjd.bodyA = hull_;
    rjd.bodyB = w.body;
    rjd.localAnchorA.Set(static_cast<float>(wp.x * kSize), static_cast<float>(wp.y * kSize));
    rjd.localAnchorB.Set(0, 0);
    rjd.referenceAngle = 0;
    rjd.enableMotor = true;
    rjd.enableLimit = true;
    rjd.maxMotorTorque = static_cast<float>(180 * 900 * kSize * kSize);
    rjd.motorSpeed = 0;
    rjd.lowerAngle = -0.4f;
    rjd.upperAngle = +0.4f;
    w.joint = static_cast<b2RevoluteJoint*>(world_->CreateJoint(&rjd));
    w.body->GetUserData().pointer = reinterpret_cast<std::uintptr_t>(static_cast<ContactTag*>(&w));
  }
}

Car::~Car() {
  for (Wheel& w : wheels_) {
    if (w.body) world_->DestroyBody(w.body);
  }
  if (hull_) world_->DestroyBody(hull_);
}

void Car::gas(double g) {
  g = std::clamp(g, 0.0, 1.0);
  for (std::size_t k = 2; k < 4; ++k) {
    double diff = g - wheels_[k].gas;
    if (diff > 0.1) diff = 0.1;
    wheels_[k].gas += diff;
  }
}

void Car::brake(double b) {
  for (Wheel& w : wheels_) w.brake = b;
}

void Car::steer(double s) {
  wheels_[0].steer = s;
  wheels_[1].steer = s;
}

Particle* Car::find_particle(long id) {
  for (Particle& p : particles_)
    if (p.id == id) return &p;
  return nullptr;
}

void Car::step(double dt) {
  for (Wheel& w : wheels_) {
    const double joint_angle = w.joint->GetJointAngle();
    const double dir = np_sign(w.steer - joint_angle);
    const double val = std::abs(w.steer - joint_angle);
    w.joint->SetMotorSpeed(static_cast<float>(dir * std::min(50.0 * val, 3.0)));

    bool grass = true;
    double friction_limit = kFrictionLimit * 0.6;
    for (const Tile* tile : w.tiles) {
      friction_limit = std::max(friction_limit, kFrictionLimit * tile->road_friction);
      grass = false;
    }

    const b2Vec2 forw = w.body->GetWorldVector(b2Vec2(0, 1));
    const b2Vec2 side = w.body->GetWorldVector(b2Vec2(1, 0));
    const b2Vec2 v = w.body->GetLinearVelocity();
    const double vf = double(forw.x) * double(v.x) + double(forw.y) * double(v.y);
    const double vs = double(side.x) * double(v.x) + double(side.y) * double(v.y);

    w.omega += dt * kEnginePower * w.gas / kWheelMomentOfInertia / (std::abs(w.omega) + 5.0);
    if (w.brake >= 0.9) {
      w.omega = 0;
    } else if (w.brake > 0) {
      const double brake_force = 15;
      const double bdir = -np_sign(w.omega);
      double bval = brake_force * w.brake;
      if (std::abs(bval) > std::abs(w.omega)) bval = std::abs(w.omega);
      w.omega += bdir * bval;
    }
    w.phase += w.omega * dt;

    const double vr = w.omega * w.wheel_rad;
    double f_force = -vf + vr;
    double p_force = -vs;
    f_force *= 205000 * kSize * kSize;
    p_force *= 205000 * kSize * kSize;
    double force = std::sqrt(f_force * f_force + p_force * p_force);

    // Skid marks: decided on the unclipped force (drawing only).
    if (std::abs(force) > 2.0 * friction_limit) {
      const b2Vec2 pos = w.body->GetPosition();
      Particle* sp = w.skid_particle >= 0 ? find_particle(w.skid_particle) : nullptr;
      if (sp && sp->grass == grass && sp->poly.size() < 30) {
        sp->poly.push_back({pos.x, pos.y});
      } else if (!w.skid_start) {
        w.skid_start = true;
      } else {
        // Python's skid_start is a live reference to the wheel position, so both ends coincide.
        particles_.push_back(Particle{{{pos.x, pos.y}, {pos.x, pos.y}}, grass, next_particle_id_});
        w.skid_particle = next_particle_id_++;
        while (particles_.size() > kMaxParticles) particles_.pop_front();
        w.skid_start = false;
      }
    } else {
      w.skid_start = false;
      w.skid_particle = -1;
    }

    if (std::abs(force) > friction_limit) {
      f_force /= force;
      p_force /= force;
      force = friction_limit;
      f_force *= force;
      p_force *= force;
    }
    w.omega -= dt * f_force * w.wheel_rad / kWheelMomentOfInertia;
    w.body->ApplyForceToCenter(b2Vec2(static_cast<float>(p_force * side.x + f_force * forw.x),
                                      static_cast<float>(p_force * side.y + f_force * forw.y)),
                               true);
  }
}

}  // namespace kerb::env
