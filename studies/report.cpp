#include "studies/report.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "env/core/file_io.h"
#include "ppo/csv_table.h"
#include "ppo/plot.h"
#include "ppo/provenance.h"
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
ppo::Series mean_trace(const std::string& label, const std::vector<const RunCurve*>& runs,
                       std::vector<double> RunCurve::*trace, cv::Scalar color) {
  ppo::Series s{label, {}, {}, color, 2, {}, {}};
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

}  // namespace

RunCurve load_run_curve(const std::string& dir, const CollapseRule& rule) {
  RunCurve rc;
  const auto ev = ppo::read_csv_table(dir + "/eval.csv");
  rc.steps = ev.col("step");
  rc.values = ev.col("mean");
  if (rc.values.empty()) throw std::runtime_error(dir + "/eval.csv has no evaluations yet");
  rc.metrics = curve_metrics(rc.steps, rc.values, rule);
  if (fs::exists(dir + "/updates.csv")) {
    const auto up = ppo::read_csv_table(dir + "/updates.csv");
    rc.update_steps = up.col("step");
    rc.max_step_over_lr = up.col("max_step_over_lr");
    rc.frac_exceeds = up.col("frac_step_exceeds_lr");
    for (std::size_t i = 0; i < rc.max_step_over_lr.size(); ++i) {
      rc.mean_max_step_over_lr += rc.max_step_over_lr[i] / double(rc.max_step_over_lr.size());
      rc.mean_frac_exceeds += rc.frac_exceeds[i] / double(rc.frac_exceeds.size());
      rc.max_max_step_over_lr = std::max(rc.max_max_step_over_lr, rc.max_step_over_lr[i]);
    }
  }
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
    RunCurve rc = load_run_curve(run_dir(spec, *st.run), spec.collapse);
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
    env::write_file_atomic(out + "/runs/" + r.id + ".csv", curve);
  }
  env::write_file_atomic(out + "/runs.csv", runs_csv);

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
  env::write_file_atomic(out + "/summary.csv", sum_csv);

  // summary.md
  std::string md = fmt::format("# Study `{}`\n\n", spec.name);
  if (!spec.description.empty()) md += spec.description + "\n\n";
  md += fmt::format(
      "Reproduce: `study run {}` (then `study report {}`). Report written {} by `study` of commit `{}`{}.\n\n"
      "{} of {} runs finished ({} configs x {} seeds, {} agent steps each); {} unfinished runs are not in the "
      "tables.\n\n",
      spec.path, spec.path, now_utc(), ppo::source_commit(), ppo::source_dirty() ? " (with uncommitted changes)" : "",
      rep.runs.size(), spec.runs.size(), spec.configs.size(), spec.seeds.size(), spec.budget, rep.unfinished);
  // Which code made the runs: the commit in each run's run.json (and of any --resume).
  std::map<std::string, int> commits;
  for (const auto& r : rep.runs) {
    const std::string dir = spec.out + "/runs/" + r.id;
    try {
      const auto j = nlohmann::json::parse(env::read_file(dir + "/run.json"));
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
  md += "## Runs\n\n| run | status | verdict | peak | at step | final | drop | max drawdown | CVaR drawdown |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rep.runs) {
    const auto& m = r.metrics;
    md += fmt::format("| {} | {} | {} | {:.1f} | {:.0f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n", r.id,
                      to_string(r.status), to_string(m.verdict), m.peak, m.time_of_peak, m.final, m.drop_from_peak,
                      m.max_drawdown, m.cvar_drawdown);
  }
  env::write_file_atomic(out + "/summary.md", md);

  // Plots.
  std::vector<ppo::Series> curves, max_step, frac;
  std::vector<ppo::Bar> bars;
  for (std::size_t ci_ = 0; ci_ < rep.configs.size(); ++ci_) {
    const auto& c = rep.configs[ci_];
    const cv::Scalar col = palette(ci_);
    std::vector<const RunCurve*> runs;
    for (const auto& r : rep.runs)
      if (r.config == c.name) runs.push_back(&r);
    for (const auto* r : runs) curves.push_back({"", r->steps, r->values, faint(col), 1, {}, {}});
    std::size_t n = 0;
    for (const auto* r : runs) n = std::max(n, r->values.size());
    ppo::Series agg{fmt::format("{} (IQM of {}, {}% CI)", c.name, runs.size(), pct), {}, {}, col, 2, {}, {}};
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
  std::stable_partition(curves.begin(), curves.end(), [](const ppo::Series& s) { return s.label.empty(); });
  ppo::write_line_plot(out + "/curves.png", fmt::format("{}: evaluation return (seeds faint)", spec.name),
                       "agent steps", "return", curves, 1000, 560);
  ppo::write_bar_plot(out + "/collapse_rate.png", fmt::format("{}: collapse rate, {}% Wilson CI", spec.name, pct),
                      "fraction of runs", bars, 0, 1);
  ppo::write_line_plot(out + "/update_max_step.png", "max |step| / lr per update (mean over seeds)", "agent steps",
                       "max |dtheta| / lr", max_step, 1000, 500);
  ppo::write_line_plot(out + "/update_frac_exceeds.png", "fraction of coordinates with |step| > lr (mean over seeds)",
                       "agent steps", "fraction", frac, 1000, 500);
  log << fmt::format("study report: {} finished runs -> {}/summary.md\n", rep.runs.size(), out);
}

}  // namespace kerb::studies
