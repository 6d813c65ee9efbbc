// The plasticity diagnostics against matrices whose answer is known by construction.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ppo/plasticity.h"

namespace kp = kerb::ppo;
namespace nn = kerb::nn;

TEST(Plasticity, SingularValuesOfAKnownMatrix) {
  nn::Mat<float> m = nn::Mat<float>::Zero(5, 3);
  m(0, 0) = 3, m(1, 1) = -2, m(4, 2) = 1;
  const auto sv = kp::singular_values(m);
  ASSERT_EQ(sv.size(), 3u);
  EXPECT_NEAR(sv[0], 3, 1e-12);
  EXPECT_NEAR(sv[1], 2, 1e-12);
  EXPECT_NEAR(sv[2], 1, 1e-12);
  EXPECT_EQ(kp::singular_values(m.transpose()).size(), 3u);  // the narrower side either way
}

TEST(Plasticity, RankSummaryCountsToNinetyNinePercentOfTheSum) {
  const auto r = kp::rank_summary({95, 4.5, 0.3, 0.2});
  EXPECT_EQ(r.approx_rank, 2);
  const double p[] = {0.95, 0.045, 0.003, 0.002};
  double h = 0;
  for (double x : p) h -= x * std::log(x);
  EXPECT_NEAR(r.effective_rank, std::exp(h), 1e-12);
  const auto flat = kp::rank_summary({2, 2, 2, 2});
  EXPECT_EQ(flat.approx_rank, 4);
  EXPECT_NEAR(flat.effective_rank, 4, 1e-12);
  EXPECT_EQ(kp::rank_summary({0, 0}).approx_rank, 0);  // no features at all
}

TEST(Plasticity, LowRankFeaturesHaveLowRank) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n;
  nn::Mat<float> a(1000, 3), b(3, 64);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
  for (int i = 0; i < b.size(); ++i) b.data()[i] = n(rng);
  const nn::Mat<float> f = a * b;
  const auto r = kp::rank_summary(kp::singular_values(f));
  EXPECT_LE(r.approx_rank, 3);
  EXPECT_GE(r.approx_rank, 2);
  EXPECT_LE(r.effective_rank, 3.0 + 1e-6);
  EXPECT_GT(r.effective_rank, 1.5);
}

TEST(Plasticity, AUnitActiveOnOnePercentOrLessIsDead) {
  nn::Mat<float> h = nn::Mat<float>::Zero(1000, 4);
  for (int i = 0; i < 10; ++i) h(i, 1) = 1;    // 1.0%: dead
  for (int i = 0; i < 11; ++i) h(i, 2) = 1;    // 1.1%: alive
  for (int i = 0; i < 1000; ++i) h(i, 3) = 0.5f;
  const auto u = kp::unit_activity(h, "relu");
  EXPECT_EQ(u.units, 4);
  EXPECT_EQ(u.dead, 2);
  nn::Mat<float> t = nn::Mat<float>::Constant(100, 2, 0.999f);  // saturated tanh passes no gradient
  t(0, 1) = 0.2f, t(1, 1) = -0.3f;
  EXPECT_EQ(kp::unit_activity(t, "tanh").dead, 1);
}

TEST(Plasticity, MeasuresANetworkWithDeadUnits) {
  nn::Sequential<float> trunk(nn::Shape{3, 1, 1});
  trunk.linear(4).activation("relu");
  trunk.finalize();
  nn::Sequential<float> head(nn::Shape{4, 1, 1});
  head.linear(2);
  head.finalize();
  auto p = trunk.params();
  std::fill(p.begin(), p.end(), 0.f);  // weights 0; biases -1, -1, 1, 2: two units never fire
  p[12] = -1, p[13] = -1, p[14] = 1, p[15] = 2;
  auto q = head.params();
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = i < 8 ? 0.5f : 7.f;  // biases do not count
  nn::Mat<float> x = nn::Mat<float>::Random(50, 3);
  const kp::PlasticityStats s = kp::measure_plasticity(trunk, head, x);
  EXPECT_DOUBLE_EQ(s.dead_frac, 0.5);
  EXPECT_EQ(s.approx_rank, 1);  // every row is (0, 0, 1, 2)
  EXPECT_NEAR(s.effective_rank, 1, 1e-9);
  ASSERT_EQ(s.mean_abs_w.size(), 2u);
  EXPECT_EQ(s.mean_abs_w[0], 0);
  EXPECT_EQ(s.mean_abs_w[1], 0.5);
}

// A pixel trunk's units are its output: measuring from the output the policy computed while
// acting (in inference mode, batch by batch) gives the figures of a second forward pass.
TEST(Plasticity, APixelTrunksOutputGivesTheSameMeasures) {
  nn::Sequential<float> trunk(nn::Shape{2, 9, 9});
  trunk.conv2d(3, 3, 2).activation("relu").linear(6).activation("relu");
  trunk.finalize();
  trunk.init(nn::InitKind::kTorchDefault, 1.0, 1.0, 5);
  trunk.params()[trunk.param_offset(2) + trunk.layer(2).num_weights()] = -100.f;  // unit 0 never fires
  nn::Sequential<float> head(nn::Shape{6, 1, 1});
  head.linear(2);
  head.finalize();
  ASSERT_TRUE(kp::units_only_in_output(trunk));
  const nn::Mat<float> x = nn::Mat<float>::Random(40, 2 * 9 * 9);
  nn::Mat<float> acted(40, 6);
  trunk.set_training(false);
  for (int r = 0; r < 40; r += 8) acted.middleRows(r, 8) = trunk.forward(x.middleRows(r, 8));
  const kp::PlasticityStats a = kp::measure_plasticity(trunk, head, x);
  const kp::PlasticityStats b = kp::measure_plasticity_of_output(trunk, head, acted);
  EXPECT_GE(a.dead_frac, 1.0 / 6);
  EXPECT_EQ(a.dead_frac, b.dead_frac);
  EXPECT_EQ(a.approx_rank, b.approx_rank);
  EXPECT_NEAR(a.effective_rank, b.effective_rank, 1e-6);
  EXPECT_EQ(a.mean_abs_w, b.mean_abs_w);

  nn::Sequential<float> mlp = nn::mlp<float>(4, {5, 5}, 3, "tanh");
  EXPECT_FALSE(kp::units_only_in_output(mlp));
  EXPECT_THROW(kp::measure_plasticity_of_output(mlp, head, nn::Mat<float>::Zero(3, 5)), std::logic_error);
}
