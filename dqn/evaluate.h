#pragma once
// DQN's envs and scoring: the training env (with its training aids) or the evaluation env (the
// true reward, Gymnasium's rules), the Q-network of a config, model.bin read into it, and the
// greedy policy's episodes on held-out tracks (the same scoring and the same tracks as ppo-eval's).
#include <memory>
#include <string>

#include "dqn/config.h"
#include "dqn/q_network.h"
#include "env/core/env.h"
#include "env/core/episodes.h"

namespace kerb::dqn {

std::unique_ptr<env::Env> make_env(const DqnConfig& cfg, bool for_evaluation);
std::unique_ptr<QNetwork> make_network(const DqnConfig& cfg, std::uint64_t seed);
// model.bin of a run directory, in a network of its config's shape. Throws naming the file.
std::unique_ptr<QNetwork> load_network(const std::string& dir, const DqnConfig& cfg);
// Greedy (argmax Q) episodes on tracks seed_base, seed_base + 1, ...; video (.mp4/.gif) records the
// first, trace writes its steps as CSV (env/core/episode_trace.h).
env::EpisodeScores evaluate(QNetwork& q, const DqnConfig& cfg, int episodes, std::uint64_t seed_base,
                            const std::string& video = "", const std::string& trace = "");

}  // namespace kerb::dqn
