#include "env/core/episodes.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "util/subnormals.h"

namespace kerb::env {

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
  return j.dump(2) + "\n";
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
    while (true) {
      act(obs.data(), action.data());
      EnvStep r;
      {
        const util::IeeeSubnormals physics_mode;
        r = e.step(action.data(), obs.data());
      }
      if (observer.on_step) observer.on_step(ep);
      if (r.episode_done) {
        res.returns.push_back(r.episode_return);
        res.lengths.push_back(r.episode_length);
        res.lap_finished.push_back(r.lap_finished.value_or(false));
        res.seeds.push_back(seed);
        break;
      }
    }
    if (observer.on_end) observer.on_end(ep);
  }
  return res;
}

}  // namespace kerb::env
