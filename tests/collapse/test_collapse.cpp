// Regression tests that detect reward collapse (ctest -L collapse).
//
// Seeded, deterministic PPO runs on Pendulum-v1 (200K agent steps, one thread, evaluation every
// 10K steps on 5 held-out episodes), judged by the study harness's own detector
// (studies/metrics.h). Three kinds:
//   Healthy.*  the default recipe and nonstationary_adam must reach the threshold and not collapse
//   Broken.*   deliberately broken variants must be flagged (collapsed or not learning): proof that
//              the healthy tests can fail
//   Golden.*   one run's curve must reproduce the stored one (tests/data/golden/), so a behaviour
//              change shows even when the score stays fine
//
// Calibration (studies/collapse_calibration.yaml, results/collapse_calibration/runs.csv; the
// same configs, budget and eval schedule as here, 5 seeds each, commit 1855fa0):
//   adam_ppo            peak -199.6 .. -150.3, final -199.6 .. -150.9 (seed std of final ~19)
//   nonstationary_adam  peak -176.1 .. -150.3, final -188.5 .. -150.5 (seed std of final ~14)
//   => detector threshold -400 (margin 200 below the worst peak seen), delta 0.3 of the gain over
//      the floor -1400 (a random policy scores about -1200 .. -1500); and a regression bar on the
//      final score, kFinalBar = -300: 100 below the worst final seen, about 5 seed std.
//   broken_flip_advantage           5/5 not learning (peak <= -1636)
//   broken_no_clip_lr0.01           5/5 not learning (peak <= -974.9)
//   no_truncation_bootstrap at gamma 0.999: 5/5 not learning (peak <= -953.0); its control
//      (gamma 0.999, nothing broken) 5/5 healthy (peak >= -175.9)
//   beta1 0.99 / beta2 0.1 at constant lr 3e-3: 1/5 collapsed, 4/5 not learning; its control
//      (0.99 / 0.99 at the same lr) 3/5 healthy, 2/5 collapse late: a constant 3e-3 is itself near
//      the edge, the beta mismatch pushes every seed over it
//   Not used, because they do not break this task at the default settings (5/5 healthy):
//      no_truncation_bootstrap at gamma 0.99, beta1 0.99 / beta2 0.5 with the linear schedule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "util/file_io.h"
#include "ppo/config.h"
#include "util/csv_table.h"
#include "ppo/trainer.h"
#include "studies/metrics.h"
#include "studies/report.h"

namespace fs = std::filesystem;
using namespace kerb;

namespace {

constexpr long kSteps = 200'000;
constexpr double kFinalBar = -300;

studies::CollapseRule rule() {
  studies::CollapseRule r;
  r.smooth = 3;
  r.final_window = 3;
  r.threshold = -400;
  r.delta = 0.3;
  r.floor = -1400;
  return r;
}

using Sets = std::vector<std::pair<std::string, std::string>>;

std::string command(const Sets& sets, std::uint64_t seed) {
  std::string c = fmt::format("build/ppo/ppo-train --env pendulum --seed {} --steps {} --threads 1 --set eval_every=10000 "
                              "--set eval_episodes=5",
                              seed, kSteps);
  for (const auto& [k, v] : sets) c += " --set " + k + "=" + v;
  return c + " --out runs/collapse-check";
}

ppo::PpoConfig config(const Sets& sets, std::uint64_t seed) {
  ppo::PpoConfig cfg = ppo::defaults_for("pendulum");
  cfg.seed = seed;
  cfg.total_steps = kSteps;
  cfg.threads = 1;
  cfg.eval_every = 10'000;
  cfg.eval_episodes = 5;
  for (const auto& [k, v] : sets) ppo::set_key(cfg, k, v);
  ppo::validate(cfg);
  return cfg;
}

struct Outcome {
  studies::RunCurve curve;
  std::string dir, what;  // `what`: the run, its numbers and how to reproduce it
};

Outcome train(const std::string& name, const Sets& sets, std::uint64_t seed) {
  const std::string dir = (fs::temp_directory_path() / fmt::format("kerb_collapse_{}_s{}", name, seed)).string();
  fs::remove_all(dir);
  ppo::Trainer trainer(config(sets, seed), dir, ppo::RunInfo{command(sets, seed)});
  const int rc = trainer.run(false);
  Outcome o;
  o.dir = dir;
  if (rc != 0 && rc != 3) {
    o.what = fmt::format("{} seed {}: ppo-train returned {}", name, seed, rc);
    return o;
  }
  o.curve = studies::load_run_curve(dir, rule());
  std::string pts;
  for (std::size_t i = 0; i < o.curve.values.size(); ++i)
    pts += fmt::format("{}{:.0f}", i ? " " : "", o.curve.values[i]);
  o.what = fmt::format("run {} seed {}: {}\n  eval curve (every 10K steps): {}\n  reproduce: {}", name, seed,
                       studies::explain(o.curve.metrics, rule()), pts, command(sets, seed));
  return o;
}

void expect_healthy(const std::string& name, const Sets& sets, std::uint64_t seed) {
  const Outcome o = train(name, sets, seed);
  ASSERT_FALSE(o.curve.values.empty()) << o.what;
  EXPECT_EQ(o.curve.metrics.verdict, studies::Verdict::kHealthy) << o.what;
  EXPECT_GE(o.curve.metrics.final, kFinalBar)
      << "final score " << o.curve.metrics.final << " is below the regression bar " << kFinalBar << "\n"
      << o.what;
  fs::remove_all(o.dir);
}

void expect_flagged(const std::string& name, const Sets& sets, std::uint64_t seed) {
  const Outcome o = train(name, sets, seed);
  // No evaluation at all (diverged before the first) is the strongest "not learning".
  if (!o.curve.values.empty()) {
    EXPECT_NE(o.curve.metrics.verdict, studies::Verdict::kHealthy)
        << "the detector did not fire on a deliberately broken run\n" << o.what;
  }
  fs::remove_all(o.dir);
}

}  // namespace

TEST(Healthy, AdamPpoSeed1) { expect_healthy("adam_ppo", {}, 1); }
TEST(Healthy, AdamPpoSeed2) { expect_healthy("adam_ppo", {}, 2); }
TEST(Healthy, AdamPpoSeed3) { expect_healthy("adam_ppo", {}, 3); }
TEST(Healthy, NonstationaryAdamSeed1) { expect_healthy("nonstationary_adam", {{"optimizer", "nonstationary_adam"}}, 1); }
TEST(Healthy, NonstationaryAdamSeed2) { expect_healthy("nonstationary_adam", {{"optimizer", "nonstationary_adam"}}, 2); }
TEST(Healthy, NonstationaryAdamSeed3) { expect_healthy("nonstationary_adam", {{"optimizer", "nonstationary_adam"}}, 3); }

TEST(Broken, FlippedAdvantageIsFlagged) { expect_flagged("flip_advantage", {{"fault", "flip_advantage"}}, 1); }
TEST(Broken, NoClipWithLargeLearningRateIsFlagged) {
  expect_flagged("no_clip_lr0.01", {{"clip", "1000000"}, {"lr", "0.01"}}, 1);
}
TEST(Broken, GaeWithoutTruncationBootstrapIsFlagged) {
  expect_flagged("no_truncation_bootstrap_gamma0.999", {{"gamma", "0.999"}, {"fault", "no_truncation_bootstrap"}}, 1);
}
TEST(Broken, Beta2FarBelowBeta1IsFlagged) {
  expect_flagged("beta2_0.1_below_beta1_0.99",
                 {{"beta1", "0.99"}, {"beta2", "0.1"}, {"lr_schedule", "constant"}, {"lr", "0.003"}}, 1);
}
// The controls of the two variants above: the same settings with nothing broken must be healthy,
// or the variants prove nothing about the breakage.
TEST(Broken, ControlGamma0999IsHealthy) { expect_healthy("control_gamma0.999", {{"gamma", "0.999"}}, 1); }

// The golden curve: adam_ppo seed 1, the run of Healthy.AdamPpoSeed1. Exact to the CSV's 4
// decimals on the machine kind that made it (same compiler and instruction set: float results
// depend on -march=native's FMA and vector width); within a stated tolerance on another build. Regenerate deliberately,
// after a change meant to alter training, with KERB_REGENERATE_GOLDEN=1 ctest -R Golden (tests/data/golden/README.md).
TEST(Golden, AdamPpoSeed1ReproducesTheStoredCurve) {
  const std::string golden = std::string(KERB_GOLDEN_DIR) + "/pendulum_adam_ppo_seed1.csv";
  const std::string build = KERB_BUILD_SIGNATURE;
  const Outcome o = train("golden_adam_ppo", {}, 1);
  ASSERT_FALSE(o.curve.values.empty()) << o.what;
  if (std::getenv("KERB_REGENERATE_GOLDEN")) {
    std::string text = "# build: " + build + "\n# " + command({}, 1) + "\nstep,mean\n";
    const auto ev = util::read_csv_table(o.dir + "/eval.csv");
    for (std::size_t i = 0; i < ev.rows.size(); ++i)
      text += fmt::format("{:.0f},{:.4f}\n", ev.col("step")[i], ev.col("mean")[i]);
    util::write_file_atomic(golden, text);  // then compared like any other run below
  }
  std::ifstream f(golden);
  ASSERT_TRUE(f) << "no golden curve at " << golden << "; make it with KERB_REGENERATE_GOLDEN=1";
  std::string line, stored_build;
  std::vector<std::pair<double, double>> want;
  while (std::getline(f, line)) {
    if (line.rfind("# build: ", 0) == 0) stored_build = line.substr(9);
    if (line.empty() || line[0] == '#' || line.rfind("step", 0) == 0) continue;
    const auto c = line.find(',');
    want.emplace_back(std::stod(line.substr(0, c)), std::stod(line.substr(c + 1)));
  }
  ASSERT_EQ(o.curve.values.size(), want.size()) << o.what;
  // Same build signature: every evaluation to the CSV's 4 decimals. Another instruction set or
  // compiler changes float rounding and the trajectory drifts, so there the stated tolerance is the
  // learning outcome: every step the same, and peak and final (as the detector computes them) within
  // kCrossBuildTolerance of the stored curve's.
  constexpr double kCrossBuildTolerance = 60;  // ~3 seed std of the final score (calibration: ~19)
  const bool same_build = stored_build == build;
  std::vector<double> steps, values;
  for (const auto& [st, v] : want) steps.push_back(st), values.push_back(v);
  const auto stored = studies::curve_metrics(steps, values, rule());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(o.curve.steps[i], want[i].first);
    if (same_build) {
      EXPECT_NEAR(o.curve.values[i], want[i].second, 1e-4)
          << "evaluation " << i << " at step " << want[i].first << " changed: training behaviour is not what it was.\n"
          << "If the change was meant to alter training, regenerate: KERB_REGENERATE_GOLDEN=1 ctest -R Golden\n"
          << o.what;
    }
  }
  if (!same_build) {
    EXPECT_NEAR(o.curve.metrics.peak, stored.peak, kCrossBuildTolerance)
        << "golden made by " << stored_build << ", this build is " << build << "\n" << o.what;
    EXPECT_NEAR(o.curve.metrics.final, stored.final, kCrossBuildTolerance)
        << "golden made by " << stored_build << ", this build is " << build << "\n" << o.what;
  }
  fs::remove_all(o.dir);
}

// The mechanism Dohare et al. name, on the runs themselves: after PPO's non-stationary gradients,
// default Adam (0.9, 0.999) takes steps larger than its learning rate (the quick study measured a
// mean max |step|/lr of 2.25 over 1M steps, results/adam_betas_quick/), while with beta1 = beta2 no
// coordinate can ever move more than lr (|m_hat| <= sqrt(v_hat), shared/spec/policy-collapse.md
// §1.2). 100K steps at the quick study's constant lr 1e-3 separate the two on every update logged.
TEST(Mechanism, DefaultAdamStepsOutgrowTheLearningRateWhereEqualBetasCannot) {
  auto max_step = [](const Sets& sets, std::vector<double>* changes = nullptr) {
    const std::string dir = (fs::temp_directory_path() / "kerb_collapse_mechanism").string();
    fs::remove_all(dir);
    ppo::PpoConfig cfg = config(sets, 1);
    cfg.total_steps = 100'000;
    cfg.lr_schedule = "constant";
    cfg.optimizer = "adam_ppo";
    EXPECT_EQ(ppo::Trainer(cfg, dir, ppo::RunInfo{command(sets, 1)}).run(false), 0);
    const auto t = util::read_csv_table(dir + "/updates.csv");
    const auto steps = t.col("max_step_over_lr");
    if (changes) *changes = t.col("weight_change");
    fs::remove_all(dir);
    return *std::max_element(steps.begin(), steps.end());
  };
  std::vector<double> change_default, change_equal;
  const double standard = max_step({{"beta1", "0.9"}, {"beta2", "0.999"}}, &change_default);
  const double equal = max_step({{"beta1", "0.99"}, {"beta2", "0.99"}}, &change_equal);
  EXPECT_GT(standard, 1.5) << "default Adam's largest step stayed within 1.5 lr: the bias corrections or the "
                              "betas no longer reach the optimizer";
  // The change is measured on the float32 parameters it moved, so it carries their rounding: one ulp
  // of a weight near 1 is 1.2e-4 of lr 1e-3 (Dohare's lr 1e-4 on Ant reads 1.00017 on its first update).
  EXPECT_LE(equal, 1.0 + 1e-3) << "beta1 = beta2 took a step larger than lr, which its update rule cannot";
  ASSERT_FALSE(change_default.empty());
  EXPECT_GT(*std::max_element(change_default.begin(), change_default.end()), 0.0);  // the diagnostic is logged
}
