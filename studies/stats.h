#pragma once
// Seed statistics as rliable states them (Agarwal et al. 2021), for one task: every config is one
// stratum, so the stratified bootstrap resamples runs with replacement within each config.
//   iqm          mean of the middle 50% (scipy.stats.trim_mean(x, 0.25): floor(n/4) cut each end)
//   bootstrap_ci percentile interval of a statistic over `reps` resamples (deterministic seed)
//   wilson_ci    Wilson score interval of a proportion k/n (the collapse rate)
//   prob_improvement  P(X > Y) = Mann-Whitney U / (nx ny), ties count 1/2; its CI resamples X
//                and Y independently
#include <cstdint>
#include <functional>
#include <vector>

namespace kerb::studies {

struct Interval {
  double point = 0, lo = 0, hi = 0;
};

struct BootstrapOptions {
  int reps = 10000;
  double confidence = 0.95;
  std::uint64_t seed = 0;
};

double mean(const std::vector<double>& x);
double iqm(std::vector<double> x);
using Statistic = std::function<double(const std::vector<double>&)>;
Interval bootstrap_ci(const std::vector<double>& x, const Statistic& stat, const BootstrapOptions& opt);
Interval wilson_ci(int k, int n, double confidence = 0.95);
double prob_improvement(const std::vector<double>& x, const std::vector<double>& y);
Interval prob_improvement_ci(const std::vector<double>& x, const std::vector<double>& y, const BootstrapOptions& opt);
// Two-sided standard-normal quantile for a confidence level (0.95 -> 1.95996...).
double normal_quantile_two_sided(double confidence);

}  // namespace kerb::studies
