#include "studies/stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "util/order_stats.h"

namespace kerb::studies {
namespace {

void check_options(const BootstrapOptions& o) {
  if (o.reps < 100) throw std::invalid_argument("bootstrap: 'reps' must be >= 100");
  if (!(o.confidence > 0 && o.confidence < 1)) throw std::invalid_argument("bootstrap: 'confidence' must be in (0, 1)");
}

Interval from_replicates(double point, std::vector<double> reps, double confidence) {
  std::sort(reps.begin(), reps.end());
  const double a = (1 - confidence) / 2;
  return {point, util::quantile_of_sorted(reps, a), util::quantile_of_sorted(reps, 1 - a)};
}

void resample(const std::vector<double>& x, std::vector<double>& out, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  out.resize(x.size());
  for (auto& v : out) v = x[pick(rng)];
}

}  // namespace

double mean(const std::vector<double>& x) {
  if (x.empty()) throw std::invalid_argument("mean of no values");
  return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
}

double iqm(std::vector<double> x) {
  if (x.empty()) throw std::invalid_argument("iqm of no values");
  std::sort(x.begin(), x.end());
  return util::iqm_of_sorted(x);
}

Interval bootstrap_ci(const std::vector<double>& x, const Statistic& stat, const BootstrapOptions& opt) {
  check_options(opt);
  if (x.empty()) throw std::invalid_argument("bootstrap of no values");
  std::mt19937_64 rng(opt.seed);
  std::vector<double> reps(opt.reps), sample;
  for (auto& r : reps) {
    resample(x, sample, rng);
    r = stat(sample);
  }
  return from_replicates(stat(x), std::move(reps), opt.confidence);
}

double normal_quantile_two_sided(double confidence) {
  // Solve erf(z / sqrt 2) = confidence by bisection: exact enough, no table.
  double lo = 0, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval wilson_ci(int k, int n, double confidence) {
  if (n <= 0 || k < 0 || k > n) throw std::invalid_argument("wilson_ci needs 0 <= k <= n, n > 0");
  const double z = normal_quantile_two_sided(confidence), p = double(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n));
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double prob_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) throw std::invalid_argument("prob_improvement of an empty sample");
  double u = 0;
  for (double a : x)
    for (double b : y) u += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
  return u / double(x.size() * y.size());
}

Interval prob_improvement_ci(const std::vector<double>& x, const std::vector<double>& y, const BootstrapOptions& opt) {
  check_options(opt);
  std::mt19937_64 rng(opt.seed);
  std::vector<double> reps(opt.reps), sx, sy;
  for (auto& r : reps) {
    resample(x, sx, rng);
    resample(y, sy, rng);
    r = prob_improvement(sx, sy);
  }
  return from_replicates(prob_improvement(x, y), std::move(reps), opt.confidence);
}

}  // namespace kerb::studies
