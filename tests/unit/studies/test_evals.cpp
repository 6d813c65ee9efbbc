// `study evals`: eval JSON files summarised with bootstrap CIs and compared over the same tracks,
// on scores whose answers are known.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "studies/evals.h"

using namespace kerb::studies;
namespace fs = std::filesystem;

namespace {

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("kerb_evals_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// An eval file as ppo-eval writes one for CarRacing (the fields `study evals` reads).
std::string write_eval(const std::string& name, const std::vector<double>& returns, std::uint64_t first_seed = 2'000'000'000,
                       bool car = true) {
  nlohmann::json j;
  j["episodes"] = returns.size();
  j["first_seed"] = first_seed;
  j["returns"] = returns;
  j["lengths"] = std::vector<int>(returns.size(), 238);
  j["lap_finished_rate"] = 0.25;
  if (car) {
    std::vector<int> off(returns.size(), 0), wrong(returns.size(), 0), stand(returns.size(), 0);
    for (std::size_t i = 0; i < returns.size(); ++i) {
      if (returns[i] < 500) off[i] = 60;    // lost on the grass
      if (returns[i] < 300) stand[i] = 90;  // and then stuck
      if (returns[i] >= 500 && returns[i] < 750) wrong[i] = 49;  // under the lost-steps count
    }
    j["off_road_steps"] = off;
    j["wrong_way_steps"] = wrong;
    j["standing_steps"] = stand;
    std::vector<int> skipped(returns.size(), 0);
    for (std::size_t i = 0; i < returns.size(); ++i)
      if (returns[i] >= 750 && returns[i] < 900) skipped[i] = 7;  // a cut corner: the lap never ends
    j["skipped_tiles"] = skipped;
  }
  const std::string path = (scratch() / name).string();
  std::ofstream(path) << j.dump(2);
  return path;
}

const BootstrapOptions kBoot{2000, 0.95, 0};

}  // namespace

TEST(Evals, SummaryHasTheClosedFormsAndCountsHowTheLowTracksWereLost) {
  // Sorted: 200 400 700 880 890 900 910 920; the IQM cuts 2 at each end: (700+880+890+900)/4.
  const EvalFile e = load_eval(write_eval("a.json", {900, 200, 880, 910, 400, 890, 920, 700}));
  EXPECT_EQ(e.first_seed, 2'000'000'000u);
  const EvalSummary s = summarise(e, 750, kBoot);
  EXPECT_EQ(s.episodes, 8);
  EXPECT_DOUBLE_EQ(s.mean.point, 725.0);
  EXPECT_DOUBLE_EQ(s.iqm.point, 842.5);
  EXPECT_DOUBLE_EQ(s.median, 885.0);
  EXPECT_NEAR(s.std, std::sqrt(536000.0 / 8), 1e-9);  // population std, as ppo-eval prints
  EXPECT_LT(s.mean.lo, s.mean.point);
  EXPECT_GT(s.mean.hi, s.mean.point);
  EXPECT_LE(s.iqm.lo, s.iqm.point);
  EXPECT_GE(s.iqm.hi, s.iqm.point);
  EXPECT_DOUBLE_EQ(s.lap_rate, 0.25);
  EXPECT_EQ(s.low, 3);
  EXPECT_EQ(s.low_off_road, 2);
  EXPECT_EQ(s.low_standing, 1);
  EXPECT_EQ(s.low_wrong_way, 0);
  EXPECT_EQ(s.skipping, 2);  // 880 and 890
  // Without the CarRacing counts (a MuJoCo task's eval) the breakdown is not recorded.
  const EvalSummary m = summarise(load_eval(write_eval("m.json", {1, 2, 3}, 7, false)), 750, kBoot);
  EXPECT_EQ(m.low, 3);
  EXPECT_EQ(m.low_off_road, -1);
  EXPECT_EQ(m.skipping, -1);
}

TEST(Evals, PairedDifferenceIsOverTheSameTracksAndRefusesOtherTracks) {
  const std::vector<double> a = {900, 200, 880, 910, 400, 890, 920, 700};
  std::vector<double> b = a, c = a;
  for (double& v : b) v += 10;
  c[1] = 900;  // one track mended, the rest equal
  const EvalFile ea = load_eval(write_eval("a.json", a)), eb = load_eval(write_eval("b.json", b));
  const PairedDifference d = paired_difference(ea, eb, kBoot);
  EXPECT_DOUBLE_EQ(d.mean.point, 10.0);
  EXPECT_DOUBLE_EQ(d.mean.lo, 10.0);  // every resample of a constant difference is that constant
  EXPECT_DOUBLE_EQ(d.mean.hi, 10.0);
  EXPECT_EQ(d.b_higher, 8);
  const PairedDifference one = paired_difference(ea, load_eval(write_eval("c.json", c)), kBoot);
  EXPECT_DOUBLE_EQ(one.mean.point, 700.0 / 8);
  EXPECT_EQ(one.b_higher, 1);
  EXPECT_EQ(one.ties, 7);
  EXPECT_DOUBLE_EQ(one.mean.lo, 0.0);  // the resamples that miss the mended track
  try {
    paired_difference(ea, load_eval(write_eval("other.json", b, 1'000'000'000)), kBoot);
    FAIL() << "evaluations on other tracks were paired";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("other.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same tracks"), std::string::npos) << e.what();
  }
}

TEST(Evals, ReportPairsEachFileWithTheBaselinesOrEveryEarlierFile) {
  const std::vector<double> a = {800, 850, 900, 950};
  std::vector<double> b = a, c = a;
  for (double& v : b) v += 20;
  for (double& v : c) v -= 5;
  const EvalFile ea = load_eval(write_eval("a.json", a)), eb = load_eval(write_eval("b.json", b)),
                 ec = load_eval(write_eval("c.json", c));
  const std::string all = evals_report({ea, eb, ec}, {}, 750, kBoot);
  EXPECT_NE(all.find("+20.0 [+20.0, +20.0]"), std::string::npos) << all;  // b - a
  EXPECT_NE(all.find("-5.0 [-5.0, -5.0]"), std::string::npos) << all;    // c - a
  EXPECT_NE(all.find("-25.0 [-25.0, -25.0]"), std::string::npos) << all;  // c - b
  const std::string against = evals_report({eb, ec}, {ea}, 750, kBoot);
  EXPECT_NE(against.find("+20.0"), std::string::npos) << against;
  EXPECT_EQ(against.find("-25.0"), std::string::npos) << against;  // b and c are not compared
  // A baseline among the files is not compared with itself.
  const std::string self = evals_report({ea, eb}, {ea}, 750, kBoot);
  EXPECT_EQ(self.find("+0.0 [+0.0, +0.0]"), std::string::npos) << self;
  const std::string single = evals_report({ea}, {}, 750, kBoot);
  EXPECT_EQ(single.find("Paired"), std::string::npos) << single;
}

TEST(Evals, MalformedFilesAreErrorsNamingTheFileAndTheField) {
  const fs::path d = scratch();
  const auto expect_error = [](const std::string& path, const std::string& needle) {
    try {
      load_eval(path);
      FAIL() << path << " loaded";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  std::ofstream(d / "bad.json") << "{\"returns\": [1, 2";
  expect_error((d / "bad.json").string(), "not JSON");
  std::ofstream(d / "noret.json") << R"({"first_seed": 1, "lengths": [1], "lap_finished_rate": 0})";
  expect_error((d / "noret.json").string(), "'returns'");
  std::ofstream(d / "text.json") << R"({"first_seed": 1, "returns": ["x"], "lengths": [1], "lap_finished_rate": 0})";
  expect_error((d / "text.json").string(), "'returns'");
  std::ofstream(d / "short.json") << R"({"first_seed": 1, "returns": [1, 2], "lengths": [1], "lap_finished_rate": 0})";
  expect_error((d / "short.json").string(), "2 returns but 1 lengths");
}
