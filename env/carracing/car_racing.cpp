#include "env/carracing/car_racing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <box2d/box2d.h>

namespace kerb::env {

// Gymnasium's FrictionDetector: any contact with a tile flattens its colour; a wheel's contacts
// decide its friction and pay 1000/N the first time each tile is touched.
class CarRacing::Contacts : public b2ContactListener {
 public:
  explicit Contacts(CarRacing& env) : env_(env) {}
  void BeginContact(b2Contact* c) override { handle(c, true); }
  void EndContact(b2Contact* c) override { handle(c, false); }

 private:
  static ContactTag* tag(b2Fixture* f) { return reinterpret_cast<ContactTag*>(f->GetBody()->GetUserData().pointer); }

  void handle(b2Contact* c, bool begin) {
    ContactTag* u1 = tag(c->GetFixtureA());
    ContactTag* u2 = tag(c->GetFixtureB());
    Tile* tile = nullptr;
    ContactTag* obj = nullptr;
    if (u1 && u1->kind == ContactTag::Kind::kTile) tile = static_cast<Tile*>(u1), obj = u2;
    if (u2 && u2->kind == ContactTag::Kind::kTile) tile = static_cast<Tile*>(u2), obj = u1;
    if (!tile) return;
    tile->color = env_.road_color_;
    if (!obj || obj->kind != ContactTag::Kind::kWheel) return;
    auto& tiles = static_cast<Wheel*>(obj)->tiles;
    if (!begin) {
      tiles.erase(std::remove(tiles.begin(), tiles.end(), tile), tiles.end());
      return;
    }
    if (std::find(tiles.begin(), tiles.end(), tile) == tiles.end()) tiles.push_back(tile);
    const double n = static_cast<double>(env_.track_.size());
    if (!tile->road_visited) {
      tile->road_visited = true;
      env_.reward_ += 1000.0 / n;
      env_.tile_visited_count_ += 1;
      if (tile->idx == 0 && env_.tile_visited_count_ / n > env_.cfg_.lap_complete_percent) env_.new_lap_ = true;
    } else if (env_.cfg_.fix_lap_completion && tile->idx == 0 &&
               env_.tile_visited_count_ / n > env_.cfg_.lap_complete_percent) {
      env_.new_lap_ = true;
    }
  }

  CarRacing& env_;
};

CarRacing::CarRacing(CarRacingConfig config) : cfg_(config), obs_(kStateH, kStateW, CV_8UC3, cv::Scalar(0, 0, 0)) {
  if (!(cfg_.lap_complete_percent >= 0 && cfg_.lap_complete_percent <= 1))
    throw std::invalid_argument("lap_complete_percent must be in [0, 1], got " +
                                std::to_string(cfg_.lap_complete_percent));
  if (cfg_.max_episode_steps < 0)
    throw std::invalid_argument("max_episode_steps must be >= 0 (0 disables the time limit), got " +
                                std::to_string(cfg_.max_episode_steps));
}

CarRacing::~CarRacing() {
  if (world_) world_->SetContactListener(nullptr);
  car_.reset();
}

void CarRacing::set_custom_track(std::optional<Track> track) { custom_track_ = std::move(track); }

void CarRacing::build_world() {
  if (world_) world_->SetContactListener(nullptr);  // tearing down must not pay or flatten anything
  car_.reset();
  world_.reset();
  tiles_.clear();

  world_ = std::make_unique<b2World>(b2Vec2(0, 0));
  contacts_ = std::make_unique<Contacts>(*this);
  world_->SetContactListener(contacts_.get());

  tiles_.resize(track_.size());
  for (std::size_t i = 0; i < track_.size(); ++i) {
    const Quad q = tile_quad(track_, i);
    Tile& t = tiles_[i];
    t.idx = static_cast<int>(i);
    const double stripe = 0.01 * static_cast<double>(i % 3) * 255;
    t.color = {road_color_.r + stripe, road_color_.g + stripe, road_color_.b + stripe};
    b2BodyDef bd;  // static
    t.body = world_->CreateBody(&bd);
    b2Vec2 v[4];
    for (int k = 0; k < 4; ++k) v[k].Set(static_cast<float>(q[k].x), static_cast<float>(q[k].y));
    b2PolygonShape shape;
    shape.Set(v, 4);
    b2FixtureDef fd;
    fd.shape = &shape;
    b2Fixture* f = t.body->CreateFixture(&fd);
    f->SetSensor(true);
    t.body->GetUserData().pointer = reinterpret_cast<std::uintptr_t>(static_cast<ContactTag*>(&t));
  }
  road_ = build_road_mesh(track_, tiles_);
  const TrackPoint& p0 = track_.points[0];
  car_ = std::make_unique<Car>(world_.get(), p0.beta, p0.x, p0.y);
}

const cv::Mat& CarRacing::reset(std::optional<std::uint64_t> seed, ResetOptions options) {
  rng_.reseed_for_reset(seed);
  reward_ = prev_reward_ = 0;
  tile_visited_count_ = 0;
  t_ = 0;
  elapsed_steps_ = 0;
  new_lap_ = false;
  if (cfg_.domain_randomize && options.randomize) {
    road_color_ = {rng_.uniform(0, 210), rng_.uniform(0, 210), rng_.uniform(0, 210)};
    bg_color_ = {rng_.uniform(0, 210), rng_.uniform(0, 210), rng_.uniform(0, 210)};
    grass_color_ = bg_color_;
    const std::int64_t idx = rng_.integers(3);
    (idx == 0 ? grass_color_.r : idx == 1 ? grass_color_.g : grass_color_.b) += 20;
  }
  track_ = custom_track_ ? *custom_track_ : generate_track(rng_);
  build_world();
  advance(nullptr, true);
  return obs_;
}

void CarRacing::apply(const Action& a) {
  check_action(a);
  car_->steer(-a.steer);
  car_->gas(a.gas);
  car_->brake(a.brake);
}

StepResult CarRacing::step(const Action& action) {
  if (!cfg_.continuous)
    throw std::invalid_argument("this CarRacing is discrete (continuous=false): step it with an action 0..4");
  return advance(&action, cfg_.render_observation);
}

StepResult CarRacing::step(int discrete_action) {
  if (cfg_.continuous)
    throw std::invalid_argument("this CarRacing is continuous: step it with an Action {steer, gas, brake}");
  const Action a = discrete_to_continuous(discrete_action);
  return advance(&a, cfg_.render_observation);
}

StepResult CarRacing::step_no_render(const Action& action) { return advance(&action, false); }

StepResult CarRacing::advance(const Action* action, bool render) {
  if (!car_) throw std::logic_error("CarRacing: call reset() before step()");
  if (action) apply(*action);
  const double dt = 1.0 / kFps;
  car_->step(dt);
  world_->Step(static_cast<float>(dt), kVelocityIterations, kPositionIterations);
  t_ += dt;
  if (render) render_observation();  // shows the score before this step's -0.1, as Gymnasium

  StepResult r;
  if (action) {
    ++elapsed_steps_;
    reward_ -= 0.1;
    r.reward = reward_ - prev_reward_;
    prev_reward_ = reward_;
    if (tile_visited_count_ == static_cast<int>(track_.size()) || new_lap_) {
      r.terminated = true;
      r.info.lap_finished = true;
    }
    const b2Vec2 pos = car_->hull()->GetPosition();
    if (std::abs(pos.x) > kPlayfield || std::abs(pos.y) > kPlayfield) {
      r.terminated = true;
      r.info.lap_finished = false;
      r.reward = -100;
    }
    r.truncated = cfg_.max_episode_steps > 0 && elapsed_steps_ >= cfg_.max_episode_steps;
  }
  r.info.tiles_visited = tile_visited_count_;
  r.info.n_tiles = static_cast<int>(track_.size());
  r.info.on_grass = std::all_of(car_->wheels().begin(), car_->wheels().end(),
                                [](const Wheel& w) { return w.tiles.empty(); });
  const b2Vec2 v = car_->hull()->GetLinearVelocity();
  r.info.speed = std::hypot(double(v.x), double(v.y));
  return r;
}

Scene CarRacing::scene() const {
  Scene s;
  s.t = t_;
  s.bg_color = bg_color_;
  s.grass_color = grass_color_;
  s.road = &road_;
  const b2Body* hull = car_->hull();
  s.hull = {hull->GetPosition().x, hull->GetPosition().y, hull->GetAngle()};
  for (int k = 0; k < 4; ++k) {
    const Wheel& w = car_->wheels()[k];
    s.wheels[k] = {w.body->GetPosition().x, w.body->GetPosition().y, w.body->GetAngle()};
    s.wheel_phase[k] = w.phase;
    s.wheel_omega[k] = w.omega;
  }
  const b2Vec2 v = hull->GetLinearVelocity();
  s.hull_speed = std::hypot(double(v.x), double(v.y));
  s.hull_angular_velocity = hull->GetAngularVelocity();
  s.steer_joint_angle = car_->wheels()[0].joint->GetJointAngle();
  s.reward = reward_;
  s.particles = &car_->particles();
  return s;
}

void CarRacing::render_observation() { renderer_.draw(scene(), obs_, false); }

cv::Mat CarRacing::render_frame(int width, int height) {
  if (!car_) throw std::logic_error("CarRacing: call reset() before render_frame()");
  cv::Mat out(height, width, CV_8UC3);
  renderer_.draw(scene(), out, true);
  return out;
}

}  // namespace kerb::env
