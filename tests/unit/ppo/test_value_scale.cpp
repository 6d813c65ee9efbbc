// The value scale turns a critic's values back into the true reward's units: fitted on episodes
// whose values are an exact multiple of their discounted returns, it recovers the multiple.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ppo/value_scale.h"

using kerb::ppo::ValueScaleFit;

namespace {
// Rewards r and, for a terminated episode, values V_t = G_t / sigma with G_t its discounted return.
std::vector<double> exact_values(const std::vector<double>& r, double gamma, double sigma) {
  std::vector<double> v(r.size());
  double g = 0;
  for (std::size_t t = r.size(); t-- > 0;) v[t] = (g = r[t] + gamma * g) / sigma;
  return v;
}
}  // namespace

TEST(ValueScale, RecoversTheScaleOfATerminatedEpisode) {
  const std::vector<double> r{1.0, -0.5, 3.0, 0.25, 2.0, -1.0, 4.0};
  const auto v = exact_values(r, 0.9, 7.5);
  ValueScaleFit fit(0.9);
  for (std::size_t t = 0; t < r.size(); ++t) fit.step(v[t], r[t]);
  fit.end_episode(true);
  EXPECT_EQ(fit.steps(), 7);
  EXPECT_NEAR(fit.scale(), 7.5, 1e-9);
  double mean_return = 0;
  for (double x : v) mean_return += 7.5 * x / 7.0;
  EXPECT_NEAR(fit.mean_scaled_value(), mean_return, 1e-9);  // the level of the returns it was fitted on
}

TEST(ValueScale, BootstrapsATimeLimitWithTheLastValue) {
  // A constant reward forever: V = r / (1 - gamma) / sigma at every step, though the episode is cut
  // off after ten; without the bootstrap the fit would see returns short of the values.
  const double gamma = 0.95, sigma = 3.0, r = 2.0;
  ValueScaleFit fit(gamma);
  for (int t = 0; t < 10; ++t) fit.step(r / (1 - gamma) / sigma, r);
  fit.end_episode(false);
  EXPECT_EQ(fit.steps(), 9);  // the last step only bootstraps the others
  EXPECT_NEAR(fit.scale(), sigma, 1e-9);
}

TEST(ValueScale, FitsOverEpisodesAndIgnoresAnUnfinishedOne) {
  ValueScaleFit fit(0.99);
  for (const auto& r : {std::vector<double>{1, 2, 3}, std::vector<double>{-2, 0.5, 1, 1}}) {
    const auto v = exact_values(r, 0.99, 40.0);
    for (std::size_t t = 0; t < r.size(); ++t) fit.step(v[t], r[t]);
    fit.end_episode(true);
  }
  fit.step(1000.0, 0.0);  // an episode still running enters nothing
  EXPECT_EQ(fit.steps(), 7);
  EXPECT_NEAR(fit.scale(), 40.0, 1e-9);
  // A critic scaled wrongly by 2 is seen so.
  ValueScaleFit doubled(0.99);
  const std::vector<double> r{1, 2, 3};
  const auto v = exact_values(r, 0.99, 40.0);
  for (std::size_t t = 0; t < r.size(); ++t) doubled.step(2 * v[t], r[t]);
  doubled.end_episode(true);
  EXPECT_NEAR(doubled.scale(), 20.0, 1e-9);
}

TEST(ValueScale, RefusesWhatItCannotFit) {
  EXPECT_THROW(ValueScaleFit(1.0), std::invalid_argument);
  EXPECT_THROW(ValueScaleFit(0.0), std::invalid_argument);
  ValueScaleFit fit(0.9);
  EXPECT_THROW((void)fit.scale(), std::runtime_error);  // no episode yet
  fit.step(0.0, 1.0);
  fit.step(0.0, 1.0);
  fit.end_episode(true);
  EXPECT_THROW((void)fit.scale(), std::runtime_error);  // values all zero
}
