#include "ppo/gae.h"

namespace kerb::ppo {

void compute_gae(const GaeInput& in, float* adv, float* ret) {
  const int T = in.T, N = in.N;
  for (int i = 0; i < N; ++i) {
    double next_adv = 0;
    for (int t = T - 1; t >= 0; --t) {
      const int k = t * N + i;
      const bool term = in.terminated[k] != 0, trunc = in.truncated[k] != 0;
      double next_value;
      if (term) {
        next_value = 0;
      } else if (trunc) {
        next_value = in.final_values[k];
      } else {
        next_value = t == T - 1 ? in.last_values[i] : in.values[k + N];
      }
      const double delta = in.rewards[k] + in.gamma * next_value - in.values[k];
      const double carry = (term || trunc) ? 0.0 : next_adv;
      const double a = delta + in.gamma * in.lambda * carry;
      adv[k] = static_cast<float>(a);
      ret[k] = static_cast<float>(a + in.values[k]);
      next_adv = a;
    }
  }
}

}  // namespace kerb::ppo
