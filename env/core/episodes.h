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

// The shape of a set of returns: quantiles interpolated linearly between order statistics
// (numpy.percentile's default), and the interquartile mean (the mean of the middle 50%, floor(n/4)
// episodes cut at each end, as scipy.stats.trim_mean(x, 0.25)).
struct ScoreDistribution {
  double min = 0, q05 = 0, q25 = 0, median = 0, q75 = 0, q95 = 0, max = 0, iqm = 0;
};

// One entry per episode in each vector, in the order played.
struct EpisodeScores {
  std::vector<double> returns;
  std::vector<int> lengths;
  std::vector<bool> lap_finished;
  std::vector<std::uint64_t> seeds;
  // CarRacing: steps that ended with no wheel on the road, on the road driving the lap backwards
  // (after a spin), and standing still (stuck): how the tracks that score low were lost; and the
  // tiles skipped (a cut corner), how most of the others miss the end of their lap.
  std::vector<int> off_road_steps, wrong_way_steps, standing_steps, skipped_tiles;
  double mean() const;
  double std() const;  // population standard deviation (0 for fewer than 2 episodes)
  double lap_rate() const;
  ScoreDistribution distribution() const;  // all zero for no episodes
  // The k lowest-scoring episodes (fewer if there are fewer), lowest first; ties in seed order.
  std::vector<std::size_t> worst(std::size_t k) const;
};

// act(obs, action): the action (spec().action_dim floats, or one holding a discrete index).
using ActFn = std::function<void(const std::uint8_t* obs, float* action)>;
struct EpisodeObserver {
  std::function<void(int episode)> on_start;          // after the reset
  std::function<void(int episode)> on_step;           // after each step
  // after each step, with the action the env was given and what it answered
  std::function<void(int episode, const float* action, const EnvStep& r)> on_result;
  std::function<void(int episode)> on_end;            // after the last step
};

// The scores as the eval commands print them: {checkpoint, env, continuous, episodes, first_seed,
// policy, mean, std, lap_finished_rate, returns, lengths, distribution {min, q05, q25, median, q75,
// q95, max, iqm}, worst [{seed, return, length, lap_finished}, the 5 lowest, lowest first]}, as
// indented JSON; for carracing also off_road_steps, wrong_way_steps, standing_steps and
// skipped_tiles per episode and in each worst entry.
std::string scores_json(const EpisodeScores& s, const std::string& checkpoint, const std::string& env, bool continuous,
                        std::uint64_t first_seed, const std::string& policy);

// One line for a terminal: mean +- std over n episodes, median, IQM, the worst episode's return and
// track, and with `laps` (CarRacing) the lap-finished rate and how many episodes spent
// kLostSteps or more steps off the road (cutting corners over the grass is common; a car lost on
// it spends most of the episode there), driving backwards, or standing still.
inline constexpr int kLostSteps = 50;  // of the 238 of a full CarRacing episode
std::string scores_summary(const EpisodeScores& s, bool laps);

// Throws unless `replay` (one episode) scored exactly what episode i of `all` did: a deterministic
// policy re-played on the same track must drive the same episode.
void check_replay(const EpisodeScores& all, std::size_t i, const EpisodeScores& replay);

// The eval commands' --worst-video / --worst-trace: re-plays the lowest-scoring episode of `all`
// with play(its track seed, video, trace), which records it (into a video, a trace or both; an empty
// name records nothing), checks it is the same episode (check_replay) and returns a line saying where it is.
using RecordFn = std::function<EpisodeScores(std::uint64_t seed, const std::string& video, const std::string& trace)>;
std::string record_worst(const EpisodeScores& all, const std::string& video, const std::string& trace,
                         const RecordFn& play);

EpisodeScores play_episodes(Env& e, int episodes, std::uint64_t seed_base, const ActFn& act,
                            const EpisodeObserver& observer = {});

}  // namespace kerb::env
