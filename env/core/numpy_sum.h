#pragma once
// np.sum over a contiguous float64 array, in numpy's own order (pairwise_sum in numpy's
// loops_utils.h): a plain loop below 8 elements, eight running sums combined as a tree up to 128,
// halves recursively beyond. Sums of the same numbers in another order can differ in the last bit,
// and Gymnasium's costs are such sums.
#include <cstddef>

namespace kerb::env {

inline double numpy_sum(const double* a, std::size_t n) {
  if (n < 8) {
    double s = 0.;
    for (std::size_t i = 0; i < n; ++i) s += a[i];
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - (n % 8); i += 8)
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += a[i];
    return s;
  }
  std::size_t half = n / 2;
  half -= half % 8;
  return numpy_sum(a, half) + numpy_sum(a + half, n - half);
}

}  // namespace kerb::env
