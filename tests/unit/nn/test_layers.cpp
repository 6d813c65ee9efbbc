// Every layer and whole networks through the shared gradient check; initialisation; shapes.
#include <gtest/gtest.h>

#include "gradient_check.h"
#include "ppo/nn/sequential.h"

using namespace kerb::nn;
using kerb::test::check_gradients;

namespace {
void expect_gradients_ok(Sequential<double>& net, const char* what) {
  net.init(InitKind::kTorchDefault, 1.0, 1.0, 5);
  const auto r = check_gradients(net, 3, 11);
  EXPECT_LT(r.max_rel_error, 1e-5) << what;
  EXPECT_GT(r.checked, 20) << what;
  EXPECT_LE(r.skipped, r.checked / 20 + 1) << what << ": too many coordinates skipped as kinks";
}
}  // namespace

TEST(GradientCheck, Linear) {
  Sequential<double> net(Shape{7, 1, 1});
  net.linear(5);
  net.finalize();
  expect_gradients_ok(net, "linear");
}

TEST(GradientCheck, Conv2dWithStride) {
  Sequential<double> net(Shape{3, 11, 11});
  net.conv2d(4, 3, 2);
  net.finalize();
  expect_gradients_ok(net, "conv2d 3x3/2");
  Sequential<double> big(Shape{2, 16, 16});
  big.conv2d(3, 8, 4);
  big.finalize();
  expect_gradients_ok(big, "conv2d 8x8/4");
}

TEST(GradientCheck, EachActivation) {
  for (const char* act : {"relu", "tanh", "elu", "gelu"}) {
    Sequential<double> net(Shape{6, 1, 1});
    net.linear(6).activation(act).linear(3);
    net.finalize();
    expect_gradients_ok(net, act);
  }
}

TEST(GradientCheck, SmallCnnWholeNetwork) {
  Sequential<double> net(Shape{2, 20, 20});
  net.conv2d(4, 8, 4).activation("relu").conv2d(4, 2, 1).activation("relu").linear(8).activation("tanh").linear(3);
  net.finalize();
  expect_gradients_ok(net, "small cnn");
}

TEST(GradientCheck, NatureCnnOnTheRealInput) {
  auto net = nature_cnn<double>(Shape{4, 84, 84}, 512);
  net.init(InitKind::kOrthogonal, std::sqrt(2.0), std::sqrt(2.0), 3);
  const auto r = check_gradients(net, 2, 17, 150, 100);
  EXPECT_LT(r.max_rel_error, 1e-5);
  EXPECT_GT(r.checked, 150);
}

TEST(Networks, NatureCnnShapesAndParameterCount) {
  auto net = nature_cnn<float>(Shape{4, 84, 84}, 512);
  // conv 32 8x8/4 -> 20x20, 64 4x4/2 -> 9x9, 64 3x3/1 -> 7x7, 3136 -> 512.
  EXPECT_EQ(net.layer(0).output_shape(), (Shape{32, 20, 20}));
  EXPECT_EQ(net.layer(2).output_shape(), (Shape{64, 9, 9}));
  EXPECT_EQ(net.layer(4).output_shape(), (Shape{64, 7, 7}));
  EXPECT_EQ(net.params().size(), 8224u + 32832u + 36928u + 1606144u);
  auto small = nature_cnn<float>(Shape{4, 84, 84}, 256, 0.5);
  EXPECT_EQ(small.layer(0).output_shape().c, 16);
  Mat<float> x = Mat<float>::Random(3, 4 * 84 * 84);
  net.init(InitKind::kOrthogonal, std::sqrt(2.0), 1.0, 1);
  EXPECT_EQ(net.forward(x).rows(), 3);
  EXPECT_EQ(net.forward(x).cols(), 512);
  EXPECT_THROW(net.forward(Mat<float>::Zero(1, 10)), std::invalid_argument);
}

TEST(Init, OrthogonalRowsAreOrthonormalTimesGain) {
  Sequential<double> net(Shape{64, 1, 1});
  net.linear(16).linear(64);
  net.finalize();
  net.init(InitKind::kOrthogonal, 2.0, 0.01, 9);
  const Eigen::Map<const Mat<double>> w(net.params().data(), 16, 64);  // first layer's weight
  const Mat<double> wwt = w * w.transpose();
  EXPECT_LT((wwt - 4.0 * Mat<double>::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-10);
  // Biases start at zero; the last layer uses its own gain (0.01 for a policy head).
  for (int i = 0; i < 16; ++i) EXPECT_EQ(net.params()[16 * 64 + i], 0.0);
  const Eigen::Map<const Mat<double>> w2(net.params().data() + 16 * 64 + 16, 64, 16);
  const Mat<double> wtw = w2.transpose() * w2;
  EXPECT_LT((wtw - 1e-4 * Mat<double>::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Init, TorchDefaultIsUniformInOneOverSqrtFanIn) {
  Sequential<double> net(Shape{100, 1, 1});
  net.linear(50);
  net.finalize();
  net.init(InitKind::kTorchDefault, 1.0, 1.0, 2);
  double mx = 0;
  for (double p : net.params()) mx = std::max(mx, std::abs(p));
  EXPECT_LE(mx, 0.1);
  EXPECT_GT(mx, 0.09);
}

TEST(Networks, InferenceModeGivesTheSameOutputAndRefusesBackward) {
  auto net = nature_cnn<float>(Shape{4, 84, 84}, 64, 0.5);
  net.init(InitKind::kOrthogonal, std::sqrt(2.0), 1.0, 4);
  const Mat<float> x = Mat<float>::Random(5, 4 * 84 * 84);
  const Mat<float> train_out = net.forward(x);
  net.set_training(false);
  const Mat<float> infer_out = net.forward(x);
  EXPECT_EQ((train_out - infer_out).cwiseAbs().maxCoeff(), 0.f);
  EXPECT_THROW(net.backward(Mat<float>::Zero(5, 64)), std::logic_error);
  // A batch of 20 spans two conv chunks of 16: each sample's output must not depend on its batch.
  net.set_training(true);
  const Mat<float> big = Mat<float>::Random(20, 4 * 84 * 84);
  const Mat<float> all = net.forward(big);
  const Mat<float> last = net.forward(big.bottomRows(1));
  EXPECT_LT((all.bottomRows(1) - last).cwiseAbs().maxCoeff(), 1e-5f);
}
