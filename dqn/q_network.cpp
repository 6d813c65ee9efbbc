#include "dqn/q_network.h"

#include <stdexcept>
#include <utility>

#include "ppo/nn/weights.h"

namespace kerb::dqn {

QNetwork::QNetwork(nn::Shape obs, int actions, double width, int hidden, std::uint64_t seed)
    : net_(nn::nature_cnn<float>(obs, hidden, width, actions)), actions_(actions) {
  net_.init(nn::InitKind::kTorchDefault, 1.0, 1.0, seed);
}

void QNetwork::load_obs(const std::uint8_t* obs, int batch) {
  const auto n = static_cast<Eigen::Index>(net_.input_shape().size());
  const Eigen::Map<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(obs, batch, n);
  x_.resize(batch, n);
  x_ = m.cast<float>() * (1.f / 255.f);
}

const Matf& QNetwork::forward(bool training) {
  net_.set_training(training);
  return net_.forward(x_);
}

void QNetwork::backward(const Matf& dq) { net_.backward(dq, false); }

void QNetwork::copy_from(const QNetwork& online, double tau) {
  const auto src = online.params();
  const auto dst = params();
  if (src.size() != dst.size()) throw std::invalid_argument("target network: another architecture");
  if (tau >= 1) {
    std::copy(src.begin(), src.end(), dst.begin());
    return;
  }
  const float t = static_cast<float>(tau);
  for (std::size_t i = 0; i < dst.size(); ++i) dst[i] = t * src[i] + (1.f - t) * dst[i];
}

void QNetwork::save_weights(std::ostream& out) const { nn::save_weights(net_, out); }
void QNetwork::load_weights(std::istream& in) { nn::load_weights(net_, in); }

}  // namespace kerb::dqn
