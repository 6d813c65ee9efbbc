// SGD and RMSprop against hand-computed steps; clipping; schedules.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "optim/clip.h"
#include "optim/schedule.h"
#include "optim/sgd.h"

using namespace kerb::optim;

TEST(Sgd, PlainAndMomentumAndNesterov) {
  {
    Sgd s(1, SgdConfig{0.1});
    std::vector<float> p = {1};
    s.step(p, std::vector<float>{2});
    EXPECT_FLOAT_EQ(p[0], 0.8f);
  }
  {
    SgdConfig c{0.1, 0.9};
    Sgd s(1, c);
    std::vector<float> p = {1};
    s.step(p, std::vector<float>{2});  // buf = 2
    s.step(p, std::vector<float>{1});  // buf = 0.9*2 + 1 = 2.8
    EXPECT_NEAR(p[0], 1 - 0.1 * 2 - 0.1 * 2.8, 1e-6);
  }
  {
    SgdConfig c{0.1, 0.9, 0, true};
    Sgd s(1, c);
    std::vector<float> p = {1};
    s.step(p, std::vector<float>{2});  // buf 2, g = 2 + 1.8
    s.step(p, std::vector<float>{1});  // buf 2.8, g = 1 + 2.52
    EXPECT_NEAR(p[0], 1 - 0.1 * 3.8 - 0.1 * 3.52, 1e-6);
  }
  {
    SgdConfig c{0.1};
    c.weight_decay = 0.5;
    Sgd s(1, c);
    std::vector<float> p = {2};
    s.step(p, std::vector<float>{1});  // g = 1 + 0.5*2
    EXPECT_FLOAT_EQ(p[0], 1.8f);
  }
  SgdConfig bad{0.1, 0.0, 0.0, true};
  EXPECT_THROW(Sgd(1, bad), std::invalid_argument);
}

// step() measures every coordinate's change, whatever the buffer's length (its partial sums run over
// lanes of 8: 19 coordinates leave a remainder of 3).
TEST(StepDiagnostics, MeasureTheChangeOfEveryCoordinate) {
  constexpr int n = 19;
  const double lr = 0.5;
  Sgd s(n, SgdConfig{lr});
  std::vector<float> p(n, 0.f), g(n);
  double sq = 0, max = 0;
  int over = 0;
  for (int i = 0; i < n; ++i) {
    g[i] = (i % 2 ? -0.25f : 0.25f) * static_cast<float>(i);  // the largest, |g| = 4.5, is the last
    const double step = std::fabs(double(-static_cast<float>(lr) * g[i]));
    sq += step * step, max = std::max(max, step), over += step > lr;
  }
  const StepDiagnostics d = s.step(p, g);
  EXPECT_DOUBLE_EQ(d.update_norm, std::sqrt(sq));
  EXPECT_DOUBLE_EQ(d.max_step_over_lr, max / lr);
  EXPECT_DOUBLE_EQ(d.max_step_over_lr, 4.5);
  EXPECT_DOUBLE_EQ(d.frac_step_exceeds_lr, static_cast<double>(over) / n);
  EXPECT_EQ(over, 14);  // |g| > 1: i = 5 .. 18
  double g2 = 0;
  for (float x : g) g2 += double(x) * x;
  EXPECT_DOUBLE_EQ(d.grad_norm, std::sqrt(g2));
}

TEST(Rmsprop, PlainCenteredAndMomentum) {
  RmspropConfig c;
  c.lr = 0.01;
  c.alpha = 0.9;
  {
    Rmsprop r(1, c);
    std::vector<float> p = {1};
    r.step(p, std::vector<float>{2});  // sq = 0.1*4 = 0.4
    const double p1 = 1 - 0.01 * 2 / (std::sqrt(0.4) + 1e-8);
    EXPECT_NEAR(p[0], p1, 1e-6);
    r.step(p, std::vector<float>{-1});  // sq = 0.36 + 0.1 = 0.46
    EXPECT_NEAR(p[0], p1 + 0.01 * 1 / (std::sqrt(0.46) + 1e-8), 1e-6);
  }
  {
    RmspropConfig cc = c;
    cc.centered = true;
    Rmsprop r(1, cc);
    std::vector<float> p = {1};
    r.step(p, std::vector<float>{2});  // sq 0.4, ga 0.2, var 0.36
    EXPECT_NEAR(p[0], 1 - 0.01 * 2 / (0.6 + 1e-8), 1e-6);
  }
  {
    RmspropConfig cm = c;
    cm.momentum = 0.5;
    Rmsprop r(1, cm);
    std::vector<float> p = {1};
    r.step(p, std::vector<float>{2});
    const double b1 = 2 / std::sqrt(0.4);
    r.step(p, std::vector<float>{2});  // sq = 0.36 + 0.4 = 0.76
    const double b2 = 0.5 * b1 + 2 / std::sqrt(0.76);
    EXPECT_NEAR(p[0], 1 - 0.01 * b1 - 0.01 * b2, 1e-5);
  }
  EXPECT_EQ(rmsprop_dqn().alpha, 0.95);
}

TEST(Clip, GlobalNormScalesOnlyAboveTheThreshold) {
  std::vector<float> g = {3, 4};
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, 10.0), 5.0);
  EXPECT_EQ(g[0], 3.f);
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, 1.0), 5.0);
  EXPECT_NEAR(global_norm(g), 1.0, 1e-6);
  EXPECT_NEAR(g[0] / g[1], 0.75, 1e-6);
  std::vector<float> bad = {NAN, 1};
  EXPECT_TRUE(std::isnan(clip_grad_norm(bad, 1.0)));
  EXPECT_THROW(clip_grad_norm(g, 0.0), std::invalid_argument);
}

TEST(Schedule, ConstantLinearCosine) {
  Schedule s{ScheduleKind::kLinear, 1.0, 10};
  EXPECT_DOUBLE_EQ(s.at(0), 1.0);
  EXPECT_DOUBLE_EQ(s.at(5), 0.5);
  EXPECT_DOUBLE_EQ(s.at(9), 0.1);
  EXPECT_DOUBLE_EQ(s.at(10), 0.0);
  Schedule c{ScheduleKind::kCosine, 2.0, 4};
  EXPECT_DOUBLE_EQ(c.at(0), 2.0);
  EXPECT_NEAR(c.at(2), 1.0, 1e-12);
  EXPECT_NEAR(c.at(4), 0.0, 1e-12);
  Schedule k{ScheduleKind::kConstant, 0.3, 4};
  EXPECT_DOUBLE_EQ(k.at(3), 0.3);
  EXPECT_EQ(parse_schedule("cosine"), ScheduleKind::kCosine);
  EXPECT_THROW(parse_schedule("exp"), std::invalid_argument);
}
