// The locomotion command's contracts: `replay` writes Gymnasium's vector keys with round-trip
// doubles, and bad input is a message naming what is wrong, with a non-zero exit.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../cli_run.h"
#include "mujoco_vectors.h"

namespace kt = kerb::test;

namespace {

using kerb::test::CliRun;

CliRun run(const std::string& args) { return kerb::test::run_cli(KERB_LOCOMOTION_BIN, args); }
std::filesystem::path scratch(const std::string& name) { return kerb::test::scratch_file("kerb_locomotion_cli_test", name); }

// The scripted Hopper actions of the reference run, as the CSV replay reads.
std::filesystem::path hopper_actions() {
  const auto path = scratch("hopper_actions.csv");
  std::ofstream f(path);
  f << "a0,a1,a2\n";
  f.precision(17);
  for (const auto& s : kt::jsonl("hopper_v4_script.jsonl"))
    f << s["action"][0].get<double>() << "," << s["action"][1].get<double>() << "," << s["action"][2].get<double>() << "\n";
  return path;
}

}  // namespace

TEST(LocomotionCli, ReplayWritesTheReferenceRun) {
  const auto out = scratch("hopper.jsonl");
  const CliRun r = run("replay --task hopper --reset-noise-scale 0 --actions " + hopper_actions().string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(out);
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(nlohmann::json::parse(line)["reset_obs"], kt::json_file("hopper_v4_script_reset.json")["reset_obs"]);
  const auto& ref = kt::jsonl("hopper_v4_script.jsonl");
  std::size_t n = 0;
  while (std::getline(f, line)) {
    const auto j = nlohmann::json::parse(line);
    const auto& want = ref.at(n++);
    for (const char* key : {"t", "obs", "reward", "terminated", "truncated", "x_position", "x_velocity", "reward_forward",
                            "reward_ctrl", "reward_survive"})
      ASSERT_EQ(j[key], want[key]) << key << " at step " << n - 1;
  }
  EXPECT_EQ(n, ref.size());  // stops after the terminating step
}

TEST(LocomotionCli, BadInputNamesTheProblem) {
  const auto wide = scratch("wide.csv");
  std::ofstream(wide) << "a0,a1,a2\n0,0,0\n0.1,0.2\n";
  CliRun r = run("replay --task hopper --actions " + wide.string() + " --out " + scratch("x.jsonl").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find(wide.string() + ":3: expected 3 values, got 2"), std::string::npos) << r.out;

  r = run("replay --task ant --actions " + wide.string() + " --out " + scratch("x.jsonl").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("header must be 'a0,a1,a2,a3,a4,a5,a6,a7'"), std::string::npos) << r.out;

  const auto nan = scratch("nan.csv");
  std::ofstream(nan) << "a0,a1,a2\n0,nan,0\n";
  r = run("replay --task hopper --actions " + nan.string() + " --out " + scratch("x.jsonl").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find(":2: a1 = 'nan' is not finite"), std::string::npos) << r.out;

  r = run("replay --task humanoid --actions " + wide.string() + " --out " + scratch("x.jsonl").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("hopper, walker2d, halfcheetah, ant"), std::string::npos) << r.out;

  r = run("bench --task hopper --steps 0");
  EXPECT_NE(r.status, 0);
}

TEST(LocomotionCli, MissingModelFolderIsNamed) {
  const CliRun r = run("replay --task hopper --actions " + hopper_actions().string() + " --out " +
                       scratch("x.jsonl").string() + " 2>&1; KERB_MODEL_DIR=/nonexistent " + KERB_LOCOMOTION_BIN +
                       " bench --task walker2d --steps 10");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("/nonexistent/walker2d.xml: no such file"), std::string::npos) << r.out;
}
