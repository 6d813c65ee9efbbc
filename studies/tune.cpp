#include "studies/tune.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.hpp>
#include <yaml-cpp/yaml.h>

#include "util/file_io.h"
#include "util/csv_table.h"
#include "util/plot.h"
#include "util/provenance.h"
#include "studies/report.h"
#include "studies/runner.h"

namespace fs = std::filesystem;

namespace kerb::studies {
namespace {

[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& msg) {
  throw std::invalid_argument(where(path, node) + ": " + msg);
}

double number(const YAML::Node& n, const std::string& path, const std::string& key) {
  try {
    if (n.IsScalar()) return n.as<double>();
  } catch (const YAML::Exception&) {
  }
  fail(path, n, "'" + key + "' needs a number");
}

// How a parameter is drawn on a plot axis: its value on the scale NLopt moves on.
double axis_value(const Param& p, double v) {
  switch (p.scale) {
    case Scale::kLog: return std::log10(v);
    case Scale::kLog1m: return std::log10(1 - v);
    case Scale::kLinear: break;
  }
  return v;
}
std::string axis_label(const Param& p) {
  switch (p.scale) {
    case Scale::kLog: return "log10 " + p.key;
    case Scale::kLog1m: return "log10 (1 - " + p.key + ")";
    case Scale::kLinear: break;
  }
  return p.key;
}

struct NloptContext {
  const std::function<double(const std::vector<double>&)>* f;
};
double nlopt_trampoline(const std::vector<double>& x, std::vector<double>& /*grad: derivative-free*/, void* data) {
  return (*static_cast<NloptContext*>(data)->f)(x);
}

}  // namespace

double to_unit(const Param& p, double v) {
  double u = 0;
  switch (p.scale) {
    case Scale::kLinear: u = (v - p.min) / (p.max - p.min); break;
    case Scale::kLog: u = (std::log(v) - std::log(p.min)) / (std::log(p.max) - std::log(p.min)); break;
    case Scale::kLog1m: u = (std::log(1 - v) - std::log(1 - p.min)) / (std::log(1 - p.max) - std::log(1 - p.min)); break;
  }
  return std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.5;
}

double from_unit(const Param& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  double v = 0;
  switch (p.scale) {
    case Scale::kLinear: v = p.min + u * (p.max - p.min); break;
    case Scale::kLog: v = std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min))); break;
    case Scale::kLog1m: v = 1 - std::exp(std::log(1 - p.min) + u * (std::log(1 - p.max) - std::log(1 - p.min))); break;
  }
  v = std::clamp(v, std::min(p.min, p.max), std::max(p.min, p.max));
  return p.integer ? std::round(v) : v;
}

std::string value_text(const Param& p, double v) {
  return p.integer ? fmt::format("{}", std::llround(v)) : fmt::format("{:.6g}", v);
}

bool known_algorithm(const std::string& name) {
  return name == "random" || int(nlopt_algorithm_from_string(name.c_str())) >= 0;
}

TuneSpec load_tune(const std::string& name_or_path) {
  const std::string path = resolve_study_path(name_or_path);
  return parse_tune(util::read_file(path), path);
}

namespace {

TuneSpec parse_tune_node(const std::string& text, const std::string& path) {
  TuneSpec t;
  const std::vector<std::string> extra = {"search",      "algorithm",   "max_evals",    "max_time",
                                          "objective",   "drop_weight", "failure_score", "fresh_seeds",
                                          "initial_step", "rng_seed"};
  t.study = parse_study(text, path, extra);
  const YAML::Node root = YAML::Load(text);
  for (const char* k : {"configs", "grid", "zip"})
    if (root[k]) fail(path, root[k], std::string("a tuning file tunes one base config; drop '") + k + "'");
  const auto& base = t.study.configs.at(0);

  const auto s = root["search"];
  if (!s || !s.IsMap() || s.size() == 0)
    throw std::invalid_argument(path + ": 'search' is required: a mapping of key: {min, max, scale}");
  for (const auto& kv : s) {
    Param p;
    p.key = kv.first.as<std::string>();
    const auto& b = kv.second;
    for (const auto& [owned, by] : study_owned_keys())
      if (p.key == owned) fail(path, kv.first, "search: '" + p.key + "' is set by the study ('" + by + "'), not tunable");
    std::string type;
    for (const auto& info : ppo::config_keys())
      if (info.name == p.key) type = info.type;
    if (type.empty()) {
      ppo::PpoConfig probe;
      try {
        ppo::set_key(probe, p.key, "0");
      } catch (const std::invalid_argument& e) {
        fail(path, kv.first, std::string("search: ") + e.what());
      }
    }
    if (type != "float" && type != "int")
      fail(path, kv.first, "search: '" + p.key + "' is a " + type + " key; only numeric keys can be tuned");
    if (type == "int") p.integer = true;
    if (!b.IsMap() || !b["min"] || !b["max"]) fail(path, kv.first, "search: '" + p.key + "' needs {min: A, max: B}");
    for (const auto& f : b) {
      const std::string fk = f.first.as<std::string>();
      if (fk != "min" && fk != "max" && fk != "scale" && fk != "integer")
        fail(path, f.first, "search: unknown field '" + fk + "' (min, max, scale, integer)");
    }
    p.min = number(b["min"], path, p.key + ".min");
    p.max = number(b["max"], path, p.key + ".max");
    if (!(p.min < p.max)) fail(path, b, fmt::format("search: '{}' needs min < max", p.key));
    const std::string scale = b["scale"] ? b["scale"].as<std::string>() : "linear";
    if (scale == "linear") p.scale = Scale::kLinear;
    else if (scale == "log") p.scale = Scale::kLog;
    else if (scale == "log1m") p.scale = Scale::kLog1m;
    else fail(path, b["scale"], "search: scale must be linear, log or log1m (log of 1 - value), got '" + scale + "'");
    if (p.scale == Scale::kLog && p.min <= 0) fail(path, b, "search: '" + p.key + "' on a log scale needs min > 0");
    if (p.scale == Scale::kLog1m && p.max >= 1) fail(path, b, "search: '" + p.key + "' on a log1m scale needs max < 1");
    if (b["integer"]) p.integer = b["integer"].as<bool>();
    for (const auto& [bound, v] : {std::pair<const char*, double>{"min", p.min}, {"max", p.max}}) {
      try {
        auto cfg = resolve_run_config(t.study, base, t.study.seeds[0]);
        ppo::set_key(cfg, p.key, value_text(p, v));
        ppo::validate(cfg);
      } catch (const std::invalid_argument& e) {
        fail(path, kv.first, fmt::format("search: '{}' at its {}: {}", p.key, bound, e.what()));
      }
    }
    t.params.push_back(p);
  }
  if (root["algorithm"]) t.algorithm = root["algorithm"].as<std::string>();
  if (!known_algorithm(t.algorithm))
    fail(path, root["algorithm"], "unknown algorithm '" + t.algorithm +
                                      "': use an NLopt name (LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA, LN_COBYLA, "
                                      "GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH, ...) or random");
  if (t.algorithm.rfind("LD_", 0) == 0 || t.algorithm.rfind("GD_", 0) == 0)
    fail(path, root["algorithm"], "'" + t.algorithm + "' needs gradients; training runs have none: use an LN_ or GN_ algorithm");
  if (root["max_evals"]) t.max_evals = int(number(root["max_evals"], path, "max_evals"));
  if (t.max_evals < 1 || t.max_evals > 100000) fail(path, root["max_evals"], "'max_evals' must be in [1, 100000]");
  if (root["max_time"]) t.max_time_s = number(root["max_time"], path, "max_time");
  if (t.max_time_s < 0) fail(path, root["max_time"], "'max_time' must be >= 0 seconds (0: no limit)");
  if (root["objective"]) t.objective = root["objective"].as<std::string>();
  if (t.objective != "final_minus_drop" && t.objective != "auc")
    fail(path, root["objective"], "'objective' must be final_minus_drop or auc");
  if (root["drop_weight"]) t.drop_weight = number(root["drop_weight"], path, "drop_weight");
  if (t.drop_weight < 0) fail(path, root["drop_weight"], "'drop_weight' must be >= 0");
  if (root["failure_score"]) t.failure_score = number(root["failure_score"], path, "failure_score");
  if (root["initial_step"]) t.initial_step = number(root["initial_step"], path, "initial_step");
  if (!(t.initial_step > 0 && t.initial_step <= 1)) fail(path, root["initial_step"], "'initial_step' must be in (0, 1]");
  if (root["rng_seed"]) t.rng_seed = std::uint64_t(number(root["rng_seed"], path, "rng_seed"));
  if (const auto f = root["fresh_seeds"]) {
    if (!f.IsSequence() || f.size() == 0) fail(path, f, "'fresh_seeds' must be a non-empty list");
    for (const auto& v : f) {
      const auto seed = std::uint64_t(number(v, path, "fresh_seeds"));
      if (std::find(t.study.seeds.begin(), t.study.seeds.end(), seed) != t.study.seeds.end())
        fail(path, v, fmt::format("fresh seed {} is also a tuning seed; fresh seeds must be new", seed));
      t.fresh_seeds.push_back(seed);
    }
  } else {
    throw std::invalid_argument(path + ": 'fresh_seeds' is required: the seeds the best point is re-evaluated on");
  }
  return t;
}

}  // namespace

TuneSpec parse_tune(const std::string& text, const std::string& path) {
  try {
    return parse_tune_node(text, path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(wrong_type_message(path, e.mark.line + 1, e.msg));
  }
}

std::vector<Trial> search(const std::vector<Param>& params, const SearchOptions& opt, const Evaluate& evaluate,
                          const std::vector<Trial>& cache, const std::function<void(const Trial&)>& on_trial) {
  const std::size_t k = params.size();
  std::vector<Trial> trials;
  const auto t0 = std::chrono::steady_clock::now();
  std::function<double(const std::vector<double>&)> f = [&](const std::vector<double>& u) {
    Trial t;
    t.index = int(trials.size());
    t.unit = u;
    for (std::size_t i = 0; i < k; ++i) t.values.push_back(from_unit(params[i], u[i]));
    const auto hit = std::find_if(cache.begin(), cache.end(), [&](const Trial& c) {
      if (c.unit.size() != k) return false;
      for (std::size_t i = 0; i < k; ++i)
        if (std::abs(c.unit[i] - u[i]) > 1e-12) return false;
      return true;
    });
    if (hit != cache.end()) {
      t.seed_scores = hit->seed_scores;
      t.objective = hit->objective;
      t.cached = true;
    } else {
      t.objective = evaluate(t.values, t.index, t.seed_scores);
    }
    trials.push_back(t);
    on_trial(trials.back());
    return t.objective;
  };
  std::vector<double> x = opt.start.empty() ? std::vector<double>(k, 0.5) : opt.start;
  if (opt.algorithm == "random") {
    std::mt19937_64 rng(opt.rng_seed);
    std::uniform_real_distribution<double> u01(0, 1);
    for (int e = 0; e < opt.max_evals; ++e) {
      if (e > 0)
        for (auto& v : x) v = u01(rng);
      f(x);
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (opt.max_time_s > 0 && el > opt.max_time_s) break;
    }
    return trials;
  }
  nlopt::opt o(static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(opt.algorithm.c_str())), unsigned(k));
  nlopt::srand(opt.rng_seed);
  o.set_lower_bounds(0.0);
  o.set_upper_bounds(1.0);
  NloptContext ctx{&f};
  o.set_max_objective(nlopt_trampoline, &ctx);
  o.set_maxeval(opt.max_evals);
  if (opt.max_time_s > 0) o.set_maxtime(opt.max_time_s);
  o.set_initial_step(std::vector<double>(k, opt.initial_step));
  double best = 0;
  try {
    o.optimize(x, best);
  } catch (const nlopt::roundoff_limited&) {
    // the search stopped on noise: what it evaluated stands
  } catch (const nlopt::forced_stop&) {
  }
  return trials;
}

std::string trials_csv(const std::vector<Param>& params, const std::vector<std::uint64_t>& seeds,
                       const std::vector<Trial>& trials) {
  std::string s = "trial,objective";
  for (const auto& p : params) s += ",u_" + p.key;
  for (const auto& p : params) s += "," + p.key;
  for (const auto seed : seeds) s += fmt::format(",score_s{}", seed);
  s += "\n";
  for (const auto& t : trials) {
    s += fmt::format("{},{:.17g}", t.index, t.objective);
    for (double u : t.unit) s += fmt::format(",{:.17g}", u);
    for (std::size_t i = 0; i < params.size(); ++i) s += fmt::format(",{}", value_text(params[i], t.values[i]));
    for (std::size_t i = 0; i < seeds.size(); ++i)
      s += i < t.seed_scores.size() ? fmt::format(",{:.6f}", t.seed_scores[i]) : std::string(",nan");
    s += "\n";
  }
  return s;
}

std::vector<Trial> read_trials_csv(const std::string& path, const std::vector<Param>& params) {
  std::vector<Trial> out;
  if (!fs::exists(path)) return out;
  const util::CsvTable t = util::read_csv_table(path);
  for (const auto& p : params)
    if (t.column("u_" + p.key) < 0)
      throw std::invalid_argument(path + " was written for other search parameters (no column u_" + p.key +
                                  "); move it aside to start the search afresh");
  if (t.column("u_") >= 0 || int(t.header.size()) < 2 + 2 * int(params.size()))
    throw std::invalid_argument(path + " does not match the search parameters; move it aside");
  const std::size_t first_score = 2 + 2 * params.size();
  for (const auto& row : t.rows) {
    Trial tr;
    tr.index = int(row[0]);
    tr.objective = row[1];
    for (std::size_t i = 0; i < params.size(); ++i) {
      tr.unit.push_back(row[std::size_t(t.column("u_" + params[i].key))]);
      tr.values.push_back(from_unit(params[i], tr.unit.back()));
    }
    for (std::size_t c = first_score; c < row.size(); ++c) tr.seed_scores.push_back(row[c]);
    out.push_back(std::move(tr));
  }
  return out;
}

namespace {

StudyConfig with_values(const TuneSpec& spec, const std::string& name, const std::vector<double>& values) {
  StudyConfig c{name, {}};
  for (const auto& kv : spec.study.configs.at(0).overrides) {  // a tuned key replaces the base's value
    const bool tuned = std::any_of(spec.params.begin(), spec.params.end(), [&](const Param& p) { return p.key == kv.first; });
    if (!tuned) c.overrides.push_back(kv);
  }
  for (std::size_t i = 0; i < spec.params.size(); ++i) c.overrides.emplace_back(spec.params[i].key, value_text(spec.params[i], values[i]));
  return c;
}

StudySpec sub_study(const TuneSpec& spec, const std::string& name, const std::string& out,
                    const std::vector<StudyConfig>& configs, const std::vector<std::uint64_t>& seeds) {
  StudySpec s = spec.study;
  s.name = name;
  s.out = out;
  s.configs = configs;
  s.seeds = seeds;
  s.baseline = configs.back().name;
  expand_runs(s);
  return s;
}

// The score of each run of one config: the tuning objective, or the failure score.
std::vector<double> scores_of(const TuneSpec& spec, const StudySpec& s, const std::string& config) {
  std::vector<double> out;
  for (const auto& st : scan_runs(s)) {
    if (st.run->config != config) continue;
    double v = spec.failure_score;
    if (st.status == RunStatus::kDone) {
      const auto c = load_run_curve(run_dir(s, *st.run), spec.study.collapse);
      v = spec.objective == "auc" ? c.metrics.auc : c.metrics.final - spec.drop_weight * c.metrics.drop_from_peak;
      if (!std::isfinite(v)) v = spec.failure_score;
    }
    out.push_back(v);
  }
  return out;
}

void plot_trials(const TuneSpec& spec, const std::vector<Trial>& trials) {
  const std::string out = spec.study.out;
  util::Series pts{"objective", {}, {}, {200, 90, 40}, 2, {}, {}, true}, best{"best so far", {}, {}, {40, 60, 200}, 2, {}, {}};
  double b = -std::numeric_limits<double>::infinity();
  for (const auto& t : trials) {
    b = std::max(b, t.objective);
    pts.x.push_back(t.index), pts.y.push_back(t.objective);
    best.x.push_back(t.index), best.y.push_back(b);
  }
  util::write_line_plot(out + "/objective.png", fmt::format("{} ({}): objective per evaluation", spec.study.name, spec.algorithm),
                       "evaluation", spec.objective, {pts, best});
  for (std::size_t i = 0; i < spec.params.size(); ++i) {
    util::Series sc{"", {}, {}, {200, 90, 40}, 2, {}, {}, true};
    for (const auto& t : trials) sc.x.push_back(axis_value(spec.params[i], t.values[i])), sc.y.push_back(t.objective);
    util::write_line_plot(out + "/param_" + spec.params[i].key + ".png",
                         fmt::format("{}: objective against {}", spec.study.name, spec.params[i].key),
                         axis_label(spec.params[i]), spec.objective, {sc});
  }
}

}  // namespace

int run_tune(const TuneSpec& spec, const std::string& ppo_train, std::ostream& log, const std::string& study_bin) {
  const std::string out = spec.study.out;
  fs::create_directories(out);
  const DirLock lock = lock_directory(out);
  if (!lock.held()) throw std::runtime_error("another `study tune` is working in '" + out + "'");
  const std::string trials_path = out + "/trials.csv";
  const std::vector<Trial> cache = read_trials_csv(trials_path, spec.params);
  log << fmt::format("study tune {}: {} over {} parameters, {} evaluations x {} seeds of {} agent steps; {} in "
                     "trials.csv -> {}\n",
                     spec.study.name, spec.algorithm, spec.params.size(), spec.max_evals, spec.study.seeds.size(),
                     spec.study.budget, cache.size(), out);
  RunOptions ro;
  ro.ppo_train = ppo_train;
  ro.study_bin = study_bin;
  ro.report = false;
  ro.progress_every_s = 120;

  SearchOptions so{spec.algorithm, spec.max_evals, spec.max_time_s, spec.initial_step, spec.rng_seed, {}};
  // Start from the base config where it lies inside the box.
  const auto base_cfg = resolve_run_config(spec.study, spec.study.configs.at(0), spec.study.seeds.at(0));
  for (const auto& p : spec.params) {
    const double v = std::stod(ppo::get_key(base_cfg, p.key));  // e.g. beta1 -1 = "the preset's": start mid-box
    so.start.push_back(v >= p.min && v <= p.max ? to_unit(p, v) : 0.5);
  }
  std::vector<Trial> all;
  const auto t0 = std::chrono::steady_clock::now();
  auto evaluate = [&](const std::vector<double>& values, int index, std::vector<double>& seed_scores) {
    const std::string name = fmt::format("trial-{:03d}", index);
    const StudySpec s = sub_study(spec, name, out + "/trials/" + name, {with_values(spec, name, values)}, spec.study.seeds);
    std::ostringstream sub;
    run_study(s, ro, sub);
    seed_scores = scores_of(spec, s, name);
    double m = 0;
    for (double v : seed_scores) m += v / double(seed_scores.size());
    return m;
  };
  double best = -std::numeric_limits<double>::infinity();
  auto on_trial = [&](const Trial& t) {
    all.push_back(t);
    best = std::max(best, t.objective);
    util::write_file_atomic(trials_path, trials_csv(spec.params, spec.study.seeds, all));
    std::string pv;
    for (std::size_t i = 0; i < spec.params.size(); ++i)
      pv += fmt::format("{}{}={}", i ? " " : "", spec.params[i].key, value_text(spec.params[i], t.values[i]));
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log << fmt::format("tune: [{}/{}] {} objective {:.1f}{} | best so far {:.1f} | {:.0f}s elapsed\n", t.index + 1,
                       spec.max_evals, pv, t.objective, t.cached ? " (from trials.csv)" : "", best, el);
  };
  const auto trials = search(spec.params, so, evaluate, cache, on_trial);
  if (trials.empty()) throw std::runtime_error("the search evaluated no point");
  plot_trials(spec, trials);

  // The winner's curse: re-evaluate the best point and the base config on fresh seeds.
  const auto best_it = std::max_element(trials.begin(), trials.end(),
                                        [](const Trial& a, const Trial& b) { return a.objective < b.objective; });
  const StudySpec fin = sub_study(spec, spec.study.name + "-final", out + "/final",
                                  {with_values(spec, "best", best_it->values), {"base", spec.study.configs.at(0).overrides}},
                                  spec.fresh_seeds);
  log << fmt::format("tune: best is trial {} (objective {:.1f} on the tuning seeds); re-evaluating it and the base "
                     "config on {} fresh seeds\n",
                     best_it->index, best_it->objective, spec.fresh_seeds.size());
  RunOptions fo = ro;
  fo.report = true;
  std::ostringstream sub;
  run_study(fin, fo, sub);
  const auto best_fresh = scores_of(spec, fin, "best"), base_fresh = scores_of(spec, fin, "base");
  const BootstrapOptions& bo = spec.study.bootstrap;
  const Statistic mean_stat = [](const std::vector<double>& x) { return mean(x); };
  const Interval bm = bootstrap_ci(best_fresh, mean_stat, bo), am = bootstrap_ci(base_fresh, mean_stat, bo);
  const Interval pi = prob_improvement_ci(best_fresh, base_fresh, bo);

  // best.yaml: a config ppo-train --config takes as it is.
  std::string yaml = fmt::format("# study tune {} ({}, {} evaluations): trial {}\n# objective ({}) on the tuning seeds "
                                 "{:.1f}; on {} fresh seeds {:.1f} [{:.1f}, {:.1f}] vs the base config {:.1f} [{:.1f}, {:.1f}]\n",
                                 spec.study.path, spec.algorithm, trials.size(), best_it->index, spec.objective,
                                 best_it->objective, spec.fresh_seeds.size(), bm.point, bm.lo, bm.hi, am.point, am.lo,
                                 am.hi);
  for (const auto& [k, v] : with_values(spec, "best", best_it->values).overrides) yaml += k + ": " + v + "\n";
  util::write_file_atomic(out + "/best.yaml", yaml);

  const int pct = int(std::lround(100 * bo.confidence));
  std::string md = fmt::format("# Tuning `{}`\n\nReproduce: `study tune {}`. Commit `{}`{}. {} ({}), {} evaluations of "
                               "{} seeds x {} agent steps; objective `{}`{}.\n\n",
                               spec.study.name, spec.study.path, util::source_commit(),
                               util::source_dirty() ? " (with uncommitted changes)" : "", spec.algorithm,
                               spec.algorithm == "random" ? "uniform in the unit box" : "NLopt", trials.size(),
                               spec.study.seeds.size(), spec.study.budget, spec.objective,
                               spec.objective == "auc" ? "" : fmt::format(" (final - {} x drop from peak)", spec.drop_weight));
  md += "| parameter | range | scale | best |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < spec.params.size(); ++i) {
    const auto& p = spec.params[i];
    md += fmt::format("| {} | [{}, {}] | {} | {} |\n", p.key, value_text(p, p.min), value_text(p, p.max),
                      p.scale == Scale::kLog ? "log" : p.scale == Scale::kLog1m ? "log(1 - x)" : "linear",
                      value_text(p, best_it->values[i]));
  }
  md += fmt::format("\nBest: trial {}, objective {:.1f} on the tuning seeds.\n\n**On {} fresh seeds** ({}% bootstrap "
                    "CIs): best {:.1f} [{:.1f}, {:.1f}], base config {:.1f} [{:.1f}, {:.1f}]; P(best > base) = {:.2f} "
                    "[{:.2f}, {:.2f}]. Details: `final/summary.md`.\n\n![objective](objective.png)\n",
                    best_it->index, best_it->objective, spec.fresh_seeds.size(), pct, bm.point, bm.lo, bm.hi, am.point,
                    am.lo, am.hi, pi.point, pi.lo, pi.hi);
  for (const auto& p : spec.params) md += fmt::format("\n![{0}](param_{0}.png)\n", p.key);
  util::write_file_atomic(out + "/tune.md", md);
  log << fmt::format("tune: fresh seeds: best {:.1f} [{:.1f}, {:.1f}] vs base {:.1f} [{:.1f}, {:.1f}], P(best > base) "
                     "{:.2f}; wrote {}/best.yaml and tune.md\n",
                     bm.point, bm.lo, bm.hi, am.point, am.lo, am.hi, pi.point, out);
  return 0;
}

}  // namespace kerb::studies
