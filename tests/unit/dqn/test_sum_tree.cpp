// The sum tree behind prioritized replay: totals after updates, the leaf a prefix sum lands in,
// sampling frequencies proportional to priority, and a save/load that rebuilds the same sums.
#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "dqn/sum_tree.h"

using kerb::dqn::SumTree;

TEST(SumTree, TotalsFollowUpdates) {
  SumTree t(5);  // not a power of two: the padding leaves stay 0
  for (std::size_t i = 0; i < 5; ++i) t.set(i, static_cast<double>(i + 1));
  EXPECT_DOUBLE_EQ(t.total(), 15.0);
  EXPECT_EQ(t.nonzero(), 5u);
  t.set(2, 0.5);
  EXPECT_DOUBLE_EQ(t.total(), 12.5);
  EXPECT_DOUBLE_EQ(t.get(2), 0.5);
  t.set(4, 0);
  EXPECT_DOUBLE_EQ(t.total(), 7.5);
  EXPECT_EQ(t.nonzero(), 4u);
  EXPECT_THROW(t.set(5, 1.0), std::invalid_argument);
  EXPECT_THROW(t.set(0, -1.0), std::invalid_argument);
  EXPECT_THROW(t.set(0, NAN), std::invalid_argument);
}

TEST(SumTree, FindReturnsTheLeafAPrefixSumLandsIn) {
  SumTree t(4);
  t.set(0, 1), t.set(1, 0), t.set(2, 2), t.set(3, 1);  // prefix sums 0, 1, 1, 3, 4
  EXPECT_EQ(t.find(0.0), 0u);
  EXPECT_EQ(t.find(0.999), 0u);
  EXPECT_EQ(t.find(1.0), 2u);  // leaf 1 has priority 0 and is never returned
  EXPECT_EQ(t.find(2.999), 2u);
  EXPECT_EQ(t.find(3.0), 3u);
  EXPECT_EQ(t.find(4.0), 3u);   // clamped: the last leaf with priority
  EXPECT_EQ(t.find(99.0), 3u);
  t.set(3, 0);
  EXPECT_EQ(t.find(3.5), 2u);  // past the end, an empty right subtree is not entered
  SumTree empty(3);
  EXPECT_THROW(empty.find(0.0), std::logic_error);
}

TEST(SumTree, SamplesInProportionToPriority) {
  const std::vector<double> p = {1, 2, 3, 0, 4, 10};
  SumTree t(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) t.set(i, p[i]);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, t.total());
  const int n = 200'000;
  std::vector<int> count(p.size(), 0);
  for (int k = 0; k < n; ++k) ++count[t.find(u(rng))];
  EXPECT_EQ(count[3], 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double expect = n * p[i] / 20.0;
    const double sd = std::sqrt(expect * (1 - p[i] / 20.0));
    EXPECT_NEAR(count[i], expect, 5 * sd + 1e-9) << "leaf " << i;
  }
}

TEST(SumTree, SaveAndLoadRebuildTheSameSums) {
  SumTree a(37);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) a.set(rng() % 37, u(rng) < 0.2 ? 0.0 : u(rng));
  std::stringstream s;
  kerb::util::BinaryWriter w(s);
  a.save(w);
  w.finish("tree");
  SumTree b(37);
  kerb::util::BinaryReader r(s, "tree");
  b.load(r);
  r.finish();
  EXPECT_EQ(a.total(), b.total());  // bit for bit: every inner node is the sum of its children
  EXPECT_EQ(a.nonzero(), b.nonzero());
  for (double x : {0.0, 0.3 * a.total(), 0.77 * a.total()}) EXPECT_EQ(a.find(x), b.find(x));
  SumTree other(36);
  std::stringstream s2(s.str());
  kerb::util::BinaryReader r2(s2, "tree");
  EXPECT_THROW(other.load(r2), std::runtime_error);
}
