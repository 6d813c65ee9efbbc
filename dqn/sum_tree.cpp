#include "dqn/sum_tree.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kerb::dqn {

SumTree::SumTree(std::size_t n) : n_(n), leaves_(1) {
  if (n == 0) throw std::invalid_argument("a sum tree needs at least one leaf");
  while (leaves_ < n) leaves_ *= 2;
  node_.assign(2 * leaves_, 0.0);
}

void SumTree::set(std::size_t i, double p) {
  if (i >= n_) throw std::invalid_argument("sum tree: leaf " + std::to_string(i) + " of " + std::to_string(n_));
  if (!(p >= 0) || !std::isfinite(p)) throw std::invalid_argument("sum tree: priority must be finite and >= 0");
  std::size_t k = leaves_ + i;
  nonzero_ += (p > 0) - (node_[k] > 0);
  node_[k] = p;
  for (k /= 2; k >= 1; k /= 2) node_[k] = node_[2 * k] + node_[2 * k + 1];
}

std::size_t SumTree::find(double u) const {
  if (!(total() > 0)) throw std::logic_error("sum tree: sampling from an empty tree");
  u = std::clamp(u, 0.0, total());
  std::size_t k = 1;
  while (k < leaves_) {
    const double left = node_[2 * k];
    // Rounding can leave u at or past a subtree's sum; an empty right subtree is never entered.
    if (u < left || node_[2 * k + 1] <= 0) {
      k = 2 * k;
    } else {
      u -= left;
      k = 2 * k + 1;
    }
  }
  return k - leaves_;
}

void SumTree::rebuild() {
  for (std::size_t k = leaves_ - 1; k >= 1; --k) node_[k] = node_[2 * k] + node_[2 * k + 1];
  nonzero_ = 0;
  for (std::size_t i = 0; i < n_; ++i) nonzero_ += node_[leaves_ + i] > 0;
}

void SumTree::save(util::BinaryWriter& w) const {
  w.pod(static_cast<std::uint64_t>(n_));
  w.bytes(node_.data() + leaves_, n_ * sizeof(double));
}

void SumTree::load(util::BinaryReader& r) {
  if (r.pod<std::uint64_t>("priorities") != n_) r.fail("for another replay size (priorities)");
  r.bytes(node_.data() + leaves_, n_ * sizeof(double), "priorities");
  for (std::size_t i = 0; i < n_; ++i)
    if (!(node_[leaves_ + i] >= 0) || !std::isfinite(node_[leaves_ + i])) r.fail("corrupted (a priority)");
  rebuild();
}

}  // namespace kerb::dqn
