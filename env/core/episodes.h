#pragma once
// Scoring a policy: whole episodes on seeds seed_base, seed_base + 1, ..., each from its reset to
// the step that ends it, with Gymnasium's episode statistics (true return, length, lap finished).
// The policy is a callback from observation to action, so every learner scores the same way; an
// observer sees each episode start and each step (a video recorder).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "env/core/env.h"

namespace kerb::env {

struct EpisodeScores {
  std::vector<double> returns;
  std::vector<int> lengths;
  std::vector<bool> lap_finished;
  std::vector<std::uint64_t> seeds;
  double mean() const;
  double std() const;  // population standard deviation (0 for fewer than 2 episodes)
  double lap_rate() const;
};

// act(obs, action): the action (spec().action_dim floats, or one holding a discrete index).
using ActFn = std::function<void(const std::uint8_t* obs, float* action)>;
struct EpisodeObserver {
  std::function<void(int episode)> on_start;          // after the reset
  std::function<void(int episode)> on_step;           // after each step
  std::function<void(int episode)> on_end;            // after the last step
};

// The scores as the eval commands print them: {checkpoint, env, continuous, episodes, first_seed,
// policy, mean, std, lap_finished_rate, returns, lengths}, as indented JSON.
std::string scores_json(const EpisodeScores& s, const std::string& checkpoint, const std::string& env, bool continuous,
                        std::uint64_t first_seed, const std::string& policy);

EpisodeScores play_episodes(Env& e, int episodes, std::uint64_t seed_base, const ActFn& act,
                            const EpisodeObserver& observer = {});

}  // namespace kerb::env
