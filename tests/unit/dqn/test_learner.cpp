// DQN's targets and loss against hand-computed cases, the loss's gradient against finite
// differences, and the target network's sync.
#include <cmath>

#include <gtest/gtest.h>

#include "dqn/learner.h"

using namespace kerb::dqn;

TEST(DqnTargets, DoubleDqnValuesTheOnlineNetworksChoiceWithTheTargetNetwork) {
  Matf online(3, 3), target(3, 3);
  online << 1, 5, 2,   // picks action 1
      0, 0, 9,         // picks action 2
      4, 3, 1;         // picks action 0 (terminated row: not used)
  target << 10, 20, 30,
      7, 8, 6,
      1, 2, 3;
  const std::vector<float> ret = {1.0f, 2.0f, 3.0f}, disc = {0.5f, 0.25f, 0.0f};
  std::vector<float> y(3);
  td_targets(online, target, ret, disc, true, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.5f * 20);  // target's value of the online argmax, not the target's max (30)
  EXPECT_FLOAT_EQ(y[1], 2.0f + 0.25f * 6);
  EXPECT_FLOAT_EQ(y[2], 3.0f);
  td_targets(online, target, ret, disc, false, y);  // plain DQN: the target network's max
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.5f * 30);
  EXPECT_FLOAT_EQ(y[1], 2.0f + 0.25f * 8);
}

TEST(DqnLoss, HuberLossAndGradientMatchHandValuesAndFiniteDifferences) {
  Matf q(3, 2);
  q << 1.0f, 2.0f, 0.0f, -3.0f, 5.0f, 5.5f;
  const std::vector<int> a = {1, 0, 1};
  const std::vector<float> y = {2.5f, 0.0f, 1.5f}, w = {1.0f, 0.5f, 0.2f};
  Matf dq;
  std::vector<float> td(3);
  const double loss = huber_loss(q, a, y, w, 1.0, dq, td);
  // errors Q - y: -0.5 (quadratic), 0 (zero), 4 (linear: 4 - 0.5)
  EXPECT_NEAR(loss, (1.0 * 0.125 + 0.5 * 0 + 0.2 * 3.5) / 3, 1e-7);  // w is float
  EXPECT_FLOAT_EQ(td[0], 0.5f);
  EXPECT_FLOAT_EQ(td[2], -4.0f);
  EXPECT_FLOAT_EQ(dq(0, 1), -0.5f / 3);
  EXPECT_FLOAT_EQ(dq(2, 1), 0.2f / 3);  // clipped at delta
  EXPECT_FLOAT_EQ(dq(0, 0), 0.0f);      // not the action taken
  const double h = 1e-3;
  for (int i = 0; i < 3; ++i) {
    Matf qp = q, qm = q, g;
    qp(i, a[i]) += static_cast<float>(h), qm(i, a[i]) -= static_cast<float>(h);
    const double fd = (huber_loss(qp, a, y, w, 1.0, g, td) - huber_loss(qm, a, y, w, 1.0, g, td)) / (2 * h);
    EXPECT_NEAR(dq(i, a[i]), fd, 1e-4) << "row " << i;
  }
}

TEST(DqnTarget, SyncCopiesOrMovesTowardTheOnlineNetwork) {
  QNetwork online(kerb::nn::Shape{2, 36, 36}, 5, 0.25, 16, 1), target(kerb::nn::Shape{2, 36, 36}, 5, 0.25, 16, 2);
  ASSERT_NE(online.params()[0], target.params()[0]);
  const float before = target.params()[3];
  target.copy_from(online, 0.25);
  EXPECT_FLOAT_EQ(target.params()[3], 0.25f * online.params()[3] + 0.75f * before);
  target.copy_from(online, 1.0);
  for (std::size_t i = 0; i < online.params().size(); ++i) ASSERT_EQ(online.params()[i], target.params()[i]);
}
