#include "env/carracing/tile_skips.h"

namespace kerb::env {

void TileSkips::reset(const std::vector<Tile>& tiles) {
  front_ = 0;
  seen_.resize(tiles.size());
  for (std::size_t i = 0; i < tiles.size(); ++i) seen_[i] = tiles[i].road_visited;
}

int TileSkips::update(const std::vector<Tile>& tiles) {
  const int n = static_cast<int>(tiles.size());
  if (n == 0 || static_cast<int>(seen_.size()) != n) return 0;
  const int window = n / 3;
  int ahead = 0;  // how far ahead of the front the farthest new tile lies
  for (int d = 1; d <= window; ++d) {
    const int i = (front_ + d) % n;
    if (tiles[i].road_visited && !seen_[i]) ahead = d;
  }
  int skipped = 0;
  for (int d = 1; d < ahead; ++d) skipped += !tiles[(front_ + d) % n].road_visited;
  front_ = (front_ + ahead) % n;
  for (int i = 0; i < n; ++i) seen_[i] = tiles[i].road_visited;
  return skipped;
}

}  // namespace kerb::env
