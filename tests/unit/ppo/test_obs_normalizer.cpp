// The observation normaliser is Gymnasium's RunningMeanStd fed one observation at a time, then
// NormalizeObservation's (x - mean) / sqrt(var + 1e-8) and a clip; it survives a save and load.
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <sstream>

#include <gtest/gtest.h>

#include "ppo/obs_normalizer.h"

using kerb::ppo::ObsNormalizer;

TEST(ObsNormalizer, TracksTheSampleMeanAndVariance) {
  ObsNormalizer n(2, 10.0);
  std::mt19937_64 g(3);
  std::normal_distribution<double> a(5.0, 2.0), b(-1.0, 0.1);
  std::vector<double> xs, ys;
  for (int i = 0; i < 5000; ++i) {
    const float o[2] = {static_cast<float>(a(g)), static_cast<float>(b(g))};
    xs.push_back(o[0]), ys.push_back(o[1]);
    n.update(o);
  }
  // The exact running result: the prior (mean 0, var 1, count 1e-4) pooled with the samples.
  auto pooled = [](const std::vector<double>& v) {
    double mean = 0;
    for (double x : v) mean += x;
    mean /= v.size();
    double m2 = 0;
    for (double x : v) m2 += (x - mean) * (x - mean);
    const double c0 = 1e-4, n = static_cast<double>(v.size()), tot = c0 + n;
    const double pm = (n * mean) / tot;
    const double pv = (c0 * 1.0 + m2 + mean * mean * c0 * n / tot) / tot;
    return std::pair{pm, pv};
  };
  const auto [mx, vx] = pooled(xs);
  const auto [my, vy] = pooled(ys);
  EXPECT_NEAR(n.mean()[0], mx, 1e-9);
  EXPECT_NEAR(n.var()[0], vx, 1e-9);
  EXPECT_NEAR(n.mean()[1], my, 1e-9);
  EXPECT_NEAR(n.var()[1], vy, 1e-9);
  EXPECT_NEAR(n.count(), 5000 + 1e-4, 1e-9);

  const float in[2] = {7.0f, 100.0f};
  float out[2];
  n.normalize(in, out);
  EXPECT_NEAR(out[0], (7.0 - mx) / std::sqrt(vx + 1e-8), 1e-5);
  EXPECT_EQ(out[1], 10.0f);  // clipped

  std::stringstream s;
  n.save(s);
  ObsNormalizer m(2, 10.0);
  m.load(s);
  float again[2];
  m.normalize(in, again);
  EXPECT_EQ(again[0], out[0]);
  ObsNormalizer wrong(3, 10.0);
  std::stringstream s2(s.str());
  EXPECT_THROW(wrong.load(s2), std::runtime_error);
  std::string bytes = s.str();
  bytes[20] ^= 1;
  std::stringstream s3(bytes);
  EXPECT_THROW(m.load(s3), std::runtime_error);  // checksum
}

// Found by fuzz_model: a saved size that is NaN (or no whole number) was converted to an integer for
// the error message, which is undefined behaviour; it is a corrupted file, and says so.
TEST(ObsNormalizer, ASizeThatIsNoCountIsCorruption) {
  ObsNormalizer n(3, 10.0);
  std::ostringstream out;
  n.save(out);
  const std::string blob = out.str();
  for (const double bad : {std::nan(""), -1.0, 2.5, 1e300}) {
    std::string b = blob;
    std::memcpy(b.data() + 8, &bad, sizeof bad);  // the size follows the 8-byte magic
    std::istringstream in(b);
    ObsNormalizer m(3, 10.0);
    try {
      m.load(in);
      FAIL() << "size " << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("corrupted (size)"), std::string::npos) << e.what();
    }
  }
  std::string other = blob;
  const double four = 4;
  std::memcpy(other.data() + 8, &four, sizeof four);
  std::istringstream in(other);
  ObsNormalizer m(3, 10.0);
  try {
    m.load(in);
    FAIL() << "a normaliser of 4 features was loaded for 3";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("has 4 features; the env has 3"), std::string::npos) << e.what();
  }
}
