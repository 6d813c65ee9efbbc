#include "studies/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace kerb::studies {

void validate(const CollapseRule& r) {
  auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(fmt::format("collapse rule: '{}' {}", field, what));
  };
  need(r.smooth >= 1, "smooth", "must be >= 1 (evaluations in the trailing mean)");
  need(r.final_window >= 1, "final_window", "must be >= 1 (evaluations in the final mean)");
  need(std::isfinite(r.threshold), "threshold", "must be a finite return");
  need(std::isfinite(r.floor), "floor", "must be a finite return");
  need(r.delta > 0 && r.delta < 1, "delta", "must be in (0, 1)");
  need(r.cvar_alpha > 0 && r.cvar_alpha <= 1, "cvar_alpha", "must be in (0, 1]");
  need(r.threshold > r.floor, "threshold", "must be above 'floor' (the return of nothing learned)");
}

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::kHealthy: return "healthy";
    case Verdict::kCollapsed: return "collapsed";
    case Verdict::kNotLearning: return "not_learning";
  }
  return "?";
}

std::vector<double> trailing_mean(const std::vector<double>& values, int window) {
  std::vector<double> out(values.size());
  double sum = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sum += values[i];
    if (i >= std::size_t(window)) sum -= values[i - window];
    out[i] = sum / double(std::min<std::size_t>(i + 1, window));
  }
  return out;
}

CurveMetrics curve_metrics(const std::vector<double>& steps, const std::vector<double>& values,
                           const CollapseRule& rule) {
  validate(rule);
  const std::size_t n = values.size();
  if (n == 0 || steps.size() != n) throw std::invalid_argument("curve_metrics: steps and values need the same non-zero length");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i]) || !std::isfinite(steps[i]))
      throw std::invalid_argument(fmt::format("curve_metrics: evaluation {} is not finite", i));
    if (i > 0 && !(steps[i] > steps[i - 1]))
      throw std::invalid_argument(fmt::format("curve_metrics: steps must increase (evaluation {})", i));
  }
  CurveMetrics m;
  m.evaluations = int(n);
  const std::vector<double> s = trailing_mean(values, rule.smooth);
  const auto peak_it = std::max_element(s.begin(), s.end());
  m.peak = *peak_it;
  m.time_of_peak = steps[std::size_t(peak_it - s.begin())];

  const std::size_t w = std::min<std::size_t>(rule.final_window, n);
  double tail = 0;
  for (std::size_t i = n - w; i < n; ++i) tail += values[i];
  m.final = tail / double(w);

  if (n == 1) {
    m.auc = values[0];
  } else {
    double area = 0;
    for (std::size_t i = 1; i < n; ++i) area += 0.5 * (values[i] + values[i - 1]) * (steps[i] - steps[i - 1]);
    m.auc = area / (steps[n - 1] - steps[0]);
  }

  m.drop_from_peak = std::max(0.0, m.peak - m.final);
  m.rel_drop = m.peak > rule.floor ? m.drop_from_peak / (m.peak - rule.floor) : 0.0;

  std::vector<double> dd(n);
  double running_max = s[0];
  for (std::size_t i = 0; i < n; ++i) {
    running_max = std::max(running_max, s[i]);
    dd[i] = running_max - s[i];
  }
  m.max_drawdown = *std::max_element(dd.begin(), dd.end());
  const std::size_t k = std::max<std::size_t>(1, std::size_t(std::ceil(rule.cvar_alpha * double(n) - 1e-12)));
  std::partial_sort(dd.begin(), dd.begin() + k, dd.end(), std::greater<>());
  double worst = 0;
  for (std::size_t i = 0; i < k; ++i) worst += dd[i];
  m.cvar_drawdown = worst / double(k);

  if (m.peak < rule.threshold)
    m.verdict = Verdict::kNotLearning;
  else if (m.final < m.peak - rule.delta * (m.peak - rule.floor))
    m.verdict = Verdict::kCollapsed;
  else
    m.verdict = Verdict::kHealthy;
  return m;
}

std::string explain(const CurveMetrics& m, const CollapseRule& rule) {
  const double bar = m.peak - rule.delta * (m.peak - rule.floor);
  switch (m.verdict) {
    case Verdict::kNotLearning:
      return fmt::format("not learning: smoothed peak {:.1f} (at step {:.0f}) never reached the threshold {:.1f}",
                         m.peak, m.time_of_peak, rule.threshold);
    case Verdict::kCollapsed:
      return fmt::format(
          "collapsed: final mean {:.1f} (last {} evaluations) is below {:.1f} = peak {:.1f} (step {:.0f}) - delta {} x "
          "(peak - floor {:.1f}); drop {:.1f} = {:.0f}% of the gain",
          m.final, rule.final_window, bar, m.peak, m.time_of_peak, rule.delta, rule.floor, m.drop_from_peak,
          100 * m.rel_drop);
    case Verdict::kHealthy:
      return fmt::format("healthy: peak {:.1f} (step {:.0f}) >= threshold {:.1f}; final {:.1f} >= {:.1f}", m.peak,
                         m.time_of_peak, rule.threshold, m.final, bar);
  }
  return {};
}

}  // namespace kerb::studies
