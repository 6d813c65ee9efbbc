#pragma once
// An env spec with only an action space, for the policy-head tests: `continuous_dims` bounded
// dimensions in [low, high], or (continuous_dims = 0) `discrete_actions` actions.
#include "env/core/env.h"

namespace kerb::test {

inline env::EnvSpec action_spec(int continuous_dims, int discrete_actions, float low = -1.f, float high = 1.f) {
  env::EnvSpec s;
  s.name = "test";
  s.obs_shape = {1};
  s.action_dim = continuous_dims;
  s.num_actions = discrete_actions;
  s.action_low.assign(continuous_dims, low);
  s.action_high.assign(continuous_dims, high);
  return s;
}

}  // namespace kerb::test
