#include "studies/evals.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "env/core/episodes.h"
#include "util/file_io.h"

namespace kerb::studies {
namespace {

using nlohmann::json;

const json& field(const json& j, const char* key, const std::string& path) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument(fmt::format("{}: no field '{}' (is it a ppo-eval or dqn-eval --out file?)", path, key));
  return j.at(key);
}

template <class T>
std::vector<T> numbers(const json& j, const char* key, const std::string& path) {
  const json& a = field(j, key, path);
  if (!a.is_array()) throw std::invalid_argument(fmt::format("{}: field '{}' is not an array", path, key));
  std::vector<T> out;
  for (const json& v : a) {
    if (!v.is_number()) throw std::invalid_argument(fmt::format("{}: field '{}' holds a value that is not a number", path, key));
    out.push_back(v.get<T>());
  }
  return out;
}

int count_lost(const std::vector<int>& steps, const std::vector<std::size_t>& idx) {
  return static_cast<int>(std::count_if(idx.begin(), idx.end(), [&](std::size_t i) { return steps[i] >= env::kLostSteps; }));
}

std::string interval(const Interval& v) { return fmt::format("{:.1f} [{:.1f}, {:.1f}]", v.point, v.lo, v.hi); }

std::string signed_interval(const Interval& v) { return fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]", v.point, v.lo, v.hi); }

}  // namespace

EvalFile load_eval(const std::string& path) {
  json j;
  try {
    j = json::parse(util::read_file(path));
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not JSON ({})", path, e.what()));
  }
  EvalFile e;
  e.path = path;
  e.returns = numbers<double>(j, "returns", path);
  e.lengths = numbers<int>(j, "lengths", path);
  const json& seed = field(j, "first_seed", path);
  const json& lap = field(j, "lap_finished_rate", path);
  if (!seed.is_number_unsigned()) throw std::invalid_argument(path + ": field 'first_seed' is not a seed");
  if (!lap.is_number()) throw std::invalid_argument(path + ": field 'lap_finished_rate' is not a number");
  e.first_seed = seed.get<std::uint64_t>();
  e.lap_rate = lap.get<double>();
  if (e.returns.empty()) throw std::invalid_argument(path + ": no episodes");
  if (e.lengths.size() != e.returns.size())
    throw std::invalid_argument(fmt::format("{}: {} returns but {} lengths", path, e.returns.size(), e.lengths.size()));
  if (j.contains("off_road_steps")) {
    e.off_road = numbers<int>(j, "off_road_steps", path);
    e.wrong_way = numbers<int>(j, "wrong_way_steps", path);
    // Evaluations written before the standing count existed lack it.
    if (j.contains("standing_steps")) e.standing = numbers<int>(j, "standing_steps", path);
    if (j.contains("skipped_tiles")) e.skipped = numbers<int>(j, "skipped_tiles", path);
    for (const auto* v : {&e.off_road, &e.wrong_way, &e.standing, &e.skipped})
      if (!v->empty() && v->size() != e.returns.size())
        throw std::invalid_argument(fmt::format("{}: the per-episode step counts do not match the {} returns", path, e.returns.size()));
  }
  return e;
}

EvalSummary summarise(const EvalFile& e, double low, const BootstrapOptions& opt) {
  env::EpisodeScores s;
  s.returns = e.returns;
  EvalSummary out;
  out.episodes = static_cast<int>(e.returns.size());
  out.std = s.std();
  out.median = s.distribution().median;
  out.lap_rate = e.lap_rate;
  out.mean = bootstrap_ci(e.returns, mean, opt);
  out.iqm = bootstrap_ci(e.returns, iqm, opt);
  std::vector<std::size_t> low_idx;
  for (std::size_t i = 0; i < e.returns.size(); ++i)
    if (e.returns[i] < low) low_idx.push_back(i);
  out.low = static_cast<int>(low_idx.size());
  if (!e.off_road.empty()) {
    out.low_off_road = count_lost(e.off_road, low_idx);
    out.low_wrong_way = count_lost(e.wrong_way, low_idx);
    if (!e.standing.empty()) out.low_standing = count_lost(e.standing, low_idx);
  }
  if (!e.skipped.empty()) out.skipping = static_cast<int>(std::count_if(e.skipped.begin(), e.skipped.end(), [](int n) { return n > 0; }));
  return out;
}

PairedDifference paired_difference(const EvalFile& a, const EvalFile& b, const BootstrapOptions& opt) {
  if (a.first_seed != b.first_seed || a.returns.size() != b.returns.size())
    throw std::invalid_argument(fmt::format("{} (seeds {}..+{}) and {} (seeds {}..+{}) did not play the same tracks", a.path,
                                            a.first_seed, a.returns.size() - 1, b.path, b.first_seed, b.returns.size() - 1));
  PairedDifference d;
  std::vector<double> diff(a.returns.size());
  for (std::size_t i = 0; i < diff.size(); ++i) {
    diff[i] = b.returns[i] - a.returns[i];
    d.b_higher += diff[i] > 0;
    d.ties += diff[i] == 0;
  }
  d.episodes = static_cast<int>(diff.size());
  d.mean = bootstrap_ci(diff, mean, opt);
  return d;
}

std::string evals_report(const std::vector<EvalFile>& files, const std::vector<EvalFile>& baselines, double low,
                         const BootstrapOptions& opt) {
  const int pct = static_cast<int>(opt.confidence * 100 + 0.5);
  std::string out = fmt::format(
      "| eval | episodes | mean ± std | the mean's {0}% CI | median | IQM [{0}% CI] | lap finished | under {1:g} "
      "(off road / backwards / standing) | skipping tiles |\n|---|---|---|---|---|---|---|---|---|\n",
      pct, low);
  const auto count = [](int n) { return n < 0 ? std::string("-") : std::to_string(n); };
  for (const EvalFile& e : files) {
    const EvalSummary s = summarise(e, low, opt);
    out += fmt::format("| {} | {} | {:.1f} ± {:.1f} | [{:.1f}, {:.1f}] | {:.1f} | {} | {:.0f}% | {} ({} / {} / {}) | {} |\n",
                       e.path, s.episodes, s.mean.point, s.std, s.mean.lo, s.mean.hi, s.median, interval(s.iqm),
                       100 * s.lap_rate, s.low, count(s.low_off_road), count(s.low_wrong_way), count(s.low_standing),
                       count(s.skipping));
  }
  if (files.size() + baselines.size() < 2) return out;
  out += fmt::format(
      "\nPaired over the same tracks (B − A; {}% percentile bootstrap CI of the mean difference, {} resamples of the "
      "tracks, seed {}):\n\n| B | A | mean difference | tracks B scored higher |\n|---|---|---|---|\n",
      pct, opt.reps, opt.seed);
  const auto row = [&](const EvalFile& a, const EvalFile& b) {
    if (a.path == b.path) return;  // a baseline that is also among the files
    const PairedDifference d = paired_difference(a, b, opt);
    out += fmt::format("| {} | {} | {} | {} of {} |\n", b.path, a.path, signed_interval(d.mean), d.b_higher, d.episodes);
  };
  for (std::size_t j = 0; j < files.size(); ++j) {
    if (baselines.empty()) {
      for (std::size_t i = 0; i < j; ++i) row(files[i], files[j]);
    } else {
      for (const EvalFile& a : baselines) row(a, files[j]);
    }
  }
  return out;
}

}  // namespace kerb::studies
