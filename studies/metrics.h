#pragma once
// Collapse metrics of one learning curve: the evaluation returns of a run at increasing agent
// steps. Every number has one definition, stated here; the study report, `study tune` and the
// collapse regression tests all use these and nothing else.
//
//   smoothed s_i    trailing mean of the last `smooth` evaluations (what was known at step i)
//   peak            max_i s_i;  time_of_peak its step (first one on ties)
//   final           mean of the last `final_window` raw evaluations
//   auc             trapezoid area under the raw curve / (last step - first step): the curve's
//                   average level, in return units (rewards early *and* sustained performance)
//   drop_from_peak  max(0, peak - final);  rel_drop = drop / (peak - floor)
//   drawdown_i      max_{j<=i} s_j - s_i  (Chan et al. 2020, on the smoothed curve)
//   max_drawdown    max_i drawdown_i
//   cvar_drawdown   mean of the worst ceil(cvar_alpha * n) drawdowns (the largest; at least one)
//   verdict         not_learning  when peak < threshold (never reached the bar);
//                   collapsed     when peak >= threshold and final < peak - delta * (peak - floor);
//                   healthy       otherwise.
// With floor = 0 the collapse rule is "final below (1 - delta) x peak"; for tasks with negative
// returns (Pendulum) floor is the return of a policy that has learned nothing.
#include <string>
#include <vector>

namespace kerb::studies {

struct CollapseRule {
  int smooth = 3;             // evaluations in the trailing mean
  int final_window = 3;       // evaluations in the final mean
  double threshold = 0;       // the peak a run must reach to count as learning
  double delta = 0.3;         // tolerated fraction of (peak - floor) lost by the end
  double floor = 0;           // the return of "nothing learned"
  double cvar_alpha = 0.05;   // Chan et al.'s default
};
void validate(const CollapseRule& r);  // throws std::invalid_argument naming the field

enum class Verdict { kHealthy, kCollapsed, kNotLearning };
std::string to_string(Verdict v);

struct CurveMetrics {
  double peak = 0, time_of_peak = 0, final = 0, auc = 0;
  double drop_from_peak = 0, rel_drop = 0, max_drawdown = 0, cvar_drawdown = 0;
  Verdict verdict = Verdict::kNotLearning;
  int evaluations = 0;
};

// steps strictly increasing, values finite, both the same non-zero length; else invalid_argument.
std::vector<double> trailing_mean(const std::vector<double>& values, int window);
CurveMetrics curve_metrics(const std::vector<double>& steps, const std::vector<double>& values,
                           const CollapseRule& rule);

// One sentence a developer can act on: the verdict, the numbers behind it and the rule.
std::string explain(const CurveMetrics& m, const CollapseRule& rule);

}  // namespace kerb::studies
