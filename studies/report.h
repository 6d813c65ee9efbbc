#pragma once
// `study report`: everything a study's finished runs say, rebuilt from the files on disk.
//   summary.md   per-config table (IQM and mean of final and peak with stratified-bootstrap CIs,
//                AUC, drop from peak, drawdowns, collapse rate with a Wilson CI, probability of
//                improvement over the baseline, update-size diagnostics) and a per-run table
//   summary.csv  the per-config table;  runs.csv  one row per run with its metrics and verdict
//   runs/<id>.csv  each run's evaluation curve with its smoothed value and drawdown
//   curves.png   per config IQM across seeds with its CI band, each seed faint
//   collapse_rate.png, update_max_step.png, update_frac_exceeds.png
// With the study's train_bin, also (studies/binned.h): train_curves.png and train_curves.csv, the
// training-episode returns per bin (mean over seeds with a bootstrap CI, Dohare's plot) judged by
// the same collapse rule counted in bins; diag_<name>.png and diagnostics.csv, each plasticity
// diagnostic per bin per config with its CI; and their tables in summary.md.
#include <iosfwd>
#include <string>
#include <vector>

#include "studies/manifest.h"
#include "studies/metrics.h"
#include "studies/spec.h"
#include "studies/stats.h"

namespace kerb::studies {

struct RunCurve {
  std::string id, config;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::kDone;
  std::vector<double> steps, values;  // eval.csv: agent step, mean return on the held-out tracks
  CurveMetrics metrics;
  // updates.csv diagnostics (means over updates; traces per update)
  double mean_max_step_over_lr = 0, max_max_step_over_lr = 0, mean_frac_exceeds = 0;
  std::vector<double> update_steps, max_step_over_lr, frac_exceeds;
  // With train_bin > 0: training-episode returns and each plasticity diagnostic per bin (NaN: none).
  std::vector<double> train_binned, train_bin_steps;
  CurveMetrics train_metrics;
  std::vector<std::vector<double>> diag_binned;  // parallel to plasticity_diagnostics()
};

// A ppo-train run directory's curve and metrics. Throws naming the file when it has no evaluations.
// train_bin > 0 also bins episodes.csv and updates.csv over [0, budget].
RunCurve load_run_curve(const std::string& dir, const CollapseRule& rule, long train_bin = 0, long budget = 0);

struct ConfigSummary {
  std::string name;
  int runs = 0, collapsed = 0, not_learning = 0, diverged = 0;
  Interval final_iqm, final_mean, peak_iqm, peak_mean, auc_iqm, drop_iqm, collapse_rate, p_improve;
  double max_drawdown_mean = 0, cvar_drawdown_mean = 0, max_step_over_lr = 0, frac_exceeds = 0;
  // With train_bin: the binned training curve's final and peak (means over seeds) and its verdicts;
  // each diagnostic's first and last bin (means over seeds).
  bool binned = false;
  Interval train_final, train_peak, train_collapse_rate;
  int train_collapsed = 0, train_not_learning = 0;
  std::vector<Interval> diag_first, diag_last;
};

struct StudyReport {
  std::vector<RunCurve> runs;            // finished runs only
  std::vector<ConfigSummary> configs;    // in the study's order; configs with no finished run are left out
  int unfinished = 0;
};

StudyReport build_report(const StudySpec& spec);
ConfigSummary summarise(const std::string& name, const std::vector<const RunCurve*>& runs,
                        const std::vector<const RunCurve*>& baseline, const BootstrapOptions& boot);
void write_report(const StudySpec& spec, std::ostream& log);

}  // namespace kerb::studies
