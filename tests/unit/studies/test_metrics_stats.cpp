// Collapse metrics on synthetic curves with known answers, and the seed statistics against
// closed forms and a known distribution.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "studies/metrics.h"
#include "studies/stats.h"

using namespace kerb::studies;

namespace {

std::vector<double> steps_for(std::size_t n) {
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = 50'000.0 * double(i + 1);
  return s;
}

CollapseRule rule(double threshold, double floor = 0) {
  CollapseRule r;
  r.threshold = threshold;
  r.floor = floor;
  return r;
}

}  // namespace

TEST(Metrics, TrailingMean) {
  const auto s = trailing_mean({1, 2, 3, 4}, 2);
  EXPECT_EQ(s, (std::vector<double>{1, 1.5, 2.5, 3.5}));
}

TEST(Metrics, HandComputedDrawdownAucAndCvar) {
  CollapseRule r = rule(5);
  r.smooth = 1;
  r.final_window = 1;
  r.cvar_alpha = 0.4;  // 2 of 5 points
  const auto m = curve_metrics({0, 1, 2, 3, 4}, {0, 10, 5, 20, 0}, r);
  EXPECT_DOUBLE_EQ(m.peak, 20);
  EXPECT_DOUBLE_EQ(m.time_of_peak, 3);
  EXPECT_DOUBLE_EQ(m.final, 0);
  EXPECT_DOUBLE_EQ(m.auc, 35.0 / 4);  // trapezoids 5 + 7.5 + 12.5 + 10 over 4 steps
  EXPECT_DOUBLE_EQ(m.drop_from_peak, 20);
  EXPECT_DOUBLE_EQ(m.rel_drop, 1);
  EXPECT_DOUBLE_EQ(m.max_drawdown, 20);     // drawdowns 0 0 5 0 20
  EXPECT_DOUBLE_EQ(m.cvar_drawdown, 12.5);  // mean of the worst two
  EXPECT_EQ(m.verdict, Verdict::kCollapsed);
}

TEST(Metrics, FlatCurveIsHealthyWithNoDrawdown) {
  const auto m = curve_metrics(steps_for(20), std::vector<double>(20, 500), rule(400));
  EXPECT_DOUBLE_EQ(m.peak, 500);
  EXPECT_DOUBLE_EQ(m.final, 500);
  EXPECT_DOUBLE_EQ(m.auc, 500);
  EXPECT_DOUBLE_EQ(m.max_drawdown, 0);
  EXPECT_EQ(m.verdict, Verdict::kHealthy);
}

TEST(Metrics, PlateauBelowThresholdIsNotLearning) {
  const auto m = curve_metrics(steps_for(20), std::vector<double>(20, 100), rule(400));
  EXPECT_EQ(m.verdict, Verdict::kNotLearning);
  EXPECT_NE(explain(m, rule(400)).find("never reached the threshold 400"), std::string::npos);
}

TEST(Metrics, RisingCurvePeaksAtTheEnd) {
  std::vector<double> v(10);
  for (int i = 0; i < 10; ++i) v[i] = 100.0 * i;  // 0 .. 900
  const auto steps = steps_for(10);
  const auto m = curve_metrics(steps, v, rule(500));
  EXPECT_DOUBLE_EQ(m.peak, 800);  // trailing mean of 700, 800, 900
  EXPECT_DOUBLE_EQ(m.time_of_peak, steps.back());
  EXPECT_DOUBLE_EQ(m.final, 800);
  EXPECT_DOUBLE_EQ(m.auc, 450);
  EXPECT_DOUBLE_EQ(m.drop_from_peak, 0);
  EXPECT_EQ(m.verdict, Verdict::kHealthy);
}

TEST(Metrics, SuddenCollapseIsFlaggedAndExplained) {
  std::vector<double> v;
  for (int i = 0; i < 10; ++i) v.push_back(80.0 * (i + 1));  // up to 800
  for (int i = 0; i < 6; ++i) v.push_back(100);              // and it falls
  const auto r = rule(500);
  const auto m = curve_metrics(steps_for(v.size()), v, r);
  EXPECT_DOUBLE_EQ(m.peak, 720);  // (640 + 720 + 800) / 3
  EXPECT_DOUBLE_EQ(m.final, 100);
  EXPECT_DOUBLE_EQ(m.drop_from_peak, 620);
  EXPECT_DOUBLE_EQ(m.max_drawdown, 620);
  EXPECT_EQ(m.verdict, Verdict::kCollapsed);
  EXPECT_NE(explain(m, r).find("collapsed: final mean 100.0"), std::string::npos);
}

TEST(Metrics, SlowDeclineBeyondDeltaIsCollapse) {
  std::vector<double> v;
  for (int i = 0; i < 5; ++i) v.push_back(800);
  for (int i = 0; i < 15; ++i) v.push_back(800 - 30.0 * (i + 1));  // ends at 350
  const auto m = curve_metrics(steps_for(v.size()), v, rule(500));
  EXPECT_EQ(m.verdict, Verdict::kCollapsed);  // 380 < 800 - 0.3 * 800
  // A decline within delta is not.
  std::vector<double> w(20, 800);
  for (int i = 10; i < 20; ++i) w[i] = 800 - 15.0 * (i - 9);  // ends at 650 > 560
  EXPECT_EQ(curve_metrics(steps_for(w.size()), w, rule(500)).verdict, Verdict::kHealthy);
}

TEST(Metrics, NoisyButHealthyCurveIsNotCollapse) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 60);
  std::vector<double> v;
  for (int i = 0; i < 40; ++i) v.push_back(std::min(1.0, i / 10.0) * 800 + noise(rng));
  const auto m = curve_metrics(steps_for(v.size()), v, rule(500));
  EXPECT_EQ(m.verdict, Verdict::kHealthy) << explain(m, rule(500));
  EXPECT_GT(m.max_drawdown, 0);
}

TEST(Metrics, NegativeReturnsUseTheFloor) {
  // Pendulum-like: learns from -1400 to -150, falls back to -900.
  std::vector<double> v{-1400, -900, -400, -150, -150, -150, -150, -900, -900, -900};
  const auto r = rule(-400, -1400);
  const auto m = curve_metrics(steps_for(v.size()), v, r);
  EXPECT_DOUBLE_EQ(m.peak, -150);
  EXPECT_NEAR(m.rel_drop, 750.0 / 1250.0, 1e-12);
  EXPECT_EQ(m.verdict, Verdict::kCollapsed);
}

TEST(Metrics, BadInputIsAnErrorNamingTheProblem) {
  EXPECT_THROW(curve_metrics({}, {}, rule(1)), std::invalid_argument);
  EXPECT_THROW(curve_metrics({1, 1}, {0, 0}, rule(1)), std::invalid_argument);
  EXPECT_THROW(curve_metrics({1, 2}, {0, NAN}, rule(1)), std::invalid_argument);
  CollapseRule r = rule(1);
  r.delta = 1.5;
  try {
    curve_metrics({1}, {0}, r);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'delta'"), std::string::npos);
  }
}

TEST(Stats, IqmTrimsAQuarterEachEnd) {
  EXPECT_DOUBLE_EQ(iqm({1, 2, 3, 4, 5, 6, 7, 8}), 4.5);
  EXPECT_DOUBLE_EQ(iqm({100, 1, 2, 3}), 2.5);
  EXPECT_DOUBLE_EQ(iqm({7}), 7);
  EXPECT_DOUBLE_EQ(iqm({1, 2, 3, 4, 1000}), 3);  // floor(5/4) = 1 cut each end
}

TEST(Stats, NormalQuantile) { EXPECT_NEAR(normal_quantile_two_sided(0.95), 1.959964, 1e-6); }

TEST(Stats, WilsonMatchesPublishedValues) {
  const auto a = wilson_ci(0, 10);
  EXPECT_NEAR(a.lo, 0, 1e-12);
  EXPECT_NEAR(a.hi, 0.2775, 1e-4);
  const auto b = wilson_ci(5, 10);
  EXPECT_NEAR(b.lo, 0.2366, 1e-4);
  EXPECT_NEAR(b.hi, 0.7634, 1e-4);
  EXPECT_THROW(wilson_ci(3, 2), std::invalid_argument);
}

TEST(Stats, ProbabilityOfImprovementCountsTiesAsHalf) {
  EXPECT_DOUBLE_EQ(prob_improvement({1, 2, 3}, {0, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(prob_improvement({1, 2, 3}, {1, 2, 3}), 0.5);
  EXPECT_DOUBLE_EQ(prob_improvement({1, 2}, {2, 3}), 0.125);
  const auto ci = prob_improvement_ci({5, 6, 7, 8}, {1, 2, 3, 4}, {2000, 0.95, 1});
  EXPECT_DOUBLE_EQ(ci.point, 1.0);
  EXPECT_LE(ci.lo, 1.0);
}

TEST(Stats, BootstrapIntervalOfTheMeanHasTheNormalWidth) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0, 1);
  std::vector<double> x(400);
  for (auto& v : x) v = n01(rng);
  const auto iv = bootstrap_ci(x, [](const std::vector<double>& s) { return mean(s); }, {4000, 0.95, 2});
  const double half = (iv.hi - iv.lo) / 2, expected = 1.959964 / std::sqrt(400.0);
  EXPECT_NEAR(half, expected, 0.15 * expected);
  EXPECT_LT(iv.lo, iv.point);
  EXPECT_GT(iv.hi, iv.point);
}

TEST(Stats, BootstrapCoverageIsNearNominal) {
  // 300 experiments of 30 draws from N(5, 2): the 95% interval of the mean should contain 5 in
  // about 95% of them (the percentile bootstrap under-covers a little at n = 30).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> d(5, 2);
  int covered = 0;
  for (int e = 0; e < 300; ++e) {
    std::vector<double> x(30);
    for (auto& v : x) v = d(rng);
    const auto iv = bootstrap_ci(x, [](const std::vector<double>& s) { return mean(s); }, {1000, 0.95, std::uint64_t(e)});
    covered += iv.lo <= 5 && 5 <= iv.hi;
  }
  EXPECT_GE(covered, int(0.88 * 300));
  EXPECT_LE(covered, int(0.99 * 300));
}

TEST(Stats, BootstrapIsDeterministicForASeed) {
  const std::vector<double> x{1, 5, 2, 8, 3};
  auto f = [](const std::vector<double>& s) { return iqm(s); };
  const auto a = bootstrap_ci(x, f, {1000, 0.95, 9}), b = bootstrap_ci(x, f, {1000, 0.95, 9});
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
}
