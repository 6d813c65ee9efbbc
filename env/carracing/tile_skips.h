#pragma once
// Counts the tiles a car skips: tiles it passes without a wheel on them, as when it cuts a corner
// across the grass. Such a tile's reward is lost for good, and with it the lap (Gymnasium ends an
// episode only once every tile is visited), which is how most evaluation episodes of a trained
// policy run out of time a few tiles short.
//
// The front is the farthest tile reached along the lap. When the car reaches new tiles ahead of it
// (within a third of the lap, so a car driving backwards does not count), the front moves to the
// farthest of them and every unvisited tile it passes over is skipped. Tiles visited before (a
// second lap, a car going back for what it missed) do not move the front.
#include <vector>

#include "env/carracing/car_dynamics.h"

namespace kerb::env {

class TileSkips {
 public:
  // At the start of an episode, with the tiles the reset visited (the car starts on tile 0).
  void reset(const std::vector<Tile>& tiles);
  // The tiles newly skipped since the last call, given every tile's visited flag now.
  int update(const std::vector<Tile>& tiles);
  int front() const { return front_; }

 private:
  int front_ = 0;
  std::vector<char> seen_;  // the visited flags at the last call
};

}  // namespace kerb::env
