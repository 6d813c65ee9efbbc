#include "studies/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "util/csv_table.h"
#include "util/plot.h"
#include "util/provenance.h"
#include "studies/binned.h"
#include "studies/runner.h"

namespace fs = std::filesystem;

namespace kerb::studies {
namespace {

const cv::Scalar kPalette[] = {{200, 90, 40}, {40, 60, 200}, {60, 160, 60}, {160, 60, 160},
                               {30, 150, 220}, {120, 120, 20}, {90, 90, 90}, {200, 160, 40}};

cv::Scalar palette(std::size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }
cv::Scalar faint(cv::Scalar c) { return {c[0] * 0.35 + 255 * 0.65, c[1] * 0.35 + 255 * 0.65, c[2] * 0.35 + 255 * 0.65}; }

std::string ci(const Interval& i, const char* f = "{:.1f}") {
  return fmt::format(fmt::runtime(std::string(f) + " [" + f + ", " + f + "]"), i.point, i.lo, i.hi);
}

std::vector<double> metric_of(const std::vector<const RunCurve*>& runs, double CurveMetrics::*field) {
  std::vector<double> v;
  for (const auto* r : runs) v.push_back(r->metrics.*field);
  return v;
}

// Per config, the mean over seeds of a per-update trace, smoothed over ~2% of training.
util::Series mean_trace(const std::string& label, const std::vector<const RunCurve*>& runs,
                       std::vector<double> RunCurve::*trace, cv::Scalar color) {
  util::Series s{label, {}, {}, color, 2, {}, {}};
  std::size_t n = SIZE_MAX;
  for (const auto* r : runs) n = std::min(n, (r->*trace).size());
  if (runs.empty() || n == 0 || n == SIZE_MAX) return s;
  std::vector<double> avg(n, 0.0);
  for (const auto* r : runs)
    for (std::size_t i = 0; i < n; ++i) avg[i] += (r->*trace)[i] / double(runs.size());
  s.y = trailing_mean(avg, std::max<int>(1, int(n / 50)));
  s.x.assign(runs[0]->update_steps.begin(), runs[0]->update_steps.begin() + long(n));
  return s;
}

// A run's log, kept as it is or gzipped (FILE.gz) once the run finished.
bool logged(const std::string& path) { return fs::exists(path) || fs::exists(path + ".gz"); }

// The run's training returns and diagnostics per bin, and the collapse rule on the binned returns.
void bin_run(const std::string& dir, const CollapseRule& rule, long width, long budget, RunCurve& rc) {
  const int bins = bin_count(budget, width);
  const auto ep = util::read_csv_table(dir + "/episodes.csv");
  rc.train_binned = bin_rows(ep.col("step"), ep.col("return"), width, bins);
  std::vector<double> x, y;
  for (int b = 0; b < bins; ++b) {
    rc.train_bin_steps.push_back(static_cast<double>(std::min<long>((b + 1L) * width, budget)));
    if (std::isfinite(rc.train_binned[b])) x.push_back(rc.train_bin_steps.back()), y.push_back(rc.train_binned[b]);
  }
  if (!y.empty()) rc.train_metrics = curve_metrics(x, y, rule);
  rc.diag_binned.assign(plasticity_diagnostics().size(), std::vector<double>(bins, std::nan("")));
  if (!logged(dir + "/updates.csv")) return;
  const auto up = util::read_csv_table(dir + "/updates.csv");
  for (std::size_t k = 0; k < plasticity_diagnostics().size(); ++k) {
    const auto& d = plasticity_diagnostics()[k];
    const std::string col = diagnostic_column(d, up.header);
    if (!col.empty()) rc.diag_binned[k] = bin_rows(up.col("step"), up.col(col), width, bins, d.reduce);
  }
}

// Mean over runs per bin with a bootstrap CI band: the aggregate line of a binned plot.
util::Series binned_band(const std::string& label, const std::vector<const std::vector<double>*>& runs,
                        const std::vector<double>& steps, cv::Scalar color, BootstrapOptions boot) {
  util::Series s{label, {}, {}, color, 2, {}, {}};
  boot.reps = std::min(boot.reps, 2000);  // per point: a band, not a headline number
  for (std::size_t b = 0; b < steps.size(); ++b) {
    const auto v = bin_across(runs, b);
    if (v.empty()) continue;
    const Interval iv = bootstrap_ci(v, [](const std::vector<double>& x) { return mean(x); }, boot);
    s.x.push_back(steps[b]), s.y.push_back(iv.point), s.y_lo.push_back(iv.lo), s.y_hi.push_back(iv.hi);
  }
  return s;
}

// The first and the last bin with a value in every run (the runs' common span).
std::pair<long, long> common_bins(const std::vector<const std::vector<double>*>& runs) {
  long first = -1, last = -1;
  if (runs.empty()) return {first, last};
  for (std::size_t b = 0; b < runs[0]->size(); ++b)
    if (bin_across(runs, b).size() == runs.size()) {
      if (first < 0) first = static_cast<long>(b);
      last = static_cast<long>(b);
    }
  return {first, last};
}

std::vector<const RunCurve*> runs_of(const StudyReport& rep, const std::string& config) {
  std::vector<const RunCurve*> v;
  for (const auto& r : rep.runs)
    if (r.config == config) v.push_back(&r);
  return v;
}

// P(a run of the row's config ends higher than one of the column's), every pair of configs.
std::string pairwise_table(const StudySpec& spec, const StudyReport& rep) {
  if (rep.configs.size() < 2) return "";
  std::string md = fmt::format(
      "### P(improvement) between configs\n\nP(row > column): the probability that a run of the row's config ends "
      "(final score) higher than a run of the column's, with its {:.0f}% bootstrap CI.\n\n| | ",
      100 * spec.bootstrap.confidence);
  for (const auto& c : rep.configs) md += c.name + " | ";
  md += "\n|---|" + [&] {
    std::string d;
    for (std::size_t i = 0; i < rep.configs.size(); ++i) d += "---|";
    return d;
  }() + "\n";
  for (const auto& a : rep.configs) {
    md += "| " + a.name + " | ";
    const auto fa = metric_of(runs_of(rep, a.name), &CurveMetrics::final);
    for (const auto& b : rep.configs) {
      if (a.name == b.name) {
        md += "- | ";
        continue;
      }
      md += ci(prob_improvement_ci(fa, metric_of(runs_of(rep, b.name), &CurveMetrics::final), spec.bootstrap), "{:.2f}") +
            " | ";
    }
    md += "\n";
  }
  return md + "\n";
}

std::string binned_tables(const StudySpec& spec, const StudyReport& rep) {
  const auto& rule = spec.collapse;
  const int pct = int(std::lround(100 * spec.bootstrap.confidence));
  std::string md = fmt::format(
      "## Training-episode returns per {} steps\n\nDohare et al.'s measure: the returns of the training episodes "
      "(stochastic policy), averaged within bins of {} agent steps by the step each episode ended at, then over "
      "seeds, with a {}% bootstrap CI of the mean. The collapse rule above is applied to each run's binned curve, "
      "its windows counted in bins (smoothed over {}, final = the last {}).\n\n"
      "| config | runs | final [{}% CI] | peak [CI] | collapsed [CI] | not learning |\n|---|---|---|---|---|---|\n",
      spec.train_bin, spec.train_bin, pct, rule.smooth, rule.final_window, pct);
  for (const auto& c : rep.configs)
    md += fmt::format("| {} | {} | {} | {} | {}/{} = {} | {} |\n", c.name, c.runs, ci(c.train_final), ci(c.train_peak),
                      c.train_collapsed, c.runs, ci(c.train_collapse_rate, "{:.2f}"), c.train_not_learning);
  md += "\n![training returns](train_curves.png)\n\n## Plasticity diagnostics\n\nPer update (ppo/plasticity.h), "
        "binned like the returns; each cell is the first bin -> the last bin, means over seeds with the last bin's "
        "CI.\n\n| config |";
  const auto& diags = plasticity_diagnostics();
  for (const auto& d : diags) md += " " + d.column + " |";
  md += "\n|---|";
  for (std::size_t k = 0; k < diags.size(); ++k) md += "---|";
  md += "\n";
  for (const auto& c : rep.configs) {
    md += "| " + c.name + " |";
    for (std::size_t k = 0; k < diags.size(); ++k)
      md += fmt::format(" {:.3g} -> {:.3g} [{:.3g}, {:.3g}] |", c.diag_first[k].point, c.diag_last[k].point,
                        c.diag_last[k].lo, c.diag_last[k].hi);
    md += "\n";
  }
  md += "\n";
  for (const auto& d : diags) md += fmt::format("![{0}](diag_{0}.png)\n\n", d.column);
  return md;
}

// train_curves.csv/png, diagnostics.csv and diag_<name>.png.
void write_binned(const StudySpec& spec, const StudyReport& rep) {
  const int pct = int(std::lround(100 * spec.bootstrap.confidence));
  const auto& diags = plasticity_diagnostics();
  std::vector<util::Series> train;
  std::vector<std::vector<util::Series>> diag(diags.size());
  std::string train_csv = "config,step,runs,mean,lo,hi\n", diag_csv = "config,diagnostic,step,runs,mean,lo,hi\n";
  auto rows = [](const std::string& prefix, const util::Series& s, std::size_t n) {
    std::string out;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      out += fmt::format("{},{:.0f},{},{:.6g},{:.6g},{:.6g}\n", prefix, s.x[i], n, s.y[i], s.y_lo[i], s.y_hi[i]);
    return out;
  };
  for (std::size_t ci_ = 0; ci_ < rep.configs.size(); ++ci_) {
    const auto& c = rep.configs[ci_];
    const cv::Scalar col = palette(ci_);
    const auto runs = runs_of(rep, c.name);
    const auto& steps = runs[0]->train_bin_steps;
    std::vector<const std::vector<double>*> traces;
    for (const auto* r : runs) {
      traces.push_back(&r->train_binned);
      util::Series seed{"", {}, {}, faint(col), 1, {}, {}};
      for (std::size_t b = 0; b < steps.size(); ++b)
        if (std::isfinite(r->train_binned[b])) seed.x.push_back(steps[b]), seed.y.push_back(r->train_binned[b]);
      train.push_back(seed);
    }
    train.push_back(binned_band(fmt::format("{} (mean of {}, {}% CI)", c.name, runs.size(), pct), traces, steps, col,
                                spec.bootstrap));
    train_csv += rows(c.name, train.back(), runs.size());
    for (std::size_t k = 0; k < diags.size(); ++k) {
      std::vector<const std::vector<double>*> t;
      for (const auto* r : runs) t.push_back(&r->diag_binned[k]);
      diag[k].push_back(binned_band(c.name, t, steps, col, spec.bootstrap));
      diag_csv += rows(c.name + "," + diags[k].column, diag[k].back(), runs.size());
    }
  }
  std::stable_partition(train.begin(), train.end(), [](const util::Series& s) { return s.label.empty(); });
  util::write_line_plot(spec.out + "/train_curves.png",
                       fmt::format("{}: training-episode return per {} steps (seeds faint)", spec.name, spec.train_bin),
                       "agent steps", "return", train, 1000, 560);
  for (std::size_t k = 0; k < diags.size(); ++k)
    util::write_line_plot(spec.out + "/diag_" + diags[k].column + ".png",
                         fmt::format("{} (mean over seeds, {}% CI)", diags[k].title, pct), "agent steps", diags[k].unit,
                         diag[k], 1000, 500);
  util::write_file_atomic(spec.out + "/train_curves.csv", train_csv);
  util::write_file_atomic(spec.out + "/diagnostics.csv", diag_csv);
}

}  // namespace

RunCurve load_run_curve(const std::string& dir, const CollapseRule& rule, long train_bin, long budget) {
  RunCurve rc;
  const auto ev = util::read_csv_table(dir + "/eval.csv");
  rc.steps = ev.col("step");
  rc.values = ev.col("mean");
  if (rc.values.empty()) throw std::runtime_error(dir + "/eval.csv has no evaluations yet");
  rc.metrics = curve_metrics(rc.steps, rc.values, rule);
  if (logged(dir + "/updates.csv")) {
    const auto up = util::read_csv_table(dir + "/updates.csv");
    rc.update_steps = up.col("step");
    rc.max_step_over_lr = up.col("max_step_over_lr");
    rc.frac_exceeds = up.col("frac_step_exceeds_lr");
    // Rows without an optimizer step (DQN's before learning starts) hold NaN and are left out.
    double n_step = 0, n_frac = 0;
    for (std::size_t i = 0; i < rc.max_step_over_lr.size(); ++i) {
      if (std::isfinite(rc.max_step_over_lr[i])) {
        rc.mean_max_step_over_lr += rc.max_step_over_lr[i], ++n_step;
        rc.max_max_step_over_lr = std::max(rc.max_max_step_over_lr, rc.max_step_over_lr[i]);
      }
      if (std::isfinite(rc.frac_exceeds[i])) rc.mean_frac_exceeds += rc.frac_exceeds[i], ++n_frac;
    }
    if (n_step > 0) rc.mean_max_step_over_lr /= n_step;
    if (n_frac > 0) rc.mean_frac_exceeds /= n_frac;
  }
  if (train_bin > 0) bin_run(dir, rule, train_bin, budget, rc);
  return rc;
}

ConfigSummary summarise(const std::string& name, const std::vector<const RunCurve*>& runs,
                        const std::vector<const RunCurve*>& baseline, const BootstrapOptions& boot) {
  ConfigSummary s;
  s.name = name;
  s.runs = int(runs.size());
  if (runs.empty()) return s;
  const Statistic iqm_stat = [](const std::vector<double>& x) { return iqm(x); };
  const Statistic mean_stat = [](const std::vector<double>& x) { return mean(x); };
  const auto finals = metric_of(runs, &CurveMetrics::final), peaks = metric_of(runs, &CurveMetrics::peak);
  s.final_iqm = bootstrap_ci(finals, iqm_stat, boot);
  s.final_mean = bootstrap_ci(finals, mean_stat, boot);
  s.peak_iqm = bootstrap_ci(peaks, iqm_stat, boot);
  s.peak_mean = bootstrap_ci(peaks, mean_stat, boot);
  s.auc_iqm = bootstrap_ci(metric_of(runs, &CurveMetrics::auc), iqm_stat, boot);
  s.drop_iqm = bootstrap_ci(metric_of(runs, &CurveMetrics::drop_from_peak), iqm_stat, boot);
  for (const auto* r : runs) {
    s.collapsed += r->metrics.verdict == Verdict::kCollapsed;
    s.not_learning += r->metrics.verdict == Verdict::kNotLearning;
    s.diverged += r->status == RunStatus::kDiverged;
    s.max_drawdown_mean += r->metrics.max_drawdown / double(runs.size());
    s.cvar_drawdown_mean += r->metrics.cvar_drawdown / double(runs.size());
    s.max_step_over_lr += r->mean_max_step_over_lr / double(runs.size());
    s.frac_exceeds += r->mean_frac_exceeds / double(runs.size());
  }
  s.collapse_rate = wilson_ci(s.collapsed, s.runs, boot.confidence);
  s.binned = !runs[0]->train_binned.empty();
  if (s.binned) {
    std::vector<double> tf, tp;
    for (const auto* r : runs) {
      tf.push_back(r->train_metrics.final), tp.push_back(r->train_metrics.peak);
      s.train_collapsed += r->train_metrics.verdict == Verdict::kCollapsed;
      s.train_not_learning += r->train_metrics.verdict == Verdict::kNotLearning;
    }
    s.train_final = bootstrap_ci(tf, mean_stat, boot);
    s.train_peak = bootstrap_ci(tp, mean_stat, boot);
    s.train_collapse_rate = wilson_ci(s.train_collapsed, s.runs, boot.confidence);
    for (std::size_t k = 0; k < plasticity_diagnostics().size(); ++k) {
      std::vector<const std::vector<double>*> traces;
      for (const auto* r : runs) traces.push_back(&r->diag_binned[k]);
      const auto [first, last] = common_bins(traces);
      const auto at = [&](long b) {
        return b < 0 ? Interval{NAN, NAN, NAN} : bootstrap_ci(bin_across(traces, static_cast<std::size_t>(b)), mean_stat, boot);
      };
      s.diag_first.push_back(at(first));
      s.diag_last.push_back(at(last));
    }
  }
  if (!baseline.empty()) s.p_improve = prob_improvement_ci(finals, metric_of(baseline, &CurveMetrics::final), boot);
  return s;
}

StudyReport build_report(const StudySpec& spec) {
  StudyReport rep;
  for (const auto& st : scan_runs(spec)) {
    if (!finished(st.status)) {
      ++rep.unfinished;
      continue;
    }
    RunCurve rc = load_run_curve(run_dir(spec, *st.run), spec.collapse, spec.train_bin, spec.budget);
    rc.id = st.run->id;
    rc.config = st.run->config;
    rc.seed = st.run->seed;
    rc.status = st.status;
    rep.runs.push_back(std::move(rc));
  }
  auto of = [&](const std::string& name) {
    std::vector<const RunCurve*> v;
    for (const auto& r : rep.runs)
      if (r.config == name) v.push_back(&r);
    return v;
  };
  const auto base = of(spec.baseline);
  for (const auto& c : spec.configs) {
    const auto runs = of(c.name);
    if (!runs.empty()) rep.configs.push_back(summarise(c.name, runs, base, spec.bootstrap));
  }
  return rep;
}

void write_report(const StudySpec& spec, std::ostream& log) {
  const StudyReport rep = build_report(spec);
  const std::string out = spec.out;
  fs::create_directories(out + "/runs");
  const auto& rule = spec.collapse;
  const int pct = int(std::lround(100 * spec.bootstrap.confidence));

  // runs/<id>.csv and runs.csv
  std::string runs_csv =
      "run,config,seed,status,verdict,evaluations,peak,time_of_peak,final,auc,drop_from_peak,rel_drop,max_drawdown,"
      "cvar_drawdown,mean_max_step_over_lr,max_max_step_over_lr,mean_frac_step_exceeds_lr\n";
  for (const auto& r : rep.runs) {
    const auto& m = r.metrics;
    runs_csv += fmt::format("{},{},{},{},{},{},{:.4f},{:.0f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.5g},{:.5g},{:.5g}\n",
                            r.id, r.config, r.seed, to_string(r.status), to_string(m.verdict), m.evaluations, m.peak,
                            m.time_of_peak, m.final, m.auc, m.drop_from_peak, m.rel_drop, m.max_drawdown,
                            m.cvar_drawdown, r.mean_max_step_over_lr, r.max_max_step_over_lr, r.mean_frac_exceeds);
    const auto sm = trailing_mean(r.values, rule.smooth);
    std::string curve = "config,seed,step,eval_return,smoothed,drawdown\n";
    double peak = -1e300;
    for (std::size_t i = 0; i < r.values.size(); ++i) {
      peak = std::max(peak, sm[i]);
      curve += fmt::format("{},{},{:.0f},{:.4f},{:.4f},{:.4f}\n", r.config, r.seed, r.steps[i], r.values[i], sm[i],
                           peak - sm[i]);
    }
    util::write_file_atomic(out + "/runs/" + r.id + ".csv", curve);
  }
  util::write_file_atomic(out + "/runs.csv", runs_csv);

  // summary.csv
  std::string sum_csv =
      "config,runs,final_iqm,final_iqm_lo,final_iqm_hi,final_mean,final_mean_lo,final_mean_hi,peak_iqm,peak_iqm_lo,"
      "peak_iqm_hi,peak_mean,peak_mean_lo,peak_mean_hi,auc_iqm,auc_iqm_lo,auc_iqm_hi,drop_iqm,drop_iqm_lo,drop_iqm_hi,"
      "max_drawdown_mean,cvar_drawdown_mean,collapsed,collapse_rate,collapse_rate_lo,collapse_rate_hi,not_learning,"
      "diverged,p_improve_vs_baseline,p_improve_lo,p_improve_hi,mean_max_step_over_lr,mean_frac_step_exceeds_lr\n";
  for (const auto& c : rep.configs) {
    auto iv = [](const Interval& i) { return fmt::format("{:.4f},{:.4f},{:.4f}", i.point, i.lo, i.hi); };
    sum_csv += fmt::format("{},{},{},{},{},{},{},{},{:.4f},{:.4f},{},{},{},{},{},{:.5g},{:.5g}\n", c.name, c.runs,
                           iv(c.final_iqm), iv(c.final_mean), iv(c.peak_iqm), iv(c.peak_mean), iv(c.auc_iqm),
                           iv(c.drop_iqm), c.max_drawdown_mean, c.cvar_drawdown_mean, c.collapsed, iv(c.collapse_rate),
                           c.not_learning, c.diverged, iv(c.p_improve), c.max_step_over_lr, c.frac_exceeds);
  }
  util::write_file_atomic(out + "/summary.csv", sum_csv);

  // summary.md
  std::string md = fmt::format("# Study `{}`\n\n", spec.name);
  if (!spec.description.empty()) md += spec.description + "\n\n";
  md += fmt::format(
      "Reproduce: `study run {}` (then `study report {}`). Report written {} by `study` of commit `{}`{}.\n\n"
      "{} of {} runs finished ({} configs x {} seeds, {} agent steps each); {} unfinished runs are not in the "
      "tables.\n\n",
      spec.path, spec.path, now_utc(), util::source_commit(), util::source_dirty() ? " (with uncommitted changes)" : "",
      rep.runs.size(), spec.runs.size(), spec.configs.size(), spec.seeds.size(), spec.budget, rep.unfinished);
  // Which code made the runs: the commit in each run's run.json (and of any --resume).
  std::map<std::string, int> commits;
  for (const auto& r : rep.runs) {
    const std::string dir = spec.out + "/runs/" + r.id;
    try {
      const auto j = nlohmann::json::parse(util::read_file(dir + "/run.json"));
      std::string c = j.value("commit", "unknown").substr(0, 7);
      if (j.value("dirty", false)) c += " (dirty)";
      commits[c] += 1;
    } catch (const std::exception&) {
      commits["unknown"] += 1;
    }
  }
  std::string made_by;
  for (const auto& [c, n] : commits)
    if (n > 0) made_by += fmt::format("{}`{}` ({} runs)", made_by.empty() ? "" : ", ", c, n);
  if (!made_by.empty())
    md += "Runs started by commit " + made_by +
          "; a run continued by another binary lists it in its `resumes.jsonl`.\n\n";
  md += fmt::format(
      "**Metrics** (studies/metrics.h): smoothed = trailing mean of {} evaluations; final = mean of the last {}; "
      "peak = max smoothed; AUC = time-average of the curve. **Collapse rule**: peak >= {} and final < peak - {} x "
      "(peak - floor), floor = {}; peak < {} is *not learning*. Intervals: {}% percentile bootstrap over seeds ({} resamples, "
      "rliable's stratified bootstrap with one task); collapse rate: Wilson interval. P(> {}) is the probability "
      "that a run of the config ends higher than a run of the baseline (Mann-Whitney), with a bootstrap CI.\n\n",
      rule.smooth, rule.final_window, rule.threshold, rule.delta, rule.floor, rule.threshold, pct, spec.bootstrap.reps,
      spec.baseline);
  md += fmt::format(
      "| config | runs | final IQM [{0}% CI] | final mean [CI] | peak IQM [CI] | AUC IQM [CI] | drop from peak IQM | "
      "max drawdown (mean) | collapsed [CI] | not learning | diverged | P(final > {1}) [CI] | mean max step/lr | "
      "mean frac steps > lr |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      pct, spec.baseline);
  for (const auto& c : rep.configs)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {:.1f} | {:.1f} | {}/{} = {} | {} | {} | {} | {:.3g} | {:.3g} |\n",
                      c.name, c.runs, ci(c.final_iqm), ci(c.final_mean), ci(c.peak_iqm), ci(c.auc_iqm),
                      c.drop_iqm.point, c.max_drawdown_mean, c.collapsed, c.runs, ci(c.collapse_rate, "{:.2f}"),
                      c.not_learning, c.diverged, c.name == spec.baseline ? "-" : ci(c.p_improve, "{:.2f}"),
                      c.max_step_over_lr, c.frac_exceeds);
  md += "\n![learning curves](curves.png)\n\n![collapse rate](collapse_rate.png)\n\n"
        "![max step / lr](update_max_step.png)\n\n![fraction of steps > lr](update_frac_exceeds.png)\n\n";
  md += pairwise_table(spec, rep);
  if (spec.train_bin > 0 && !rep.configs.empty()) md += binned_tables(spec, rep);
  md += "## Runs\n\n| run | status | verdict | peak | at step | final | drop | max drawdown | CVaR drawdown |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rep.runs) {
    const auto& m = r.metrics;
    md += fmt::format("| {} | {} | {} | {:.1f} | {:.0f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n", r.id,
                      to_string(r.status), to_string(m.verdict), m.peak, m.time_of_peak, m.final, m.drop_from_peak,
                      m.max_drawdown, m.cvar_drawdown);
  }
  util::write_file_atomic(out + "/summary.md", md);

  // Plots.
  std::vector<util::Series> curves, max_step, frac;
  std::vector<util::Bar> bars;
  for (std::size_t ci_ = 0; ci_ < rep.configs.size(); ++ci_) {
    const auto& c = rep.configs[ci_];
    const cv::Scalar col = palette(ci_);
    std::vector<const RunCurve*> runs;
    for (const auto& r : rep.runs)
      if (r.config == c.name) runs.push_back(&r);
    for (const auto* r : runs) curves.push_back({"", r->steps, r->values, faint(col), 1, {}, {}});
    std::size_t n = 0;
    for (const auto* r : runs) n = std::max(n, r->values.size());
    util::Series agg{fmt::format("{} (IQM of {}, {}% CI)", c.name, runs.size(), pct), {}, {}, col, 2, {}, {}};
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> at;
      double step = 0;
      for (const auto* r : runs)
        if (i < r->values.size()) at.push_back(r->values[i]), step = r->steps[i];
      BootstrapOptions b = spec.bootstrap;
      b.reps = std::min(b.reps, 2000);  // per point: a band, not a headline number
      const Interval iv = bootstrap_ci(at, [](const std::vector<double>& x) { return iqm(x); }, b);
      agg.x.push_back(step), agg.y.push_back(iv.point), agg.y_lo.push_back(iv.lo), agg.y_hi.push_back(iv.hi);
    }
    curves.push_back(agg);
    bars.push_back({fmt::format("{} ({}/{})", c.name, c.collapsed, c.runs), c.collapse_rate.point, c.collapse_rate.lo,
                    c.collapse_rate.hi, col});
    max_step.push_back(mean_trace(c.name, runs, &RunCurve::max_step_over_lr, col));
    frac.push_back(mean_trace(c.name, runs, &RunCurve::frac_exceeds, col));
  }
  // Labelled series last so the legend reads cleanly over the faint seeds.
  std::stable_partition(curves.begin(), curves.end(), [](const util::Series& s) { return s.label.empty(); });
  util::write_line_plot(out + "/curves.png", fmt::format("{}: evaluation return (seeds faint)", spec.name),
                       "agent steps", "return", curves, 1000, 560);
  util::write_bar_plot(out + "/collapse_rate.png", fmt::format("{}: collapse rate, {}% Wilson CI", spec.name, pct),
                      "fraction of runs", bars, 0, 1);
  util::write_line_plot(out + "/update_max_step.png", "max |step| / lr per update (mean over seeds)", "agent steps",
                       "max |dtheta| / lr", max_step, 1000, 500);
  util::write_line_plot(out + "/update_frac_exceeds.png", "fraction of coordinates with |step| > lr (mean over seeds)",
                       "agent steps", "fraction", frac, 1000, 500);
  if (spec.train_bin > 0) write_binned(spec, rep);
  log << fmt::format("study report: {} finished runs -> {}/summary.md\n", rep.runs.size(), out);
}

}  // namespace kerb::studies
