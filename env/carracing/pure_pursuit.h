#pragma once
// A scripted driver that follows the track's centre line (pure pursuit on a point a few tiles
// ahead, with a speed target). It needs no learning: tests use it to drive whole laps, and the
// benchmark uses it so frames show road as they do in training.
#include "env/carracing/action.h"

namespace kerb::env {

class CarRacing;

struct PurePursuitConfig {
  int lookahead_tiles = 6;
  double steer_gain = 2.0;
  double target_speed = 30.0;
  double gas = 0.4;
};

Action pure_pursuit_action(const CarRacing& env, const PurePursuitConfig& cfg = {});

}  // namespace kerb::env
