#pragma once
// A sum tree over n non-negative priorities: set and read one in O(log n), the total in O(1), and
// the leaf where a running sum crosses u (proportional sampling: u uniform in [0, total) picks leaf
// i with probability p_i / total). Each inner node is recomputed as the sum of its two children, never
// adjusted by a difference, so the tree is a function of its leaves alone: rebuilding it from saved
// leaves gives the same sums to the bit, and rounding never accumulates.
#include <cstddef>
#include <vector>

#include "util/binary_io.h"

namespace kerb::dqn {

class SumTree {
 public:
  explicit SumTree(std::size_t n);
  std::size_t size() const { return n_; }
  void set(std::size_t i, double p);  // p >= 0 and finite, else std::invalid_argument
  double get(std::size_t i) const { return node_[leaves_ + i]; }
  double total() const { return node_[1]; }
  std::size_t nonzero() const { return nonzero_; }
  // The leaf i with prefix(i) <= u < prefix(i) + p_i, where prefix(i) is the sum of the leaves before
  // it; u is clamped into [0, total), and a leaf of priority 0 is never returned. Needs total() > 0.
  std::size_t find(double u) const;

  void save(util::BinaryWriter& w) const;
  // Reads the leaves and rebuilds the sums; throws (through the reader) on a bad size or value.
  void load(util::BinaryReader& r);

 private:
  void rebuild();
  std::size_t n_, leaves_;     // leaves_: the first leaf's node index (a power of two)
  std::vector<double> node_;   // node_[1] is the root; node k's children are 2k and 2k+1
  std::size_t nonzero_ = 0;
};

}  // namespace kerb::dqn
