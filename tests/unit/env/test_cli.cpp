// The carracing command's contracts: `track` prints Gymnasium's track as JSON, `replay` writes the
// documented columns and frames, and bad input is an error message with a non-zero exit.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../cli_run.h"
#include "vectors.h"

namespace {

using kerb::test::CliRun;

CliRun run(const std::string& args) { return kerb::test::run_cli(KERB_CARRACING_BIN, args); }
std::filesystem::path scratch(const std::string& name) { return kerb::test::scratch_file("kerb_cli_test", name); }

}  // namespace

TEST(CarracingCli, TrackPrintsGymnasiumsTrack) {
  const CliRun r = run("track --seed 0");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& ref = kerb::test::vectors_json("track_seed0.json");
  EXPECT_EQ(j["seed"], 0);
  EXPECT_EQ(j["n_tiles"], 319);
  ASSERT_EQ(j["track"].size(), ref["track"].size());
  for (std::size_t i = 0; i < j["track"].size(); ++i)
    for (int k = 0; k < 4; ++k) ASSERT_EQ(j["track"][i][k].template get<double>(), ref["track"][i][k].template get<double>());
}

TEST(CarracingCli, ReplayWritesTheDocumentedColumnsAndFrames) {
  const auto actions = scratch("actions.csv");
  {
    std::ofstream f(actions);
    f << "steer,gas,brake\n";
    for (int i = 0; i < 60; ++i) f << "0,1,0\n";
  }
  const auto out = scratch("out.csv");
  const auto frames = scratch("frames");
  const CliRun r = run("replay --seed 0 --actions " + actions.string() + " --out " + out.string() + " --frames " +
                    frames.string() + " --frame-steps 0,49");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(out);
  std::string header, first;
  std::getline(f, header);
  std::getline(f, first);
  EXPECT_EQ(header,
            "step,reward,terminated,truncated,x,y,angle,vx,vy,angular_velocity,wheel_omega0,wheel_omega1,"
            "wheel_omega2,wheel_omega3,tiles_visited");
  EXPECT_EQ(first.rfind("0,6.16959247648902", 0), 0u) << first;  // 2000/319 - 0.1
  int rows = 1;
  for (std::string line; std::getline(f, line);) ++rows;
  EXPECT_EQ(rows, 60);
  EXPECT_TRUE(std::filesystem::exists(frames / "reset.png"));
  EXPECT_TRUE(std::filesystem::exists(frames / "step000.png"));
  EXPECT_TRUE(std::filesystem::exists(frames / "step049.png"));
}

TEST(CarracingCli, BadInputFailsWithAMessage) {
  const auto actions = scratch("bad.csv");
  {
    std::ofstream f(actions);
    f << "steer,gas\n0,1\n";
  }
  CliRun r = run("replay --seed 0 --actions " + actions.string() + " --out " + scratch("x.csv").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("header must be 'steer,gas,brake'"), std::string::npos) << r.out;
  {
    std::ofstream f(actions);
    f << "steer,gas,brake\n0,nan,0\n";
  }
  r = run("replay --seed 0 --actions " + actions.string() + " --out " + scratch("x.csv").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("bad.csv:2: gas = 'nan' is not finite"), std::string::npos) << r.out;
  r = run("replay --seed 0 --actions /nonexistent.csv --out " + scratch("x.csv").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("cannot open"), std::string::npos) << r.out;
}
