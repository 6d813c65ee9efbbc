#pragma once
// Order statistics of a sorted sample, as numpy and scipy define them, shared by the eval commands'
// score summaries and the studies' statistics.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

namespace kerb::util {

// The q-quantile (q in [0, 1]) of a sorted, non-empty sample: linear interpolation between order
// statistics, numpy.percentile's default.
inline double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[j] - sorted[i]);
}

// The interquartile mean of a sorted, non-empty sample: floor(n/4) values cut at each end, as
// scipy.stats.trim_mean(x, 0.25).
inline double iqm_of_sorted(const std::vector<double>& sorted) {
  const std::size_t cut = sorted.size() / 4;
  return std::accumulate(sorted.begin() + cut, sorted.end() - cut, 0.0) / static_cast<double>(sorted.size() - 2 * cut);
}

}  // namespace kerb::util
