// An ensemble of policies drives with the average (or the median, or the nearest to the average) of its
// members' deterministic env actions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "ppo/config.h"
#include "ppo/evaluate.h"

using namespace kerb::ppo;
namespace fs = std::filesystem;

namespace {
Policy pendulum_policy(std::uint64_t seed) {
  PpoConfig c = defaults_for("pendulum");
  c.seed = seed;
  return make_policy(c);
}

// The first action of a trace CSV (Pendulum: step,a0,reward,...).
double first_action(const fs::path& csv) {
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  const auto a = row.find(',') + 1;
  return std::stod(row.substr(a, row.find(',', a) - a));
}

// The first action of one policy driving alone on reset seed 7, read from the trace it writes.
double first_action_alone(const Policy& p, const PpoConfig& c, const fs::path& csv) {
  evaluate(*p.model, c, 1, 7, "", false, 0, nullptr, csv.string());
  return first_action(csv);
}
}  // namespace

TEST(Ensemble, OneMemberOrTwoOfTheSameDriveAsThatPolicy) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1);
  const EvalResult alone = evaluate(*p.model, c, 3, 7);
  EXPECT_EQ(evaluate_ensemble({&p}, c, 3, 7).returns, alone.returns);
  EXPECT_EQ(evaluate_ensemble({&p, &p}, c, 3, 7).returns, alone.returns);  // (a + a) / 2 is a, exactly
}

TEST(Ensemble, ItsActionIsTheMeanOfTheMembersActions) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1), q = pendulum_policy(2);
  const fs::path dir = fs::temp_directory_path() / "kerb_ensemble_test";
  fs::create_directories(dir);
  // The first observation is the same for all three (one reset seed); after it they part.
  const double a = first_action_alone(p, c, dir / "p.csv"), b = first_action_alone(q, c, dir / "q.csv");
  const EvalResult both = evaluate_ensemble({&p, &q}, c, 1, 7, "", (dir / "pq.csv").string());
  ASSERT_NE(a, b);
  EXPECT_NEAR(first_action(dir / "pq.csv"), (a + b) / 2, 1e-6);
  EXPECT_NE(both.returns, evaluate(*p.model, c, 1, 7).returns);
  fs::remove_all(dir);
}

TEST(Ensemble, TheMedianRuleTakesTheMiddleMembersAction) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1), q = pendulum_policy(2), r = pendulum_policy(3);
  const fs::path dir = fs::temp_directory_path() / "kerb_ensemble_median_test";
  fs::create_directories(dir);
  double first[3] = {first_action_alone(p, c, dir / "p.csv"), first_action_alone(q, c, dir / "q.csv"),
                     first_action_alone(r, c, dir / "r.csv")};
  evaluate_ensemble({&p, &q, &r}, c, 1, 7, "", (dir / "median.csv").string(), EnsembleRule::kMedian);
  evaluate_ensemble({&p, &q, &r}, c, 1, 7, "", (dir / "mean.csv").string(), EnsembleRule::kMean);
  std::sort(first, first + 3);
  ASSERT_LT(first[0], first[1]);
  ASSERT_LT(first[1], first[2]);
  EXPECT_NEAR(first_action(dir / "median.csv"), first[1], 1e-6);
  EXPECT_NEAR(first_action(dir / "mean.csv"), (first[0] + first[1] + first[2]) / 3, 1e-6);
  // Two members: the median of an even count is the mean of the middle two, here the mean.
  EXPECT_EQ(evaluate_ensemble({&p, &q}, c, 2, 7, "", "", EnsembleRule::kMedian).returns,
            evaluate_ensemble({&p, &q}, c, 2, 7).returns);
  fs::remove_all(dir);
  EXPECT_EQ(parse_ensemble_rule("median"), EnsembleRule::kMedian);
  try {
    parse_ensemble_rule("mode");
    FAIL() << "an unknown rule was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use mean, median, nearest or value"), std::string::npos) << e.what();
  }
}

TEST(Ensemble, TheNearestRuleTakesTheActionNearestTheMembersMean) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1), q = pendulum_policy(2), r = pendulum_policy(3);
  const fs::path dir = fs::temp_directory_path() / "kerb_ensemble_nearest_test";
  fs::create_directories(dir);
  const double first[3] = {first_action_alone(p, c, dir / "p.csv"), first_action_alone(q, c, dir / "q.csv"),
                           first_action_alone(r, c, dir / "r.csv")};
  const double mean = (first[0] + first[1] + first[2]) / 3;
  const double nearest = *std::min_element(first, first + 3, [&](double x, double y) {
    return std::abs(x - mean) < std::abs(y - mean);
  });
  evaluate_ensemble({&p, &q, &r}, c, 1, 7, "", (dir / "nearest.csv").string(), EnsembleRule::kNearest);
  ASSERT_GT(std::abs(nearest - mean), 1e-4);  // the rule is not the mean here
  EXPECT_NEAR(first_action(dir / "nearest.csv"), nearest, 1e-6);
  // Two members are equally near their mean: the first drives, as it would alone.
  EXPECT_EQ(evaluate_ensemble({&q, &p}, c, 2, 7, "", "", EnsembleRule::kNearest).returns,
            evaluate(*q.model, c, 2, 7).returns);
  EXPECT_EQ(parse_ensemble_rule("nearest"), EnsembleRule::kNearest);
  fs::remove_all(dir);
}

namespace {
// A policy's value of the observation reset seed 7 gives (the first every episode on seed 7 sees).
double first_value(const Policy& p, const PpoConfig& c) {
  auto e = make_env(c, true);
  std::vector<std::uint8_t> obs(e->spec().obs_bytes());
  e->reset(7, obs.data());
  p.model->load_obs(obs.data(), 1);
  p.model->forward(false);
  return p.model->values()(0, 0);
}
}  // namespace

TEST(Ensemble, TheValueRuleLetsTheMemberOfHighestValueDrive) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1), q = pendulum_policy(2);
  const fs::path dir = fs::temp_directory_path() / "kerb_ensemble_value_test";
  fs::create_directories(dir);
  const double vp = first_value(p, c), vq = first_value(q, c);
  ASSERT_GT(vp, vq);  // so q starts and p's value beats it at the first observation
  const double a = first_action_alone(p, c, dir / "p.csv"), b = first_action_alone(q, c, dir / "q.csv");
  ASSERT_NE(a, b);
  EnsembleChoice choice(EnsembleRule::kValue);
  choice.value_scales = {1.0, 1.0};
  EnsembleDrivers drivers;
  evaluate_ensemble({&q, &p}, c, 1, 7, "", (dir / "value.csv").string(), choice, &drivers);
  EXPECT_NEAR(first_action(dir / "value.csv"), a, 1e-6);  // p took over on the first step
  ASSERT_EQ(drivers.steps.size(), 2u);
  EXPECT_EQ(drivers.steps[0] + drivers.steps[1], 200);  // Pendulum's 200 steps, each driven by one member
  EXPECT_GE(drivers.changes, 1);
  // A margin above the difference: q keeps the first step.
  choice.value_margin = 2 * (vp - vq);
  evaluate_ensemble({&q, &p}, c, 1, 7, "", (dir / "margin.csv").string(), choice);
  EXPECT_NEAR(first_action(dir / "margin.csv"), b, 1e-6);
  // The scales weigh the values: p's scaled to nearly nothing no longer beats q's by the margin.
  choice.value_margin = 0.5 * (vp - vq);
  choice.value_scales = {1.0, 0.5 * (vq + choice.value_margin) / vp};
  ASSERT_GT(vq + choice.value_margin, 0);  // so a positive scale can bring p's value under it
  evaluate_ensemble({&q, &p}, c, 1, 7, "", (dir / "scaled.csv").string(), choice);
  EXPECT_NEAR(first_action(dir / "scaled.csv"), b, 1e-6);
  // Offsets move a member's level: p's lifted by its whole lead, q keeps the first step.
  choice.value_scales = {1.0, 1.0};
  choice.value_margin = 0;
  choice.value_offsets = {0.0, 2 * (vp - vq)};
  evaluate_ensemble({&q, &p}, c, 1, 7, "", (dir / "offset.csv").string(), choice);
  EXPECT_NEAR(first_action(dir / "offset.csv"), b, 1e-6);
  choice.value_offsets.clear();
  // A margin no value difference reaches: the first member drives the whole way, as alone.
  choice.value_margin = 1e30;
  EXPECT_EQ(evaluate_ensemble({&q, &p}, c, 2, 7, "", "", choice, &drivers).returns, evaluate(*q.model, c, 2, 7).returns);
  EXPECT_EQ(drivers.steps[1], 0);
  EXPECT_EQ(drivers.changes, 0);
  EXPECT_EQ(parse_ensemble_rule("value"), EnsembleRule::kValue);
  fs::remove_all(dir);
}

TEST(Ensemble, TheValueRuleRefusesMissingOrBadScales) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1), q = pendulum_policy(2);
  EnsembleChoice choice(EnsembleRule::kValue);
  try {
    evaluate_ensemble({&p, &q}, c, 1, 7, "", "", choice);
    FAIL() << "the value rule ran without scales";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--fit-value-scale"), std::string::npos) << e.what();
  }
  choice.value_scales = {1.0, 0.0};
  EXPECT_THROW(evaluate_ensemble({&p, &q}, c, 1, 7, "", "", choice), std::invalid_argument);
  choice.value_scales = {1.0, std::nan("")};
  EXPECT_THROW(evaluate_ensemble({&p, &q}, c, 1, 7, "", "", choice), std::invalid_argument);
  choice.value_scales = {1.0, 1.0};
  choice.value_margin = -1;
  EXPECT_THROW(evaluate_ensemble({&p, &q}, c, 1, 7, "", "", choice), std::invalid_argument);
  choice.value_margin = 0;
  choice.value_offsets = {1.0};  // one per member, or none
  EXPECT_THROW(evaluate_ensemble({&p, &q}, c, 1, 7, "", "", choice), std::invalid_argument);
}

TEST(Ensemble, EvaluationFitsTheValueScaleWithoutChangingTheDriving) {
  const PpoConfig c = defaults_for("pendulum");
  const Policy p = pendulum_policy(1);
  ValueScale scale;
  const EvalResult fitted = evaluate(*p.model, c, 2, 7, "", false, 0, nullptr, "", &scale);
  EXPECT_EQ(fitted.returns, evaluate(*p.model, c, 2, 7).returns);
  EXPECT_TRUE(std::isfinite(scale.scale));
  EXPECT_NE(scale.scale, 0.0);
  EXPECT_TRUE(std::isfinite(scale.mean_value));
  EXPECT_THROW(evaluate(*p.model, c, 2, 7, "", true, 0, nullptr, "", &scale), std::invalid_argument);
}

TEST(Ensemble, MembersMustShareTheEnvAndItsObservation) {
  PpoConfig a = defaults_for("carracing"), b = a;
  EXPECT_NO_THROW(check_ensemble({a, b}, {"run1", "run2"}));
  b.lr = 1e-3;  // training settings may differ
  EXPECT_NO_THROW(check_ensemble({a, b}, {"run1", "run2"}));
  b.frame_stack = 2;
  try {
    check_ensemble({a, b}, {"run1", "run2"});
    FAIL() << "members with different frame stacks were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'run2' has frame_stack 2"), std::string::npos) << e.what();
  }
  b = a;
  b.indicator_bar = true;  // the same frames, drawn with the bar: another observation
  EXPECT_THROW(check_ensemble({a, b}, {"run1", "run2"}), std::invalid_argument);
  const PpoConfig discrete = defaults_for("carracing", false);
  const Policy d = make_policy(discrete);
  EXPECT_THROW(evaluate_ensemble({&d, &d}, discrete, 1, 7), std::invalid_argument);
}
