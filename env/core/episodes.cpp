#include "env/core/episodes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "util/order_stats.h"
#include "util/subnormals.h"

namespace kerb::env {

namespace {
// CarRacing's per-episode counts of how a track was lost, as the JSON names them.
std::array<std::pair<const char*, const std::vector<int>*>, 4> car_counts(const EpisodeScores& s) {
  return {{{"off_road_steps", &s.off_road_steps}, {"wrong_way_steps", &s.wrong_way_steps},
           {"standing_steps", &s.standing_steps}, {"skipped_tiles", &s.skipped_tiles}}};
}
}  // namespace

double EpisodeScores::mean() const {
  double s = 0;
  for (double r : returns) s += r;
  return returns.empty() ? 0 : s / returns.size();
}

double EpisodeScores::std() const {
  if (returns.size() < 2) return 0;
  const double m = mean();
  double s = 0;
  for (double r : returns) s += (r - m) * (r - m);
  return std::sqrt(s / returns.size());
}

double EpisodeScores::lap_rate() const {
  if (lap_finished.empty()) return 0;
  return static_cast<double>(std::count(lap_finished.begin(), lap_finished.end(), true)) / lap_finished.size();
}

ScoreDistribution EpisodeScores::distribution() const {
  ScoreDistribution d;
  if (returns.empty()) return d;
  std::vector<double> x = returns;
  std::sort(x.begin(), x.end());
  const auto q = [&](double p) { return util::quantile_of_sorted(x, p); };
  d.min = x.front(), d.q05 = q(0.05), d.q25 = q(0.25), d.median = q(0.5), d.q75 = q(0.75), d.q95 = q(0.95), d.max = x.back();
  d.iqm = util::iqm_of_sorted(x);
  return d;
}

std::vector<std::size_t> EpisodeScores::worst(std::size_t k) const {
  std::vector<std::size_t> idx(returns.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return returns[a] < returns[b]; });
  idx.resize(std::min(k, idx.size()));
  return idx;
}

std::string scores_json(const EpisodeScores& s, const std::string& checkpoint, const std::string& env, bool continuous,
                        std::uint64_t first_seed, const std::string& policy) {
  nlohmann::ordered_json j;
  j["checkpoint"] = checkpoint;
  j["env"] = env;
  j["continuous"] = continuous;
  j["episodes"] = s.returns.size();
  j["first_seed"] = first_seed;
  j["policy"] = policy;
  j["mean"] = s.mean();
  j["std"] = s.std();
  j["lap_finished_rate"] = s.lap_rate();
  j["returns"] = s.returns;
  j["lengths"] = s.lengths;
  const bool car = env == "carracing";
  if (car)
    for (const auto& [key, steps] : car_counts(s)) j[key] = *steps;
  const ScoreDistribution d = s.distribution();
  j["distribution"] = {{"min", d.min}, {"q05", d.q05}, {"q25", d.q25}, {"median", d.median},
                       {"q75", d.q75}, {"q95", d.q95}, {"max", d.max}, {"iqm", d.iqm}};
  j["worst"] = nlohmann::ordered_json::array();
  for (std::size_t i : s.worst(5)) {
    nlohmann::ordered_json w;
    w["seed"] = s.seeds[i];
    w["return"] = s.returns[i];
    w["length"] = s.lengths[i];
    w["lap_finished"] = s.lap_finished[i];
    if (car)
      for (const auto& [key, steps] : car_counts(s)) w[key] = steps->at(i);
    j["worst"].push_back(w);
  }
  return j.dump(2) + "\n";
}

std::string scores_summary(const EpisodeScores& s, bool laps) {
  std::string line = fmt::format("{:.2f} +- {:.2f} over {} episodes", s.mean(), s.std(), s.returns.size());
  if (!s.returns.empty()) {
    const ScoreDistribution d = s.distribution();
    const std::size_t w = s.worst(1).front();
    line += fmt::format(" (median {:.1f}, IQM {:.1f}, worst {:.1f} on track {})", d.median, d.iqm, s.returns[w], s.seeds[w]);
  }
  if (laps) {
    const auto lost = [](const std::vector<int>& steps) {
      return std::count_if(steps.begin(), steps.end(), [](int n) { return n >= kLostSteps; });
    };
    const auto skipping = std::count_if(s.skipped_tiles.begin(), s.skipped_tiles.end(), [](int n) { return n > 0; });
    line += fmt::format(", lap finished {:.0f}%, {} episodes >= {} steps off the road, {} driving backwards, "
                        "{} standing still, {} skipping tiles",
                        100 * s.lap_rate(), lost(s.off_road_steps), kLostSteps, lost(s.wrong_way_steps),
                        lost(s.standing_steps), skipping);
  }
  return line;
}

void check_replay(const EpisodeScores& all, std::size_t i, const EpisodeScores& replay) {
  if (replay.returns.size() != 1 || replay.returns[0] != all.returns[i] || replay.lengths[0] != all.lengths[i])
    throw std::runtime_error(fmt::format("the episode re-played on track {} for its video scored {} in {} steps, not {} in {}",
                                         all.seeds[i], replay.returns.empty() ? 0.0 : replay.returns[0],
                                         replay.lengths.empty() ? 0 : replay.lengths[0], all.returns[i], all.lengths[i]));
}

std::string record_worst(const EpisodeScores& all, const std::string& video, const std::string& trace,
                         const RecordFn& play) {
  const std::size_t w = all.worst(1).at(0);
  check_replay(all, w, play(all.seeds[w], video, trace));
  const std::string where = video.empty() ? trace : trace.empty() ? video : video + " and " + trace;
  return fmt::format("the worst episode (track {}, {:.1f}) is in {}", all.seeds[w], all.returns[w], where);
}

EpisodeScores play_episodes(Env& e, int episodes, std::uint64_t seed_base, const ActFn& act,
                            const EpisodeObserver& observer) {
  const EnvSpec& spec = e.spec();
  std::vector<std::uint8_t> obs(spec.obs_bytes());
  std::vector<float> action(static_cast<std::size_t>(std::max(1, spec.action_dim)));
  EpisodeScores res;
  for (int ep = 0; ep < episodes; ++ep) {
    const std::uint64_t seed = seed_base + static_cast<std::uint64_t>(ep);
    {
      const util::IeeeSubnormals physics_mode;
      e.reset(seed, obs.data());
    }
    if (observer.on_start) observer.on_start(ep);
    int off_road = 0, wrong_way = 0, standing = 0, skipped = 0;
    while (true) {
      act(obs.data(), action.data());
      EnvStep r;
      {
        const util::IeeeSubnormals physics_mode;
        r = e.step(action.data(), obs.data());
      }
      if (observer.on_step) observer.on_step(ep);
      if (observer.on_result) observer.on_result(ep, action.data(), r);
      off_road += r.off_road, wrong_way += r.wrong_way, standing += r.standing, skipped += r.tiles_skipped;
      if (r.episode_done) {
        res.returns.push_back(r.episode_return);
        res.lengths.push_back(r.episode_length);
        res.lap_finished.push_back(r.lap_finished.value_or(false));
        res.seeds.push_back(seed);
        res.off_road_steps.push_back(off_road);
        res.wrong_way_steps.push_back(wrong_way);
        res.standing_steps.push_back(standing);
        res.skipped_tiles.push_back(skipped);
        break;
      }
    }
    if (observer.on_end) observer.on_end(ep);
  }
  return res;
}

}  // namespace kerb::env
