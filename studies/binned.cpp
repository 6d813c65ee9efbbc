#include "studies/binned.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kerb::studies {

int bin_count(long budget, long width) { return width > 0 ? static_cast<int>((budget + width - 1) / width) : 0; }

std::vector<double> bin_rows(const std::vector<double>& steps, const std::vector<double>& values, long width,
                             int bins, BinReduce reduce) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> acc(static_cast<std::size_t>(std::max(bins, 0)), nan);
  std::vector<int> n(acc.size(), 0);
  for (std::size_t i = 0; i < steps.size() && i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || steps[i] <= 0) continue;
    const long b = (static_cast<long>(steps[i]) - 1) / width;
    if (b < 0 || b >= bins) continue;
    double& a = acc[static_cast<std::size_t>(b)];
    if (n[static_cast<std::size_t>(b)]++ == 0) a = values[i];
    else a = reduce == BinReduce::kMax ? std::max(a, values[i]) : a + values[i];
  }
  if (reduce == BinReduce::kMean)
    for (std::size_t b = 0; b < acc.size(); ++b)
      if (n[b] > 0) acc[b] /= n[b];
  return acc;
}

const std::vector<Diagnostic>& plasticity_diagnostics() {
  static const std::vector<Diagnostic> d = {
      {"dead_frac", "policy dead units (active on <= 1% of recent inputs)", "fraction", BinReduce::kMean},
      {"abs_w", "mean |W| of the policy's second layer", "mean |w|", BinReduce::kMean},
      {"approx_rank", "approximate rank, last hidden layer (99% of sum of s.v.)", "units", BinReduce::kMean},
      {"effective_rank", "effective rank, last hidden layer", "units", BinReduce::kMean},
      {"weight_change", "largest policy weight change per update, sum |dW|", "sum |dW|",
       BinReduce::kMax},
      {"max_step_over_lr", "largest Adam step per update / lr", "max |step| / lr", BinReduce::kMax},
  };
  return d;
}

std::string diagnostic_column(const Diagnostic& d, const std::vector<std::string>& header) {
  auto has = [&](const std::string& c) { return std::find(header.begin(), header.end(), c) != header.end(); };
  if (d.column != "abs_w") return has(d.column) ? d.column : "";
  for (const char* c : {"abs_w_pi2", "abs_w_pi1"})
    if (has(c)) return c;
  return "";
}

std::vector<double> bin_across(const std::vector<const std::vector<double>*>& runs, std::size_t bin) {
  std::vector<double> v;
  for (const auto* r : runs)
    if (bin < r->size() && std::isfinite((*r)[bin])) v.push_back((*r)[bin]);
  return v;
}

}  // namespace kerb::studies
