#include "dqn/learner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "optim/adam.h"
#include "optim/clip.h"
#include "optim/sgd.h"

namespace kerb::dqn {

void td_targets(const Matf& q_next_online, const Matf& q_next_target, std::span<const float> ret,
                std::span<const float> discount, bool double_dqn, std::span<float> y) {
  const Eigen::Index b = q_next_target.rows();
  for (Eigen::Index i = 0; i < b; ++i) {
    Eigen::Index a = 0;
    if (double_dqn)
      q_next_online.row(i).maxCoeff(&a);
    else
      q_next_target.row(i).maxCoeff(&a);
    y[i] = ret[i] + (discount[i] == 0 ? 0.f : discount[i] * q_next_target(i, a));
  }
}

double huber_loss(const Matf& q, std::span<const int> action, std::span<const float> y, std::span<const float> weight,
                  double delta, Matf& dq, std::span<float> td_error) {
  const Eigen::Index b = q.rows();
  dq.setZero(b, q.cols());
  double loss = 0;
  for (Eigen::Index i = 0; i < b; ++i) {
    if (action[i] < 0 || action[i] >= q.cols())
      throw std::runtime_error("a replayed action is outside the network's " + std::to_string(q.cols()) + " actions");
    const double d = static_cast<double>(q(i, action[i])) - y[i];  // Q - y
    td_error[i] = static_cast<float>(-d);
    const double ad = std::abs(d);
    loss += weight[i] * (ad <= delta ? 0.5 * d * d : delta * (ad - 0.5 * delta));
    dq(i, action[i]) = static_cast<float>(weight[i] * std::clamp(d, -delta, delta) / static_cast<double>(b));
  }
  return loss / static_cast<double>(b);
}

Learner::Learner(const DqnConfig& cfg, QNetwork& online, QNetwork& target, optim::Optimizer& opt)
    : cfg_(cfg), online_(online), target_(target), opt_(opt) {}

TrainStats Learner::train_step(FrameReplay& replay, double beta, std::mt19937_64& rng) {
  const int b = cfg_.batch_size;
  replay.sample(b, beta, rng, batch_);
  y_.resize(static_cast<std::size_t>(b)), td_.resize(static_cast<std::size_t>(b));

  target_.load_obs(batch_.next_obs.data(), b);
  const Matf& q_next_target = target_.forward(false);
  if (cfg_.double_dqn) {
    online_.load_obs(batch_.next_obs.data(), b);
    q_next_online_ = online_.forward(false);
  }
  td_targets(q_next_online_, q_next_target, batch_.ret, batch_.discount, cfg_.double_dqn, y_);

  online_.load_obs(batch_.obs.data(), b);
  const Matf& q = online_.forward(true);
  TrainStats st;
  st.q_mean = q.cast<double>().mean();
  st.loss = huber_loss(q, batch_.action, y_, batch_.weight, cfg_.huber_delta, dq_, td_);
  if (!std::isfinite(st.loss)) throw std::runtime_error("the loss is not finite");
  online_.zero_grad();
  online_.backward(dq_);
  st.grad_norm = cfg_.max_grad_norm > 0 ? optim::clip_grad_norm(online_.grads(), cfg_.max_grad_norm)
                                        : optim::global_norm(online_.grads());
  if (!std::isfinite(st.grad_norm)) throw std::runtime_error("the gradient is not finite");
  const optim::StepDiagnostics d = opt_.step(online_.params(), online_.grads());
  st.max_step_over_lr = d.max_step_over_lr, st.frac_step_exceeds_lr = d.frac_step_exceeds_lr;
  for (float t : td_) st.td_abs_mean += std::abs(t) / b;
  replay.update_priorities(batch_.index, td_);
  return st;
}

std::unique_ptr<optim::Optimizer> make_optimizer(const DqnConfig& cfg, std::size_t n) {
  if (cfg.optimizer == "rmsprop") {
    optim::RmspropConfig r = optim::rmsprop_dqn();
    r.lr = cfg.lr;
    return std::make_unique<optim::Rmsprop>(n, r);
  }
  optim::AdamConfig a = optim::adam_preset("adam");
  a.lr = cfg.lr;
  a.eps = cfg.adam_eps;
  return std::make_unique<optim::Adam>(n, a);
}

}  // namespace kerb::dqn
