// study tune's engine, apart from PPO: the unit-box mapping, each named NLopt algorithm (and
// random search) on a smooth test function, resume from trials.csv, and bad tuning files.
#include <gtest/gtest.h>

#include "yaml_errors.h"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "util/file_io.h"
#include "ppo/config.h"
#include "studies/tune.h"

namespace fs = std::filesystem;
using namespace kerb::studies;

namespace {

std::vector<Param> box() {
  return {{"lr", 1e-4, 1e-2, Scale::kLog, false}, {"clip", 0.1, 0.4, Scale::kLinear, false}};
}

// A smooth bowl with its top at lr = 1e-3 (u = 0.5) and clip = 0.16 (u = 0.2): maximised.
double bowl(const std::vector<double>& v) {
  const double a = (std::log10(v[0]) + 3) / 2, b = (v[1] - 0.16) / 0.3;
  return -(a * a + b * b);
}

const char* kTune = R"(name: t
base: {env: pendulum}
search:
  lr: {min: 1e-4, max: 3e-3, scale: log}
  beta2: {min: 0.9, max: 0.9999, scale: log1m}
  clip: {min: 0.1, max: 0.4}
algorithm: LN_SBPLX
max_evals: 12
seeds: [1, 2]
fresh_seeds: [101, 102]
budget: 4096
collapse: {threshold: -1300, floor: -1500}
)";

std::string error_of(const std::string& text) {
  return kerb::test::yaml_error([](const std::string& t, const std::string& p) { return parse_tune(t, p); }, text);
}
std::string with(const std::string& from, const std::string& to) { return kerb::test::replaced(kTune, from, to); }

}  // namespace

TEST(TuneMapping, RoundTripsOnEveryScale) {
  for (const Param& p : {Param{"a", 1e-5, 1e-2, Scale::kLog, false}, Param{"b", 0.9, 0.9999, Scale::kLog1m, false},
                         Param{"c", -2, 3, Scale::kLinear, false}})
    for (double u : {0.0, 0.1, 0.5, 0.77, 1.0}) EXPECT_NEAR(to_unit(p, from_unit(p, u)), u, 1e-12) << p.key;
  EXPECT_NEAR(from_unit({"lr", 1e-4, 1e-2, Scale::kLog, false}, 0.5), 1e-3, 1e-15);  // geometric mean
  EXPECT_NEAR(from_unit({"b", 0.9, 0.999, Scale::kLog1m, false}, 0.5), 0.99, 1e-12);  // 1 - sqrt(0.1 * 0.001)
  EXPECT_DOUBLE_EQ(from_unit({"n", 1, 10, Scale::kLinear, true}, 0.52), 6.0);         // integers round
  EXPECT_DOUBLE_EQ(from_unit({"c", 0, 1, Scale::kLinear, false}, 7), 1.0);             // bounds enforced
  EXPECT_DOUBLE_EQ(to_unit({"c", 0, 1, Scale::kLinear, false}, -3), 0.0);
}

TEST(TuneSearch, EveryNamedAlgorithmFindsTheTopOfASmoothBowl) {
  for (const std::string alg : {"LN_SBPLX", "LN_NELDERMEAD", "LN_BOBYQA", "LN_COBYLA", "GN_DIRECT_L", "GN_CRS2_LM",
                                "GN_ISRES", "GN_ESCH", "random"}) {
    SearchOptions o{alg, alg[0] == 'L' ? 150 : 600, 0, 0.2, 7, {0.7, 0.6}};
    int calls = 0;
    const auto trials = search(
        box(), o,
        [&](const std::vector<double>& v, int, std::vector<double>& s) {
          ++calls;
          s = {bowl(v)};
          return bowl(v);
        },
        {}, [](const Trial&) {});
    ASSERT_FALSE(trials.empty()) << alg;
    EXPECT_LE(int(trials.size()), o.max_evals + 1) << alg;
    EXPECT_EQ(calls, int(trials.size())) << alg;
    double best = -1e9;
    std::vector<double> at;
    for (const auto& t : trials)
      if (t.objective > best) best = t.objective, at = t.unit;
    // Local methods converge; global ones and random search get close in 600 evaluations.
    const double tol = alg[0] == 'L' ? 1e-3 : 0.02;
    EXPECT_GT(best, -tol) << alg << " best " << best << " at u = (" << at[0] << ", " << at[1] << ")";
  }
}

TEST(TuneSearch, ResumesFromTrialsCsvWithoutReevaluating) {
  const fs::path dir = fs::temp_directory_path() / ("kerb_tune_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string csv = (dir / "trials.csv").string();
  const auto params = box();
  const std::vector<std::uint64_t> seeds{1};
  auto run = [&](int max_evals, int& calls) {
    std::vector<Trial> all;
    const auto cache = read_trials_csv(csv, params);
    search(params, {"LN_SBPLX", max_evals, 0, 0.25, 3, {0.9, 0.9}},
           [&](const std::vector<double>& v, int, std::vector<double>& s) {
             ++calls;
             s = {bowl(v)};
             return bowl(v);
           },
           cache,
           [&](const Trial& t) {
             all.push_back(t);
             kerb::util::write_file_atomic(csv, trials_csv(params, seeds, all));
           });
    return all;
  };
  int first_calls = 0, second_calls = 0;
  const auto a = run(10, first_calls);
  const auto b = run(25, second_calls);
  EXPECT_EQ(first_calls, 10);
  EXPECT_EQ(second_calls, 15);  // the first 10 points came from trials.csv
  ASSERT_EQ(b.size(), 25u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(b[i].cached);
    EXPECT_EQ(b[i].unit, a[i].unit);
    EXPECT_EQ(b[i].objective, a[i].objective);
  }
  // Changed search parameters are not mixed with old trials.
  auto other = params;
  other[1].key = "entropy_coef";
  EXPECT_THROW(read_trials_csv(csv, other), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(TuneFile, ParsesAndRejectsBadFilesWithClearErrors) {
  const TuneSpec t = parse_tune(kTune, "t.yaml");
  ASSERT_EQ(t.params.size(), 3u);
  EXPECT_EQ(t.params[1].scale, Scale::kLog1m);
  EXPECT_EQ(t.params[2].scale, Scale::kLinear);
  EXPECT_EQ(t.fresh_seeds.size(), 2u);
  EXPECT_NE(error_of(with("LN_SBPLX", "LN_SUBPLEX")).find("unknown algorithm 'LN_SUBPLEX'"), std::string::npos);
  EXPECT_NE(error_of(with("LN_SBPLX", "LD_LBFGS")).find("needs gradients"), std::string::npos);
  EXPECT_NE(error_of(with("{min: 0.1, max: 0.4}", "{min: 0.4, max: 0.1}")).find("min < max"), std::string::npos);
  EXPECT_NE(error_of(with("{min: 1e-4, max: 3e-3, scale: log}", "{min: 0, max: 3e-3, scale: log}")).find("min > 0"),
            std::string::npos);
  EXPECT_NE(error_of(with("max: 0.9999, scale: log1m", "max: 1, scale: log1m")).find("max < 1"), std::string::npos);
  EXPECT_NE(error_of(with("  clip: {", "  clipp: {")).find("did you mean 'clip'"), std::string::npos);
  EXPECT_NE(error_of(with("  clip: {min: 0.1, max: 0.4}", "  optimizer: {min: 0.1, max: 0.4}")).find("only numeric"),
            std::string::npos);
  EXPECT_NE(error_of(with("  clip: {min: 0.1, max: 0.4}", "  seed: {min: 1, max: 4}")).find("set by the study"),
            std::string::npos);
  EXPECT_NE(error_of(with("fresh_seeds: [101, 102]", "fresh_seeds: [2, 102]")).find("also a tuning seed"),
            std::string::npos);
  EXPECT_NE(error_of(with("{min: 0.9, max: 0.9999", "{min: 0.9, max: 0.9999, step: 2")).find("unknown field 'step'"),
            std::string::npos);
  EXPECT_NE(error_of(with("base: {env: pendulum}", "base: {env: pendulum}\ngrid: {lr: [0.001, 0.002]}")).find("drop 'grid'"),
            std::string::npos);
  EXPECT_NE(error_of(with("scale: log}", "scale: logarithmic}")).find("linear, log or log1m"), std::string::npos);
}

TEST(TuneFile, ShippedTuningFilesParse) {
  for (const char* name : {"tune_ppo", "tune_ppo_random", "tune_carracing"}) {
    const TuneSpec t = load_tune(name);
    EXPECT_GE(t.params.size(), 4u) << name;
    EXPECT_FALSE(t.fresh_seeds.empty()) << name;
  }
}

// run_tune end to end on tiny Pendulum runs: trials.csv, plots, the fresh-seed comparison, and a
// best.yaml that ppo-train's config reader takes, with each tuned key once.
TEST(TuneRun, WritesTrialsAndABestYamlPpoTrainAccepts) {
  const fs::path dir = fs::temp_directory_path() / ("kerb_tune_run_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text = std::string(R"(name: tiny_tune
base: {env: pendulum, num_envs: 2, rollout_steps: 256, epochs: 1, minibatches: 2, beta1: 0.9}
search:
  lr: {min: 1e-4, max: 1e-2, scale: log}
  beta1: {min: 0.8, max: 0.99, scale: log1m}
algorithm: LN_SBPLX
max_evals: 3
seeds: [1]
fresh_seeds: [9]
budget: 2048
eval: {every: 1024, episodes: 1}
workers: 1
threads: 1
collapse: {threshold: -1300, floor: -1500}
bootstrap: {reps: 200}
out: )") + (dir / "out").string() + "\n";
  kerb::util::write_file_atomic((dir / "t.yaml").string(), text);
  std::ostringstream log;
  ASSERT_EQ(run_tune(load_tune((dir / "t.yaml").string()), KERB_PPO_TRAIN_BIN, log), 0) << log.str();
  const auto trials = read_trials_csv((dir / "out/trials.csv").string(), load_tune((dir / "t.yaml").string()).params);
  EXPECT_EQ(trials.size(), 3u);
  for (const char* f : {"best.yaml", "tune.md", "objective.png", "param_lr.png", "final/summary.md"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const std::string best = kerb::util::read_file((dir / "out/best.yaml").string());
  EXPECT_EQ(best.find("beta1:"), best.rfind("beta1:")) << best;  // the tuned value replaces the base's
  kerb::ppo::PpoConfig cfg = kerb::ppo::defaults_for("pendulum");
  EXPECT_NO_THROW(kerb::ppo::apply_yaml_file(cfg, (dir / "out/best.yaml").string()));
  EXPECT_NE(log.str().find("fresh seeds"), std::string::npos);
  fs::remove_all(dir);
}
