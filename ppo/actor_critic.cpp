#include "ppo/actor_critic.h"

#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "optim/checksum.h"

namespace kerb::ppo {
namespace {

std::unique_ptr<nn::Sequential<float>> make_trunk(const env::EnvSpec& spec, const PpoConfig& cfg) {
  if (cfg.trunk == "nature") {
    if (spec.obs_shape.size() != 3) throw std::invalid_argument("trunk 'nature' needs (C, H, W) observations");
    return std::make_unique<nn::Sequential<float>>(
        nn::nature_cnn<float>(nn::Shape{spec.obs_shape[0], spec.obs_shape[1], spec.obs_shape[2]}, cfg.hidden,
                              cfg.cnn_width));
  }
  auto net = std::make_unique<nn::Sequential<float>>(nn::Shape{static_cast<int>(spec.obs_size()), 1, 1});
  for (int h : cfg.mlp_hidden) net->linear(h).activation(cfg.activation);
  net->finalize();
  return net;
}

std::unique_ptr<nn::Sequential<float>> make_head(nn::Shape in, int out) {
  auto h = std::make_unique<nn::Sequential<float>>(in);
  h->linear(out);
  h->finalize();
  return h;
}

}  // namespace

ActorCritic::ActorCritic(const env::EnvSpec& spec, const PpoConfig& cfg)
    : discrete_(spec.discrete()),
      act_dim_(spec.discrete() ? spec.num_actions : spec.action_dim),
      shared_(cfg.shared_trunk),
      pixels_(spec.obs_type == env::ObsType::kU8),
      obs_size_(spec.obs_size()) {
  trunk_pi_ = make_trunk(spec, cfg);
  if (!shared_) trunk_v_ = make_trunk(spec, cfg);
  head_pi_ = make_head(trunk_pi_->output_shape(), act_dim_);
  head_v_ = make_head(trunk_pi_->output_shape(), 1);
  // Initialise each part with its own seed stream, then move everything into one buffer.
  if (cfg.init == "lecun") {
    for (auto [s, k] : {std::pair{trunk_pi_.get(), 0}, {trunk_v_.get(), 1}, {head_pi_.get(), 2}, {head_v_.get(), 3}})
      if (s) s->init(nn::InitKind::kLecun, 1.0, 1.0, cfg.seed * 4 + k);
  } else {
    trunk_pi_->init(nn::InitKind::kOrthogonal, std::sqrt(2.0), std::sqrt(2.0), cfg.seed * 4 + 0);
    if (trunk_v_) trunk_v_->init(nn::InitKind::kOrthogonal, std::sqrt(2.0), std::sqrt(2.0), cfg.seed * 4 + 1);
    head_pi_->init(nn::InitKind::kOrthogonal, 0.01, 0.01, cfg.seed * 4 + 2);
    head_v_->init(nn::InitKind::kOrthogonal, 1.0, 1.0, cfg.seed * 4 + 3);
  }
  std::size_t n = trunk_pi_->num_params() + head_pi_->num_params() + head_v_->num_params();
  if (trunk_v_) n += trunk_v_->num_params();
  n += discrete_ ? 0 : act_dim_;
  params_.assign(n, 0.f);
  grads_.assign(n, 0.f);
  std::size_t off = 0;
  for (nn::Sequential<float>* s : {trunk_pi_.get(), trunk_v_.get(), head_pi_.get(), head_v_.get()}) {
    if (!s) continue;
    s->bind_external(params_.data() + off, grads_.data() + off);
    off += s->num_params();
  }
  log_std_off_ = off;
  if (!discrete_)
    for (int j = 0; j < act_dim_; ++j) params_[off + j] = static_cast<float>(cfg.log_std_init);
}

void ActorCritic::load_obs(const std::uint8_t* obs, int batch) {
  x_.resize(batch, static_cast<Eigen::Index>(obs_size_));
  if (pixels_) {
    const Eigen::Map<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(
        obs, batch, static_cast<Eigen::Index>(obs_size_));
    x_ = m.cast<float>() * (1.f / 255.f);
  } else {
    std::memcpy(x_.data(), obs, sizeof(float) * obs_size_ * batch);
  }
}

void ActorCritic::forward(bool training) {
  for (nn::Sequential<float>* s : {trunk_pi_.get(), trunk_v_.get(), head_pi_.get(), head_v_.get()})
    if (s) s->set_training(training);
  const Matf& f = trunk_pi_->forward(x_);
  pi_out_ = &head_pi_->forward(f);
  v_out_ = &head_v_->forward(shared_ ? f : trunk_v_->forward(x_));
}

void ActorCritic::backward(const Matf& dpi, const Matf& dv) {
  const Matf& dfp = head_pi_->backward(dpi, true);
  if (shared_) {
    dfeat_ = dfp;
    dfeat_ += head_v_->backward(dv, true);
    trunk_pi_->backward(dfeat_, false);
  } else {
    trunk_pi_->backward(dfp, false);
    trunk_v_->backward(head_v_->backward(dv, true), false);
  }
}

void ActorCritic::zero_grad() { std::fill(grads_.begin(), grads_.end(), 0.f); }

std::string ActorCritic::describe() const {
  std::string s = "trunk " + trunk_pi_->describe();
  if (!shared_) s += "; value trunk " + trunk_v_->describe();
  s += "; policy head " + head_pi_->describe() + "; value head " + head_v_->describe();
  return s + "; " + std::to_string(params_.size()) + " parameters in all";
}

void ActorCritic::save(std::ostream& out) const {
  const std::uint64_t n = params_.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(params_.data()), static_cast<std::streamsize>(n * sizeof(float)));
  const std::uint64_t h = fnv1a(params_.data(), n * sizeof(float));
  out.write(reinterpret_cast<const char*>(&h), sizeof h);
}

void ActorCritic::load(std::istream& in) {
  std::uint64_t n = 0, h = 0;
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n)) throw std::runtime_error("model weights are truncated");
  if (n != params_.size())
    throw std::runtime_error("model weights hold " + std::to_string(n) + " parameters; this model has " +
                             std::to_string(params_.size()) + " (a different network config?)");
  std::vector<float> staged(n);
  if (!in.read(reinterpret_cast<char*>(staged.data()), static_cast<std::streamsize>(n * sizeof(float))) ||
      !in.read(reinterpret_cast<char*>(&h), sizeof h))
    throw std::runtime_error("model weights are truncated");
  if (h != fnv1a(staged.data(), n * sizeof(float))) throw std::runtime_error("model weights are corrupted (checksum)");
  std::memcpy(params_.data(), staged.data(), n * sizeof(float));
}

}  // namespace kerb::ppo
