#pragma once
// The Q-network: the Nature DQN CNN on (stack, 84, 84) pixels scaled to [0, 1], ending in one
// Q-value per action, on one flat parameter buffer and one gradient buffer (optim/ steps them).
// PyTorch's default init, as DQN implementations use. The target network is a second QNetwork
// that copy_from() moves toward the online one.
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>

#include "ppo/nn/sequential.h"

namespace kerb::dqn {

using Matf = nn::Mat<float>;

class QNetwork {
 public:
  // obs: (stack, H, W); width and hidden as ppo's nature trunk.
  QNetwork(nn::Shape obs, int actions, double width, int hidden, std::uint64_t seed);

  void load_obs(const std::uint8_t* obs, int batch);  // rows of obs bytes
  // Q-values (batch x actions) of the loaded batch; training keeps the activations for backward().
  const Matf& forward(bool training);
  void backward(const Matf& dq);  // dL/dQ -> accumulates into grads()
  void zero_grad() { net_.zero_grad(); }

  std::span<float> params() { return net_.params(); }
  std::span<const float> params() const { return net_.params(); }
  std::span<float> grads() { return net_.grads(); }
  int actions() const { return actions_; }
  std::string describe() const { return net_.describe(); }

  // target <- tau * online + (1 - tau) * target; tau = 1 copies.
  void copy_from(const QNetwork& online, double tau);

  // model.bin: nn/weights.h's versioned format (the layer list, so another architecture is refused).
  void save_weights(std::ostream& out) const;
  void load_weights(std::istream& in);  // throws std::runtime_error naming what is wrong

 private:
  nn::Sequential<float> net_;
  int actions_;
  Matf x_;
};

}  // namespace kerb::dqn
