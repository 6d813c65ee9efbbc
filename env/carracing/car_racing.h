#pragma once
// Gymnasium's CarRacing-v3 in C++ on Box2D 2.4 (shared/spec/carracing.md): same seed, same track;
// the same car, contacts, reward (-0.1 a frame, +1000/N a new tile, -100 off the playfield),
// termination, and a 1000-step time limit reported as truncation. Observations are 96x96x3 uint8 RGB.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "env/carracing/action.h"
#include "env/carracing/car_dynamics.h"
#include "env/core/numpy_rng.h"
#include "env/carracing/render.h"
#include "env/carracing/track.h"

class b2World;

namespace kerb::env {

struct CarRacingConfig {
  bool continuous = true;
  bool domain_randomize = false;
  double lap_complete_percent = 0.95;
  // Gymnasium issue #1269: its lap check can never fire, so an episode ends only when every tile is
  // visited. false keeps that behaviour; true applies the proposed fix (check on every tile-0 touch).
  bool fix_lap_completion = false;
  int max_episode_steps = kMaxEpisodeSteps;  // truncation; 0 disables the limit
  bool render_observation = true;            // false: step() skips the 96x96 frame (physics only)
};

struct StepInfo {
  std::optional<bool> lap_finished;  // set only on termination, as Gymnasium's info
  int tiles_visited = 0;
  int n_tiles = 0;
  bool on_grass = false;  // no wheel touches a tile
  double speed = 0;       // hull speed, world units per second
};

struct StepResult {
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
  StepInfo info;
};

struct ResetOptions {
  bool randomize = true;  // with domain_randomize: draw new colours (Gymnasium's options["randomize"])
};

class CarRacing {
 public:
  explicit CarRacing(CarRacingConfig config = {});
  ~CarRacing();
  CarRacing(const CarRacing&) = delete;
  CarRacing& operator=(const CarRacing&) = delete;

  // seed: reseed numpy's stream (Gymnasium's reset(seed=...)); nullopt continues the current one.
  // Runs the one no-action step Gymnasium runs and returns its frame.
  const cv::Mat& reset(std::optional<std::uint64_t> seed = std::nullopt, ResetOptions options = {});
  StepResult step(const Action& action);
  StepResult step(int discrete_action);
  // Same as step(action) but leaves the observation untouched whatever the config says: for frame
  // skipping, where a skipped frame needs physics and not pixels.
  StepResult step_no_render(const Action& action);

  const cv::Mat& observation() const { return obs_; }  // 96x96 CV_8UC3, RGB
  // Renders the current state at any size (600x400 for videos), with skid marks, as rgb_array.
  cv::Mat render_frame(int width = kVideoW, int height = kVideoH);
  void render_observation();  // redraw obs_ from the current state

  // Race a given track instead of generated ones (nullopt: back to generated tracks).
  void set_custom_track(std::optional<Track> track);

  const CarRacingConfig& config() const { return cfg_; }
  const Track& track() const { return track_; }
  const Car& car() const { return *car_; }
  const std::vector<Tile>& tiles() const { return tiles_; }
  int tile_visited_count() const { return tile_visited_count_; }
  double reward_internal() const { return reward_; }  // the accumulated score shown on screen
  double time() const { return t_; }
  int elapsed_steps() const { return elapsed_steps_; }
  Rgb road_color() const { return road_color_; }
  Rgb bg_color() const { return bg_color_; }
  Rgb grass_color() const { return grass_color_; }

 private:
  class Contacts;
  StepResult advance(const Action* action, bool render);
  void apply(const Action& a);
  void build_world();
  Scene scene() const;

  CarRacingConfig cfg_;
  NumpyRng rng_;
  std::optional<Track> custom_track_;
  Track track_;
  std::vector<Tile> tiles_;
  RoadMesh road_;
  std::unique_ptr<Contacts> contacts_;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<Car> car_;
  Rgb road_color_ = kRoadColor, bg_color_ = kBgColor, grass_color_ = kGrassColor;
  double reward_ = 0, prev_reward_ = 0, t_ = 0;
  int tile_visited_count_ = 0;
  int elapsed_steps_ = 0;
  bool new_lap_ = false;
  Renderer renderer_;
  cv::Mat obs_;

  friend class Contacts;
};

}  // namespace kerb::env
