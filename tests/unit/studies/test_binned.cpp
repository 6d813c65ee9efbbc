// Binning a run's logs by step: which bin a row lands in, and how bins reduce.
#include <cmath>

#include <gtest/gtest.h>

#include "studies/binned.h"

using namespace kerb::studies;

TEST(Binned, RowsLandInTheBinTheirStepEnds) {
  // steps 1..100 -> bin 0, 101..200 -> bin 1; bin 2 is empty; a step past the budget is ignored.
  const std::vector<double> steps = {1, 100, 101, 150, 200, 401}, values = {1, 3, 10, 20, 30, 99};
  const auto mean = bin_rows(steps, values, 100, 3);
  ASSERT_EQ(mean.size(), 3u);
  EXPECT_EQ(mean[0], 2);
  EXPECT_EQ(mean[1], 20);
  EXPECT_TRUE(std::isnan(mean[2]));
  const auto mx = bin_rows(steps, values, 100, 3, BinReduce::kMax);
  EXPECT_EQ(mx[0], 3);
  EXPECT_EQ(mx[1], 30);
  EXPECT_EQ(bin_count(250, 100), 3);
  EXPECT_EQ(bin_count(200, 100), 2);
}

TEST(Binned, NonFiniteValuesAreSkippedAndAcrossRunsKeepsFiniteOnes) {
  const auto b = bin_rows({10, 20}, {NAN, 4}, 100, 1);
  EXPECT_EQ(b[0], 4);
  const std::vector<double> r1 = {1, NAN}, r2 = {3, 5};
  EXPECT_EQ(bin_across({&r1, &r2}, 0), (std::vector<double>{1, 3}));
  EXPECT_EQ(bin_across({&r1, &r2}, 1), (std::vector<double>{5}));
}

TEST(Binned, TheWeightDiagnosticReadsTheSecondLayerWhenThereIsOne) {
  const Diagnostic& w = plasticity_diagnostics()[1];
  ASSERT_EQ(w.column, "abs_w");
  EXPECT_EQ(diagnostic_column(w, {"step", "abs_w_pi1", "abs_w_pi2"}), "abs_w_pi2");
  EXPECT_EQ(diagnostic_column(w, {"step", "abs_w_pi1"}), "abs_w_pi1");
  EXPECT_EQ(diagnostic_column(plasticity_diagnostics()[0], {"step"}), "");  // a run from before the diagnostics
}
