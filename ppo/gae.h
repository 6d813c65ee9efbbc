#pragma once
// Generalised advantage estimation over a (T steps x N envs) rollout, row-major [t][i].
// A truncated step (time limit) bootstraps from the value of its final observation; a terminated
// step does not bootstrap; either way the advantage chain stops there (the next row is a new
// episode). After the last row, non-finished envs bootstrap from last_values.
#include <vector>

namespace kerb::ppo {

struct GaeInput {
  int T = 0, N = 0;
  const float* rewards = nullptr;
  const float* values = nullptr;
  const unsigned char* terminated = nullptr;
  const unsigned char* truncated = nullptr;
  const float* final_values = nullptr;  // V(final observation), read where truncated
  const float* last_values = nullptr;   // V(observation after the last row), N values
  double gamma = 0.99, lambda = 0.95;
};

// Writes T*N advantages and returns (= advantages + values).
void compute_gae(const GaeInput& in, float* advantages, float* returns);

}  // namespace kerb::ppo
