#pragma once
// Evaluation on held-out tracks with the deterministic policy (the Gaussian's mean, clipped or
// squashed; the categorical's argmax), on an env with no training aids: the env's true reward.
// With `stochastic` the sampling policy is run instead (seeded by sample_seed): for a clipped
// Gaussian the two differ, because clip(mean) is not what the noisy policy does on average (a
// brake mean just above -1 brakes a little on every step, while the samples mostly brake 0).
#include <iosfwd>
#include <string>
#include <vector>

#include "env/core/env.h"
#include "env/core/episodes.h"
#include "ppo/actor_critic.h"
#include "ppo/config.h"
#include "ppo/obs_normalizer.h"

namespace kerb::ppo {

using EvalResult = env::EpisodeScores;

// The training env of a config (with its training aids) or the evaluation env (without).
std::unique_ptr<env::Env> make_env(const PpoConfig& cfg, bool for_evaluation);

// Episodes on seeds seed_base, seed_base + 1, ...; video (.mp4/.gif) records the first episode,
// trace writes its steps as CSV (env/core/episode_trace.h).
// norm: the run's observation normaliser, applied frozen (nullptr: observations as the env gives them).
// value_scale: when given, fitted on these episodes (ppo/value_scale.h): the true-reward units per
// unit of the run's value, which the ensemble's value rule needs, and the mean scaled value over
// them; deterministic policy only.
struct ValueScale {
  double scale = 0, mean_value = 0;
};
EvalResult evaluate(ActorCritic& model, const PpoConfig& cfg, int episodes, std::uint64_t seed_base,
                    const std::string& video = "", bool stochastic = false, std::uint64_t sample_seed = 0,
                    const ObsNormalizer* norm = nullptr, const std::string& trace = "", ValueScale* value_scale = nullptr);

// A trained policy as a run directory holds it: model.bin's weights and, with norm_obs, the
// normaliser saved after them. Throws naming the file and what is wrong.
struct Policy {
  std::unique_ptr<ActorCritic> model;
  std::unique_ptr<ObsNormalizer> norm;
};
Policy load_policy(const std::string& dir, const PpoConfig& cfg);
// The two steps of load_policy: a policy of the config's shape (weights as initialised), and
// model.bin's contents read into it. After a rejection the policy may hold part of the file: discard it.
Policy make_policy(const PpoConfig& cfg);
void read_policy(std::istream& in, const std::string& path, Policy& p);

// Several runs of one continuous task driving as one deterministic policy: for each observation
// every member's deterministic env action (after its clip or squash), combined per action
// dimension. Runs of one recipe lose different tracks, so where one member runs wide the others
// outvote it. The mean moves with every member; the median follows the middle one, so where the
// members split between two lines at a bend it takes the majority's rather than one between them.
// On CarRacing the mean drives better (results/carracing_tanh_ensemble/: the median loses at every size).
// The nearest rule takes one member's whole action, the one nearest the members' mean (the first
// on a tie, so two members drive as the first): it never mixes two members' ways through a bend,
// and on CarRacing it drives no better than the mean (results/carracing_cnn_triple/).
// The value rule lets one member drive at a time, the one whose critic rates the current
// observation highest (each value times its run's scale, in the true reward's units, less its
// offset when given, e.g. the run's mean scaled value on its own episodes): the first
// member starts each episode, and another takes over only when its value beats the driver's by
// more than value_margin. With exact values, driving each state with the member of highest value
// does at least as well as the best member from every state; with a critic's estimates it is a bet,
// and the margin keeps members from taking turns on noise.
// cfg is the first member's config (its env is the one driven); check_ensemble says whether the
// members fit it.
enum class EnsembleRule { kMean, kMedian, kNearest, kValue };
// "mean", "median", "nearest" or "value"; throws naming the choices
EnsembleRule parse_ensemble_rule(const std::string& name);
struct EnsembleChoice {
  EnsembleRule rule = EnsembleRule::kMean;
  std::vector<double> value_scales;   // the value rule's: one per member, in order, each > 0
  std::vector<double> value_offsets;  // the value rule's: none, or one per member
  double value_margin = 0;           // the value rule's, in the true reward's units, >= 0
  EnsembleChoice(EnsembleRule r = EnsembleRule::kMean) : rule(r) {}  // NOLINT: a rule is a choice
};
// Which member drove (the nearest and value rules; the others blend every member): steps per
// member, and how often the driver changed within an episode.
struct EnsembleDrivers {
  std::vector<long> steps;
  long changes = 0;
};
EvalResult evaluate_ensemble(const std::vector<const Policy*>& members, const PpoConfig& cfg, int episodes,
                             std::uint64_t seed_base, const std::string& video = "", const std::string& trace = "",
                             const EnsembleChoice& choice = {}, EnsembleDrivers* drivers = nullptr);
// Throws naming the run and the key when the runs differ in the env or the observation it gives.
void check_ensemble(const std::vector<PpoConfig>& cfgs, const std::vector<std::string>& dirs);

}  // namespace kerb::ppo
