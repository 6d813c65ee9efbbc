// GAE against hand computation with both kinds of episode end, and the policy distributions'
// log-probs, entropies and derivatives against closed forms and finite differences.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ppo/policy.h"
#include "ppo/gae.h"
#include "action_spec.h"

using namespace kerb::ppo;

TEST(Gae, HandComputedWithTerminationAndTruncation) {
  // One env, 4 steps: step 1 terminates, step 3 is truncated (time limit) with V(final) = 2.
  const float r[4] = {1, 2, 3, 4}, v[4] = {0.5f, 1.0f, 1.5f, 0.25f};
  const unsigned char term[4] = {0, 1, 0, 0}, trunc[4] = {0, 0, 0, 1};
  const float fin[4] = {0, 0, 0, 2.0f}, last[1] = {100.f};  // last is ignored: the row ended
  const double g = 0.9, l = 0.8;
  float adv[4], ret[4];
  compute_gae(GaeInput{4, 1, r, v, term, trunc, fin, last, g, l}, adv, ret);
  const double d3 = 4 + g * 2.0 - 0.25;        // bootstraps from the final observation
  const double d2 = 3 + g * 0.25 - 1.5;
  const double a3 = d3, a2 = d2 + g * l * a3;
  const double d1 = 2 - 1.0;                   // terminated: no bootstrap, chain cut
  const double d0 = 1 + g * 1.0 - 0.5;
  const double a1 = d1, a0 = d0 + g * l * a1;
  EXPECT_NEAR(adv[3], a3, 1e-6);
  EXPECT_NEAR(adv[2], a2, 1e-6);
  EXPECT_NEAR(adv[1], a1, 1e-6);
  EXPECT_NEAR(adv[0], a0, 1e-6);
  EXPECT_NEAR(ret[0], a0 + 0.5, 1e-6);
  // Without the truncation the last row bootstraps from last_values.
  const unsigned char none[4] = {0, 0, 0, 0};
  compute_gae(GaeInput{4, 1, r, v, none, none, fin, last, g, l}, adv, ret);
  EXPECT_NEAR(adv[3], 4 + g * 100 - 0.25, 1e-4);
}

TEST(Gae, EnvsAreIndependentColumns) {
  // Two envs interleaved [t][i]: env 1's values must not leak into env 0's chain.
  const float r[4] = {1, 10, 1, 10}, v[4] = {0, 5, 0, 5};
  const unsigned char z[4] = {0, 0, 0, 0};
  const float fin[4] = {0, 0, 0, 0}, last[2] = {0, 0};
  float adv[4], ret[4];
  compute_gae(GaeInput{2, 2, r, v, z, z, fin, last, 1.0, 1.0}, adv, ret);
  EXPECT_NEAR(adv[2], 1, 1e-6);
  EXPECT_NEAR(adv[0], 1 + 0 - 0 + adv[2], 1e-6);
  EXPECT_NEAR(adv[3], 10 - 5, 1e-6);
}

TEST(Distributions, GaussianLogProbEntropyAndGradients) {
  const float u[3] = {0.3f, -1.2f, 0.7f}, mu[3] = {0.1f, -0.5f, 1.0f}, ls[3] = {-0.5f, 0.2f, -1.0f};
  double want = 0, h = 0;
  for (int j = 0; j < 3; ++j) {
    const double s = std::exp(double(ls[j]));
    want += -std::pow((u[j] - mu[j]) / s, 2) / 2 - std::log(s) - 0.5 * std::log(2 * M_PI);
    h += 0.5 * std::log(2 * M_PI * M_E * s * s);
  }
  EXPECT_NEAR(gaussian_log_prob(u, mu, ls, 3), want, 1e-6);  // float inputs
  EXPECT_NEAR(gaussian_entropy(ls, 3), h, 1e-9);
  float dmu[3] = {0, 0, 0};
  double dls[3] = {0, 0, 0};
  gaussian_log_prob_grad(u, mu, ls, 3, 1.0, dmu, dls);
  for (int j = 0; j < 3; ++j) {
    float m2[3] = {mu[0], mu[1], mu[2]}, l2[3] = {ls[0], ls[1], ls[2]};
    const float e = 1e-3f;
    m2[j] += e;
    const double up = gaussian_log_prob(u, m2, ls, 3);
    m2[j] -= 2 * e;
    const double down = gaussian_log_prob(u, m2, ls, 3);
    EXPECT_NEAR(dmu[j], (up - down) / (2 * e), 2e-3);
    l2[j] += e;
    const double lu = gaussian_log_prob(u, mu, l2, 3);
    l2[j] -= 2 * e;
    const double ld = gaussian_log_prob(u, mu, l2, 3);
    EXPECT_NEAR(dls[j], (lu - ld) / (2 * e), 2e-3);
  }
}

TEST(Distributions, TanhCorrectionIsTheLogJacobian) {
  const float u[3] = {0.0f, 1.5f, -4.0f};
  double want = 0;
  for (float x : u) want += std::log(1 - std::pow(std::tanh(double(x)), 2));
  EXPECT_NEAR(tanh_log_det(u, 3), want, 1e-9);
  // log p(a) for a = tanh(u): the density of a integrates to 1 over (-1, 1) (1-D check).
  const float mu = 0.4f, ls = -0.3f;
  double integral = 0;
  const int n = 200000;
  for (int i = 1; i < n; ++i) {
    const double a = -1 + 2.0 * i / n;
    const float uu = static_cast<float>(std::atanh(a));
    integral += std::exp(gaussian_log_prob(&uu, &mu, &ls, 1) - tanh_log_det(&uu, 1)) * (2.0 / n);
  }
  EXPECT_NEAR(integral, 1.0, 2e-3);
}

TEST(Distributions, CategoricalLogProbEntropyAndGradients) {
  const float z[5] = {0.5f, -1.0f, 2.0f, 0.0f, 0.3f};
  double lse = 0;
  for (float x : z) lse += std::exp(double(x));
  lse = std::log(lse);
  EXPECT_NEAR(categorical_log_prob(z, 5, 2), 2.0 - lse, 1e-9);
  double h = 0;
  for (float x : z) h -= std::exp(x - lse) * (x - lse);
  EXPECT_NEAR(categorical_entropy(z, 5), h, 1e-9);
  float dz[5] = {0, 0, 0, 0, 0};
  categorical_grads(z, 5, 2, 1.0, 0.5, dz);  // d(log p(2) + 0.5 H)/dz
  for (int i = 0; i < 5; ++i) {
    float zz[5];
    std::copy(z, z + 5, zz);
    const float e = 1e-3f;
    zz[i] += e;
    const double up = categorical_log_prob(zz, 5, 2) + 0.5 * categorical_entropy(zz, 5);
    zz[i] -= 2 * e;
    const double down = categorical_log_prob(zz, 5, 2) + 0.5 * categorical_entropy(zz, 5);
    EXPECT_NEAR(dz[i], (up - down) / (2 * e), 2e-3) << i;
  }
}

namespace {

// Beta(a, b)'s log density from std::lgamma (single-threaded here), the closed form of the header.
double beta_density_log(double x, double a, double b) {
  return (a - 1) * std::log(x) + (b - 1) * std::log(1 - x) - std::lgamma(a) - std::lgamma(b) + std::lgamma(a + b);
}

}  // namespace

TEST(Distributions, BetaLogProbEntropyAndGradients) {
  // Raw outputs (r_a, r_b) per dimension; a = 1 + softplus(r).
  const double row[6] = {0.3, -1.2, 2.5, 0.4, -3.0, -0.2};
  const double x[3] = {0.31, 0.8, 0.05};
  double want = 0;
  for (int j = 0; j < 3; ++j) {
    const double a = 1 + std::log1p(std::exp(row[2 * j])), b = 1 + std::log1p(std::exp(row[2 * j + 1]));
    want += beta_density_log(x[j], a, b);
    // The density integrates to 1 over (0, 1), and its entropy is -integral p log p.
    double mass = 0, h = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double v = (i + 0.5) / n, lp = beta_density_log(v, a, b);
      mass += std::exp(lp) / n;
      h -= std::exp(lp) * lp / n;
    }
    EXPECT_NEAR(mass, 1.0, 1e-4) << j;
    EXPECT_NEAR(beta_entropy(row + 2 * j, 1), h, 1e-4) << j;
  }
  EXPECT_NEAR(beta_log_prob(x, row, 3), want, 1e-9);
  double drow[6] = {0, 0, 0, 0, 0, 0};
  beta_grads(x, row, 3, 1.0, 0.5, drow);  // d(log p(x) + 0.5 H)/d row
  for (int i = 0; i < 6; ++i) {
    double r2[6];
    std::copy(row, row + 6, r2);
    const double e = 1e-5;
    r2[i] += e;
    const double up = beta_log_prob(x, r2, 3) + 0.5 * beta_entropy(r2, 3);
    r2[i] -= 2 * e;
    const double down = beta_log_prob(x, r2, 3) + 0.5 * beta_entropy(r2, 3);
    EXPECT_NEAR(drow[i], (up - down) / (2 * e), 1e-6) << i;
  }
}

TEST(Distributions, BetaSamplesHaveTheDistributionsMomentsAndMapOntoTheBounds) {
  const PolicyHead head(kerb::test::action_spec(2, 0, -2.f, 6.f), "beta");
  EXPECT_EQ(head.dim(), 4);
  EXPECT_EQ(head.action_width(), 2);
  EXPECT_EQ(head.log_std_size(), 0);
  const float row[4] = {1.5f, -0.5f, -2.0f, 3.0f};
  SamplingRng rng(11);
  const int n = 40000;
  double sum[2] = {0, 0}, sq[2] = {0, 0};
  float u[2];
  for (int i = 0; i < n; ++i) {
    head.sample(row, nullptr, rng, u);
    for (int j = 0; j < 2; ++j) {
      ASSERT_GT(u[j], 0.f);
      ASSERT_LT(u[j], 1.f);
      sum[j] += u[j], sq[j] += double(u[j]) * u[j];
    }
  }
  float mean_u[2], env[2];
  head.mode(row, mean_u);
  for (int j = 0; j < 2; ++j) {
    double a, b;
    beta_params(row, j, a, b);
    const double mean = a / (a + b), var = a * b / ((a + b) * (a + b) * (a + b + 1));
    EXPECT_NEAR(mean_u[j], mean, 1e-6) << j;  // the deterministic action is the mean
    const double m = sum[j] / n, v = sq[j] / n - m * m;
    EXPECT_NEAR(m, mean, 4 * std::sqrt(var / n)) << j;
    EXPECT_NEAR(v, var, 0.05 * var) << j;
  }
  const float ends[2] = {0.f, 1.f};
  head.env_action(ends, env);
  EXPECT_FLOAT_EQ(env[0], -2.f);
  EXPECT_FLOAT_EQ(env[1], 6.f);
  EXPECT_THROW(PolicyHead(kerb::test::action_spec(1, 0), "gamma"), std::invalid_argument);
}

// With beta_action "mode" the deterministic action is (a-1)/(a+b-2): inside the box like the mean
// for a, b > 1, but at its bound where b is 1 (which the mean never reaches).
TEST(Distributions, BetaModeIsTheDensitysPeakAndReachesTheBounds) {
  const PolicyHead mean_head(kerb::test::action_spec(2, 0, -1.f, 1.f), "beta");
  const PolicyHead mode_head(kerb::test::action_spec(2, 0, -1.f, 1.f), "beta", "mode");
  // dimension 0: a = 3, b = 2; dimension 1: a = 1 + softplus(40), b = 1 + softplus(-40) ~ 1
  const float row[4] = {static_cast<float>(std::log(std::exp(2.0) - 1)), static_cast<float>(std::log(std::exp(1.0) - 1)),
                        40.f, -40.f};
  float mean_u[2], mode_u[2], env[2];
  mean_head.mode(row, mean_u);
  mode_head.mode(row, mode_u);
  EXPECT_NEAR(mean_u[0], 3.0 / 5.0, 1e-6);
  EXPECT_NEAR(mode_u[0], 2.0 / 3.0, 1e-6);
  EXPECT_LT(mean_u[1], 0.98f);
  EXPECT_GT(mode_u[1], 1.f - 1e-6f);
  mode_head.env_action(mode_u, env);
  EXPECT_NEAR(env[1], 1.f, 1e-5);
  EXPECT_THROW(PolicyHead(kerb::test::action_spec(1, 0), "beta", "median"), std::invalid_argument);
}
