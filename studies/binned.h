#pragma once
// A run's logs on a grid of step bins, so that runs can be averaged bin by bin (Dohare et al. plot
// training-episode returns this way, binned per 250K steps). Bin b holds the rows whose step s
// (agent steps done when the row was written) satisfies b * width < s <= (b + 1) * width; a bin
// with no row is NaN.
//
// The per-update diagnostics a study report draws, and how each bin reduces its updates: the
// spikes (Adam's largest step, the weight change) by their maximum, the levels by their mean.
#include <string>
#include <vector>

namespace kerb::studies {

enum class BinReduce { kMean, kMax };

std::vector<double> bin_rows(const std::vector<double>& steps, const std::vector<double>& values, long width,
                             int bins, BinReduce reduce = BinReduce::kMean);
int bin_count(long budget, long width);  // ceil(budget / width)

struct Diagnostic {
  std::string column, title, unit;
  BinReduce reduce;
};
// dead units, mean |W| of the policy's second layer (Dohare's plot: the 256x256 one), approximate
// and effective rank, weight change per update, Adam's max step / lr.
const std::vector<Diagnostic>& plasticity_diagnostics();
// The updates.csv column a diagnostic reads in a run whose header is `header` (the second weight
// layer when the network has one, else the first); empty when the run logged none.
std::string diagnostic_column(const Diagnostic& d, const std::vector<std::string>& header);

// Finite values of one bin across runs (each run a vector of bins).
std::vector<double> bin_across(const std::vector<const std::vector<double>*>& runs, std::size_t bin);

}  // namespace kerb::studies
