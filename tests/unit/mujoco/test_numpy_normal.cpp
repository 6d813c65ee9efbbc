// numpy's standard_normal (the 256-layer ziggurat): the stated tables hold together, the draws are
// numpy's own (recorded with the MuJoCo reset noise), and the wedge and tail paths produce a normal.
#include <cmath>

#include <gtest/gtest.h>

#include "env/core/numpy_rng.h"
#include "env/core/ziggurat_tables.h"
#include "mujoco_vectors.h"

namespace ke = kerb::env;
namespace kt = kerb::test;

TEST(Ziggurat, TablesFollowFromTheLayerEdges) {
  // wi[j] = x_j / 2^52, ki[j] = round(x_{j-1} / x_j * 2^52), fi[j] = exp(-x_j^2 / 2) for the layer
  // edges x_j: a mistyped entry breaks the relation at its own index and the next.
  namespace z = ke::ziggurat;
  const double scale = 0x1p52;
  for (int j = 2; j < 256; ++j) {
    const double prev = z::kWi[j - 1] * scale, x = z::kWi[j] * scale;
    EXPECT_EQ(z::kKi[j], static_cast<std::uint64_t>(std::nearbyint(prev / x * scale))) << "ki[" << j << "]";
    EXPECT_NEAR(z::kFi[j], std::exp(-0.5 * x * x), 2e-16 * z::kFi[j]) << "fi[" << j << "]";
    EXPECT_GT(x, prev) << "layer edges must grow";
  }
  EXPECT_EQ(z::kKi[1], 0u);
  EXPECT_EQ(z::kFi[0], 1.0);
  EXPECT_EQ(z::kWi[255] * scale, z::kR);
}

TEST(NumpyRng, StandardNormalIsNumpys) {
  // HalfCheetah and Ant draw qpos ~ U(-s, s) then qvel ~ N(0, 1) from default_rng(seed).
  int compared = 0;
  for (const char* stem : {"half_cheetah", "ant"}) {
    for (const auto& run : kt::jsonl(std::string(stem) + "_v4_seeded.jsonl")) {
      ke::NumpyRng rng(run["seed"].get<std::uint64_t>());
      const double s = run["reset_noise_scale"].get<double>();
      for (const auto& reset : run["rng_draws"]) {  // the seeded reset, then (seed 0) a second one
        for (double u : kt::doubles(reset["qpos_uniform"])) ASSERT_EQ(rng.uniform(-s, s), u);
        for (double n : kt::doubles(reset["qvel_standard_normal"])) {
          ASSERT_EQ(rng.standard_normal(), n) << stem << " seed " << run["seed"];
          ++compared;
        }
      }
    }
  }
  EXPECT_GE(compared, 230);
}

TEST(NumpyRng, StandardNormalHasANormalsMomentsAndTail) {
  ke::NumpyRng rng(12345);
  const int n = 1'000'000;
  double sum = 0, sq = 0;
  int tail = 0, wedge_band = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.standard_normal();
    sum += x;
    sq += x * x;
    tail += std::abs(x) > ke::ziggurat::kR;
    wedge_band += std::abs(x) > 3.0 && std::abs(x) <= ke::ziggurat::kR;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(var, 1.0, 0.005);
  // P(|x| > r) = 2.58e-4: 258 +- 16 expected in a million; only the tail path makes them.
  EXPECT_GT(tail, 190);
  EXPECT_LT(tail, 330);
  // P(3 < |x| <= r) = 2.44e-3, made partly by the wedges of the outer layers.
  EXPECT_NEAR(wedge_band, 2442, 200);
}
