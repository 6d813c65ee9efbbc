#pragma once
// One PPO update over a rollout, in the order the algorithm is stated (ppo/update.cpp reads top to
// bottom): GAE with the time-limit bootstrap, advantage normalisation (per minibatch, as CleanRL,
// or over the rollout, as Dohare et al.), then epochs x shuffled minibatches of the clipped
// objective, global-norm gradient clipping, the optimizer step and the optional KL early stop.
#include <functional>
#include <string>
#include <vector>

#include "optim/adam.h"
#include "optim/optimizer.h"
#include "ppo/actor_critic.h"
#include "ppo/config.h"
#include "ppo/loss.h"
#include "ppo/policy.h"
#include "ppo/rollout.h"

namespace kerb::ppo {

struct UpdateStats {
  LossStats loss;  // means over the minibatches done
  optim::StepDiagnostics diag;
  double grad_norm = 0, explained_var = 0;
  int epochs_done = 0, minibatches = 0;
  bool nonfinite = false;
  std::string nonfinite_what;
};

// Changes a rollout's data on its way into the update. The collapse tests use them to break PPO
// on purpose (ppo/faults.h); a normal run has none.
struct UpdateHooks {
  std::function<void(Rollout&)> before_gae;
  std::function<void(std::vector<float>& advantages)> after_gae;
};

// The parts of the learner an update changes. replica (may be null) computes the second half of
// each minibatch on a second thread; rng drives the shuffles.
struct Learner {
  ActorCritic& model;
  ActorCritic* replica;
  optim::Optimizer& opt;
  SamplingRng& rng;
};

// The Adam family member a config asks for: the optimizer's preset with the config's lr, betas,
// eps and weight decay where set.
optim::AdamConfig adam_config(const PpoConfig& cfg);

// Updates learner.model from the rollout (whose GAE inputs the hooks may change). update_index
// names the update in a non-finite report. Returns at the first non-finite loss or gradient with
// nonfinite set and the optimizer not stepped on it.
UpdateStats ppo_update(Learner learner, Rollout& rollout, const PpoConfig& cfg, long update_index,
                       const UpdateHooks& hooks = {});

}  // namespace kerb::ppo
