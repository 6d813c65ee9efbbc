#pragma once
// One DQN gradient step: a batch from the replay, its targets from the target network (Double DQN:
// the online network picks the next action, the target network values it), the importance-weighted
// Huber loss on Q(s, a), global-norm gradient clipping, the optimizer's step, and the batch's new
// priorities. The target computation and the loss are free functions, so tests check them by hand.
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "dqn/config.h"
#include "dqn/q_network.h"
#include "dqn/replay.h"
#include "optim/optimizer.h"

namespace kerb::dqn {

// y_i = ret_i + discount_i * Q_target(s'_i, a*), a* = argmax Q_online(s'_i) with double_dqn, else
// argmax Q_target(s'_i) (DQN's max). discount_i = 0 (terminated) leaves y_i = ret_i.
void td_targets(const Matf& q_next_online, const Matf& q_next_target, std::span<const float> ret,
                std::span<const float> discount, bool double_dqn, std::span<float> y);

// L = (1/B) sum_i w_i huber(Q(s_i, a_i) - y_i); writes dL/dQ (zero but for each row's action) and
// the TD errors y_i - Q(s_i, a_i). Returns L.
double huber_loss(const Matf& q, std::span<const int> action, std::span<const float> y, std::span<const float> weight,
                  double delta, Matf& dq, std::span<float> td_error);

struct TrainStats {
  double loss = 0, q_mean = 0, td_abs_mean = 0, grad_norm = 0, max_step_over_lr = 0, frac_step_exceeds_lr = 0;
};

class Learner {
 public:
  Learner(const DqnConfig& cfg, QNetwork& online, QNetwork& target, optim::Optimizer& opt);
  // Throws std::runtime_error on a non-finite loss or gradient, before any parameter changes.
  TrainStats train_step(FrameReplay& replay, double beta, std::mt19937_64& rng);

 private:
  const DqnConfig& cfg_;
  QNetwork &online_, &target_;
  optim::Optimizer& opt_;
  ReplayBatch batch_;
  Matf q_next_online_, dq_;
  std::vector<float> y_, td_;
};

// The config's optimizer over n parameters: Adam (eps adam_eps) or RMSprop (Mnih et al.'s alpha and
// eps, the config's lr).
std::unique_ptr<optim::Optimizer> make_optimizer(const DqnConfig& cfg, std::size_t n);

}  // namespace kerb::dqn
