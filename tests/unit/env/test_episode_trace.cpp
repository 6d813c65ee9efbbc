// The step-by-step record of one episode (ppo-eval --trace): one row per agent step of the chosen
// episode, with the action the env was given and the env's answer, agreeing with the episode's
// scores; other episodes leave no rows.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "env/carracing/carracing_agent_env.h"
#include "env/core/episode_trace.h"
#include "env/pendulum/pendulum.h"

using namespace kerb::env;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(EpisodeTrace, PendulumRowsAreTheSecondEpisodesStepsAndSumToItsReturn) {
  const fs::path path = fs::temp_directory_path() / "kerb_trace_pendulum.csv";
  fs::remove(path);
  Pendulum env(50);
  EpisodeObserver observer;
  EpisodeTrace trace(path.string(), env.spec());
  trace.attach(observer, 1);
  int t = 0;
  const ActFn act = [&](const std::uint8_t*, float* a) { a[0] = static_cast<float>(std::sin(0.1 * t++)); };
  const EpisodeScores s = play_episodes(env, 3, 7, act, observer);
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), 51u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"step", "a0", "reward", "tiles_visited", "off_road", "wrong_way", "standing",
                                               "tiles_skipped"}));
  double sum = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::stoi(rows[i][0]), static_cast<int>(i - 1));
    // the second episode's actions: steps 50.. of the script
    EXPECT_FLOAT_EQ(std::stof(rows[i][1]), static_cast<float>(std::sin(0.1 * (50 + static_cast<int>(i) - 1))));
    sum += std::stod(rows[i][2]);
  }
  EXPECT_NEAR(sum, s.returns[1], 1e-9 * std::abs(s.returns[1]));
  EXPECT_NE(std::abs(s.returns[1] - s.returns[0]), 0.0);
  fs::remove(path);
}

TEST(EpisodeTrace, CarRacingRowsAgreeWithTheEpisodesCounts) {
  const fs::path path = fs::temp_directory_path() / "kerb_trace_carracing.csv";
  fs::remove(path);
  CarRacingEnv env;
  EpisodeObserver observer;
  EpisodeTrace trace(path.string(), env.spec());
  trace.attach(observer);
  int t = 0;
  // Full throttle with a slow weave: leaves the road within the episode.
  const ActFn act = [&](const std::uint8_t*, float* a) {
    a[0] = static_cast<float>(0.6 * std::sin(0.05 * t++)), a[1] = 1.f, a[2] = 0.f;
  };
  const EpisodeScores s = play_episodes(env, 1, 3, act, observer);
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(s.lengths[0]) + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"step", "steer", "gas", "brake", "reward", "tiles_visited", "off_road",
                                               "wrong_way", "standing", "tiles_skipped"}));
  int off_road = 0, wrong_way = 0, standing = 0, skipped = 0, tiles = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::stof(rows[i][2]), 1.f);
    const int now = std::stoi(rows[i][5]);
    EXPECT_GE(now, tiles);  // tiles once visited stay visited
    tiles = now;
    off_road += std::stoi(rows[i][6]), wrong_way += std::stoi(rows[i][7]), standing += std::stoi(rows[i][8]);
    skipped += std::stoi(rows[i][9]);
  }
  EXPECT_GT(tiles, 0);
  EXPECT_GT(off_road, 0);
  EXPECT_EQ(off_road, s.off_road_steps[0]);
  EXPECT_EQ(wrong_way, s.wrong_way_steps[0]);
  EXPECT_EQ(standing, s.standing_steps[0]);
  EXPECT_EQ(skipped, s.skipped_tiles[0]);
  fs::remove(path);
}
