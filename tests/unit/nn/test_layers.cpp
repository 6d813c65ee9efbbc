// Every layer and whole networks through the shared gradient check; initialisation; shapes.
#include <gtest/gtest.h>

#include <random>

#include <omp.h>
#include <string>
#include <vector>

#include "gradient_check.h"
#include "ppo/nn/conv_onednn.h"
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

TEST(GradientCheck, ShiftedConvIncludingItsInputGradient) {
  // 13x11 leaves pixels past the block grid unread; the second conv's input gradient flows back
  // through the first's depth-to-space.
  Sequential<double> net(Shape{3, 13, 11});
  net.conv2d(4, 4, 2, ConvAlgorithm::kShifted).activation("tanh").conv2d(3, 2, 1, ConvAlgorithm::kShifted).linear(3);
  net.finalize();
  expect_gradients_ok(net, "shifted 4x4/2 then 2x2/1");
}

// The shifted algorithm is the im2col one up to summation order: forward, weight and bias
// gradients, and input gradient, over shapes with and without leftover pixels and several chunks.
TEST(Conv2d, ShiftedMatchesIm2col) {
  struct Case {
    Shape in;
    int out, k, s, batch;
  };
  for (const Case& c : {Case{{4, 84, 84}, 8, 8, 4, 3}, Case{{3, 23, 19}, 5, 8, 4, 2}, Case{{2, 10, 9}, 3, 4, 2, 35},
                        Case{{3, 7, 8}, 2, 3, 1, 4}, Case{{1, 6, 6}, 2, 2, 2, 1}}) {
    auto a = make_conv2d<double>(c.in, c.out, c.k, c.s, ConvAlgorithm::kIm2col);
    auto b = make_conv2d<double>(c.in, c.out, c.k, c.s, ConvAlgorithm::kShifted);
    std::vector<double> p(a->num_params()), ga(a->num_params(), 0.0), gb(a->num_params(), 0.0);
    a->bind(p.data(), ga.data());
    std::mt19937_64 rng(7);
    a->init(InitKind::kTorchDefault, 1.0, rng);
    for (std::size_t i = a->num_params() - c.out; i < p.size(); ++i) p[i] = 0.1 * static_cast<double>(i % 5);
    b->bind(p.data(), gb.data());
    const int n_out = a->output_shape().size();
    const Mat<double> x = Mat<double>::Random(c.batch, c.in.size());
    const Mat<double> dy = Mat<double>::Random(c.batch, n_out);
    Mat<double> ya(c.batch, n_out), yb(c.batch, n_out), dxa(c.batch, c.in.size()), dxb(c.batch, c.in.size());
    a->forward(x, ya);
    b->forward(x, yb);
    a->backward(x, ya, dy, &dxa);
    b->backward(x, yb, dy, &dxb);
    const std::string what = a->name() + " on " + std::to_string(c.in.h) + "x" + std::to_string(c.in.w);
    EXPECT_LT((ya - yb).cwiseAbs().maxCoeff(), 1e-12) << what;
    EXPECT_LT((dxa - dxb).cwiseAbs().maxCoeff(), 1e-12) << what;
    double gerr = 0;
    for (std::size_t i = 0; i < ga.size(); ++i) gerr = std::max(gerr, std::abs(ga[i] - gb[i]));
    EXPECT_LT(gerr, 1e-10) << what;
    EXPECT_GT(Eigen::Map<const Eigen::VectorXd>(ga.data(), ga.size()).cwiseAbs().maxCoeff(), 0.1) << what;
  }
  EXPECT_THROW(make_conv2d<double>(Shape{1, 9, 9}, 2, 3, 2, ConvAlgorithm::kShifted), std::invalid_argument);
}

// Outside a parallel region a batch is split into one part per thread; the parts must give the
// single-threaded values (up to the order in which the weight gradients are summed).
TEST(Conv2d, ThreadPartsMatchOneThread) {
  const int saved = omp_get_max_threads();
  for (ConvAlgorithm algo : {ConvAlgorithm::kIm2col, ConvAlgorithm::kShifted}) {
    auto conv = make_conv2d<double>(Shape{2, 12, 12}, 3, 4, 2, algo);
    std::vector<double> p(conv->num_params()), g(conv->num_params());
    conv->bind(p.data(), g.data());
    std::mt19937_64 rng(3);
    conv->init(InitKind::kTorchDefault, 1.0, rng);
    const int n = 37, n_out = conv->output_shape().size();
    const Mat<double> x = Mat<double>::Random(n, 2 * 12 * 12), dy = Mat<double>::Random(n, n_out);
    Mat<double> y[2], dx[2];
    std::vector<double> grads[2];
    for (int run = 0; run < 2; ++run) {
      omp_set_num_threads(run == 0 ? 1 : 3);
      y[run].resize(n, n_out);
      dx[run].resize(n, x.cols());
      std::fill(g.begin(), g.end(), 0.0);
      conv->forward(x, y[run]);
      conv->backward(x, y[run], dy, &dx[run]);
      grads[run] = g;
    }
    omp_set_num_threads(saved);
    EXPECT_LT((y[0] - y[1]).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((dx[0] - dx[1]).cwiseAbs().maxCoeff(), 1e-12);
    for (std::size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(grads[0][i], grads[1][i], 1e-10) << "parameter " << i;
  }
}

// oneDNN's float convolution against Kerb's im2col one run in double on the same float values:
// forward, input gradient, and weight and bias gradients (added to what the buffers held), over
// the Nature CNN's three shapes at half width; fewer than 16 input channels through the
// space-to-depth form (input rows and columns past its blocks cropped, strides 4 and 2) and
// without it (stride 3: Kerb's backward); odd sizes; batches that are not a multiple of a block.
#ifdef KERB_HAVE_ONEDNN
TEST(Conv2d, OneDnnMatchesIm2colInDouble) {
  ASSERT_TRUE(onednn_available());
  struct Case {
    Shape in;
    int out, k, s, batch;
  };
  for (const Case& c : {Case{{4, 84, 84}, 16, 8, 4, 9}, Case{{16, 20, 20}, 32, 4, 2, 13}, Case{{32, 9, 9}, 32, 3, 1, 128},
                        Case{{17, 11, 10}, 5, 3, 2, 3}, Case{{4, 86, 87}, 32, 8, 4, 5}, Case{{3, 84, 84}, 16, 8, 4, 2},
                        Case{{4, 13, 11}, 7, 4, 2, 3}, Case{{2, 12, 12}, 3, 3, 3, 2}}) {
    auto fast = make_conv2d<float>(c.in, c.out, c.k, c.s, ConvAlgorithm::kOneDnn);
    auto ref = make_conv2d<double>(c.in, c.out, c.k, c.s, ConvAlgorithm::kIm2col);
    const std::size_t np = fast->num_params();
    std::vector<float> p(np), g(np, 0.5f);
    std::vector<double> pd(np), gd(np, 0.5);
    fast->bind(p.data(), g.data());
    std::mt19937_64 rng(3);
    fast->init(InitKind::kTorchDefault, 1.0, rng);
    for (std::size_t i = fast->num_weights(); i < np; ++i) p[i] = 0.05f * static_cast<float>(i % 7);
    for (std::size_t i = 0; i < np; ++i) pd[i] = p[i];
    ref->bind(pd.data(), gd.data());
    const int n_out = fast->output_shape().size();
    const Mat<float> x = Mat<float>::Random(c.batch, c.in.size()), dy = Mat<float>::Random(c.batch, n_out);
    Mat<float> y(c.batch, n_out), dx(c.batch, c.in.size());
    Mat<double> yd(c.batch, n_out), dxd(c.batch, c.in.size());
    fast->forward(x, y);
    fast->backward(x, y, dy, &dx);
    const Mat<double> xd = x.cast<double>(), dyd = dy.cast<double>();
    ref->forward(xd, yd);
    ref->backward(xd, yd, dyd, &dxd);
    const std::string what = fast->name() + " batch " + std::to_string(c.batch);
    auto rel = [](const auto& a, const auto& b) { return (a - b).cwiseAbs().maxCoeff() / (1e-6 + b.cwiseAbs().maxCoeff()); };
    EXPECT_LT(rel(y.cast<double>(), yd), 1e-5) << what;
    EXPECT_LT(rel(dx.cast<double>(), dxd), 1e-5) << what;
    const Eigen::Map<const Eigen::VectorXf> gf(g.data(), np);
    const Eigen::Map<const Eigen::VectorXd> gr(gd.data(), np);
    EXPECT_LT(rel(gf.cast<double>(), gr), 1e-5) << what;
    EXPECT_GT(gr.cwiseAbs().maxCoeff(), 1.0) << what;
  }
  EXPECT_THROW(make_conv2d<double>(Shape{1, 9, 9}, 2, 3, 1, ConvAlgorithm::kOneDnn), std::invalid_argument);
  EXPECT_TRUE(onednn_space_to_depth_backward(Shape{4, 84, 84}, 8, 4));
  EXPECT_TRUE(onednn_space_to_depth_backward(Shape{4, 13, 11}, 4, 2));
  EXPECT_FALSE(onednn_space_to_depth_backward(Shape{2, 12, 12}, 3, 3));
  EXPECT_FALSE(onednn_space_to_depth_backward(Shape{2, 12, 12}, 4, 2));  // 8 channels: not a block
  EXPECT_FALSE(onednn_space_to_depth_backward(Shape{16, 20, 20}, 4, 2));
}

// The Nature CNN at half width in float on oneDNN, its convolutions handing each other blocked
// tensors (conv1's own backward taking its dy back to CHW), against the same network in double on
// Kerb's own algorithms: the output, the input-side gradient chain and every parameter gradient.
TEST(Conv2d, OneDnnNetworkWithBlockedHandOffsMatchesDouble) {
  ASSERT_TRUE(onednn_available());
  auto f = nature_cnn<float>(Shape{4, 84, 84}, 64, 0.5);
  auto d = nature_cnn<double>(Shape{4, 84, 84}, 64, 0.5);
  f.init(InitKind::kOrthogonal, 1.4142, 1.4142, 9);
  for (std::size_t i = 0; i < f.params().size(); ++i) d.params()[i] = f.params()[i];
  const int n = 19;
  const Mat<float> x = Mat<float>::Random(n, 4 * 84 * 84).cwiseAbs(), dy = Mat<float>::Random(n, 64);
  const Mat<double> xd = x.cast<double>();  // backward() reads the input forward() saw
  const Mat<float>& y = f.forward(x);
  const Mat<double>& yd = d.forward(xd);
  f.zero_grad(), d.zero_grad();
  f.backward(dy);
  d.backward(dy.cast<double>());
  EXPECT_LT((y.cast<double>() - yd).cwiseAbs().maxCoeff() / yd.cwiseAbs().maxCoeff(), 1e-5);
  for (std::size_t l = 0; l < f.num_layers(); ++l) {
    const std::size_t off = f.param_offset(l), np = f.layer(l).num_params();
    if (np == 0) continue;
    double err = 0, scale = 0;
    for (std::size_t i = off; i < off + np; ++i) {
      err = std::max(err, std::abs(double(f.grads()[i]) - d.grads()[i]));
      scale = std::max(scale, std::abs(d.grads()[i]));
    }
    EXPECT_GT(scale, 0.0) << f.layer(l).name();
    EXPECT_LT(err / scale, 1e-4) << f.layer(l).name() << " layer " << l;
  }
}

#endif  // KERB_HAVE_ONEDNN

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

TEST(Init, LecunIsNormalWithVarianceOneOverFanIn) {
  Sequential<double> net(Shape{256, 1, 1});
  net.linear(256);
  net.finalize();
  net.init(InitKind::kLecun, 1.0, 1.0, 5);
  const std::size_t nw = 256 * 256;
  double s = 0, s2 = 0;
  for (std::size_t i = 0; i < nw; ++i) s += net.params()[i], s2 += net.params()[i] * net.params()[i];
  const double mean = s / nw, var = s2 / nw - mean * mean;
  EXPECT_NEAR(mean, 0.0, 1e-3);
  EXPECT_NEAR(var * 256, 1.0, 0.02);  // 65,536 draws: the sample variance is within ~1%
  for (int i = 0; i < 256; ++i) EXPECT_EQ(net.params()[nw + i], 0.0);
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
