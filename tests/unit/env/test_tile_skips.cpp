// TileSkips on a lap of flags set by hand, and the skip aid on a car that cuts corners.
#include <gtest/gtest.h>

#include <vector>

#include "env/carracing/car_racing.h"
#include "env/carracing/carracing_agent_env.h"
#include "env/carracing/pure_pursuit.h"
#include "env/carracing/tile_skips.h"

using namespace kerb::env;

namespace {
std::vector<Tile> lap(int n) {
  std::vector<Tile> t(n);
  for (int i = 0; i < n; ++i) t[i].idx = i;
  t[0].road_visited = true;  // the car starts on tile 0
  return t;
}
}  // namespace

TEST(TileSkips, CountsTheUnvisitedTilesTheFrontPassesOverOnce) {
  auto t = lap(30);  // a window of 10 tiles ahead
  TileSkips s;
  s.reset(t);
  t[1].road_visited = t[2].road_visited = true;
  EXPECT_EQ(s.update(t), 0);
  EXPECT_EQ(s.front(), 2);
  t[5].road_visited = true;  // 3 and 4 cut
  EXPECT_EQ(s.update(t), 2);
  EXPECT_EQ(s.front(), 5);
  t[3].road_visited = true;  // going back for one of them: no skip, the front stays
  EXPECT_EQ(s.update(t), 0);
  EXPECT_EQ(s.front(), 5);
  t[29].road_visited = t[28].road_visited = true;  // behind the start: driving backwards
  EXPECT_EQ(s.update(t), 0);
  EXPECT_EQ(s.front(), 5);
  t[17].road_visited = true;  // 12 ahead, beyond the window of 10: the car is elsewhere on the lap, not cutting
  EXPECT_EQ(s.update(t), 0);
  for (int i = 6; i <= 27; ++i) {
    t[i].road_visited = true;
    EXPECT_EQ(s.update(t), 0) << i;
  }
  EXPECT_EQ(s.front(), 27);
  // A second lap over visited tiles: 4 is still unvisited but is not counted again.
  EXPECT_EQ(s.update(t), 0);
  s.reset(lap(30));
  EXPECT_EQ(s.front(), 0);
}

// A pure-pursuit driver aiming far ahead at speed cuts the corners; the skip aid then takes the
// tiles it skipped, in tile rewards, from the learner's reward, and nothing else changes.
TEST(TileSkips, TheSkipAidChargesTheLearnerForEachSkippedTile) {
  TrainingAids aids;
  aids.skip_penalty = 2;
  CarRacingEnv env({}, aids), plain;
  std::vector<std::uint8_t> o1(env.spec().obs_bytes()), o2(o1.size());
  env.reset(3, o1.data());
  plain.reset(3, o2.data());
  PurePursuitConfig cut;
  cut.lookahead_tiles = 14;
  cut.target_speed = 60;
  cut.gas = 0.8;
  const int n = static_cast<int>(env.car_racing().tiles().size());
  int skipped = 0;
  for (int t = 0; t < 200; ++t) {
    const Action a = pure_pursuit_action(env.car_racing(), cut);
    const float act[3] = {static_cast<float>(a.steer), static_cast<float>(a.gas), static_cast<float>(a.brake)};
    const EnvStep r = env.step(act, o1.data()), p = plain.step(act, o2.data());
    ASSERT_EQ(r.true_reward, p.true_reward) << t;
    ASSERT_EQ(r.tiles_skipped, p.tiles_skipped) << t;
    EXPECT_NEAR(r.reward, r.true_reward - 2.0 * r.tiles_skipped * 1000.0 / n, 1e-9) << t;
    EXPECT_EQ(p.reward, p.true_reward) << t;
    skipped += r.tiles_skipped;
    if (r.episode_done) break;
  }
  EXPECT_GT(skipped, 0);
}

// The scripted driver on the centre line visits every tile in order: whole laps (with the time
// limit off), nothing skipped.
TEST(TileSkips, ACleanLapSkipsNothing) {
  PipelineConfig untimed;
  untimed.car.max_episode_steps = 0;
  for (std::uint64_t seed : {0u, 3u}) {
    CarRacingEnv env(untimed);
    std::vector<std::uint8_t> o(env.spec().obs_bytes());
    env.reset(seed, o.data());
    EnvStep r;
    int skipped = 0, steps = 0;
    do {
      const Action a = pure_pursuit_action(env.car_racing());
      const float act[3] = {static_cast<float>(a.steer), static_cast<float>(a.gas), static_cast<float>(a.brake)};
      r = env.step(act, o.data());
      skipped += r.tiles_skipped;
    } while (!r.episode_done && ++steps < 2000);
    EXPECT_TRUE(r.lap_finished.value_or(false)) << seed;
    EXPECT_EQ(skipped, 0) << seed;
  }
}
