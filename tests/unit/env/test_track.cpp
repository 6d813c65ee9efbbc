// The track generator against Gymnasium's seed-0 track, the kerbs and tiles derived from it, and
// the JSON track files users save and load.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "util/file_io.h"
#include "env/core/numpy_rng.h"
#include "env/carracing/track.h"
#include "vectors.h"

using namespace kerb::env;

namespace {
Track track_for_seed(std::uint64_t seed) {
  NumpyRng rng(seed);
  return generate_track(rng);
}
}  // namespace

TEST(Track, Seed0IsGymnasiumsTrackBitForBit) {
  const auto& j = kerb::test::vectors_json("track_seed0.json");
  const Track t = track_for_seed(0);
  ASSERT_EQ(t.size(), 319u);
  ASSERT_EQ(j["track"].size(), t.size());
  EXPECT_EQ(t.attempts, j["n_track_attempts"].get<int>());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto& p = j["track"][i];
    ASSERT_EQ(t.points[i].alpha, p[0].get<double>()) << "point " << i;
    ASSERT_EQ(t.points[i].beta, p[1].get<double>()) << "point " << i;
    ASSERT_EQ(t.points[i].x, p[2].get<double>()) << "point " << i;
    ASSERT_EQ(t.points[i].y, p[3].get<double>()) << "point " << i;
  }
}

TEST(Track, RoadPolygonsAndKerbsMatchGymnasium) {
  const auto& j = kerb::test::vectors_json("track_seed0.json");
  const Track t = track_for_seed(0);
  // road_poly lists tile i then its kerb (if any), in order.
  std::size_t k = 0;
  int kerbs = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Quad tile = tile_quad(t, i);
    const auto& rp = j["road_poly"][k++];
    for (int v = 0; v < 4; ++v) {
      ASSERT_NEAR(tile[v].x, rp["poly"][v][0].get<double>(), 1e-9) << "tile " << i;
      ASSERT_NEAR(tile[v].y, rp["poly"][v][1].get<double>(), 1e-9) << "tile " << i;
    }
    if (t.border[i]) {
      ++kerbs;
      const Quad kerb = kerb_quad(t, i);
      const auto& kp = j["road_poly"][k++];
      for (int v = 0; v < 4; ++v) {
        ASSERT_NEAR(kerb[v].x, kp["poly"][v][0].get<double>(), 1e-9) << "kerb " << i;
        ASSERT_NEAR(kerb[v].y, kp["poly"][v][1].get<double>(), 1e-9) << "kerb " << i;
      }
      const double red = kp["color"][1].get<double>() == 0 ? 1 : 0;
      EXPECT_EQ(red, i % 2 == 1 ? 1 : 0) << "kerb colour of tile " << i;
    }
  }
  EXPECT_EQ(k, j["road_poly"].size());
  EXPECT_EQ(kerbs, j["n_border_polys"].get<int>());
}

TEST(Track, SeedsAreDeterministicAndDistinct) {
  const Track a = track_for_seed(5), b = track_for_seed(5), c = track_for_seed(6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.points[i].x, b.points[i].x);
  EXPECT_TRUE(a.size() != c.size() || a.points[10].x != c.points[10].x);
}

TEST(Track, LengthsAreInGymnasiumsRange) {
  // spec §3: seeds 0..19 give 251..350 tiles; about 5% of seeds need a second attempt.
  int retried = 0;
  for (std::uint64_t s = 0; s < 40; ++s) {
    const Track t = track_for_seed(s);
    EXPECT_GE(t.size(), 200u);
    EXPECT_LE(t.size(), 400u);
    retried += t.attempts > 1;
  }
  EXPECT_LT(retried, 10);
}

TEST(TrackFile, RoundTripKeepsEveryBit) {
  const Track t = track_for_seed(3);
  const std::string path = (std::filesystem::temp_directory_path() / "kerb_track_roundtrip.json").string();
  save_track_file(t, path, 3);
  const Track u = load_track_file(path);
  ASSERT_EQ(u.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(u.points[i].beta, t.points[i].beta);
    EXPECT_EQ(u.points[i].x, t.points[i].x);
  }
  EXPECT_EQ(u.border, t.border);
  std::remove(path.c_str());
}

TEST(TrackFile, MalformedFilesAreClearErrors) {
  auto message = [](const std::string& text) {
    try {
      track_from_json(text, "bad.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("{\"points\": []}").find("missing the \"track\" array"), std::string::npos);
  EXPECT_NE(message("{\"track\": [[0,0,0,0]]}").find("at least 16"), std::string::npos);

  // A circle of 20 points 3.5 apart is a valid track; break it in each way.
  auto circle = [](int n, double step) {
    nlohmann::json j;
    const double r = step * n / (2 * kPi);
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      j["track"].push_back({a, a, r * std::cos(a), r * std::sin(a)});
    }
    return j;
  };
  EXPECT_NO_THROW(track_from_json(circle(20, 3.5).dump()));
  // Found by fuzz_track: a number beyond double's range made the JSON parser throw out_of_range,
  // which escaped the reader.
  EXPECT_NE(message(R"({"track": [[0.48E97600531006111, 0, 0, 0]]})").find("not valid JSON"), std::string::npos);
  auto j = circle(20, 3.5);
  j["track"][4][2] = nullptr;
  EXPECT_NE(message(j.dump()).find("track[4][2] is not a number"), std::string::npos);
  j = circle(20, 3.5);
  j["track"][7] = {0, 0, 1000.0, 0};
  EXPECT_NE(message(j.dump()).find("outside the playfield"), std::string::npos);
  j = circle(20, 3.5);
  j["track"][9] = j["track"][8];  // zero-length tile
  EXPECT_NE(message(j.dump()).find("apart"), std::string::npos);
  j = circle(20, 3.5);
  j["track"][2] = {1, 2, 3};
  EXPECT_NE(message(j.dump()).find("track[2] must be [alpha, beta, x, y]"), std::string::npos);
  j = circle(20, 3.5);
  j["n_tiles"] = 21;
  EXPECT_NE(message(j.dump()).find("n_tiles says 21"), std::string::npos);
  EXPECT_THROW(load_track_file("/nonexistent/track.json"), std::runtime_error);
}
