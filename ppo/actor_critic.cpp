#include "ppo/actor_critic.h"

#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "util/binary_io.h"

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
    : head_(spec, cfg.distribution, cfg.beta_action),
      shared_(cfg.shared_trunk),
      pixels_(spec.obs_type == env::ObsType::kU8),
      obs_size_(spec.obs_size()) {
  trunk_pi_ = make_trunk(spec, cfg);
  if (!shared_) trunk_v_ = make_trunk(spec, cfg);
  const int act_dim = head_.dim();
  head_pi_ = make_head(trunk_pi_->output_shape(), act_dim);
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
  n += log_std_size();
  params_.assign(n, 0.f);
  grads_.assign(n, 0.f);
  std::size_t off = 0;
  for (nn::Sequential<float>* s : {trunk_pi_.get(), trunk_v_.get(), head_pi_.get(), head_v_.get()}) {
    if (!s) continue;
    s->bind_external(params_.data() + off, grads_.data() + off);
    off += s->num_params();
  }
  log_std_off_ = off;
  for (float& ls : log_std()) ls = static_cast<float>(cfg.log_std_init);
}

void ActorCritic::load_obs(const std::uint8_t* obs, int batch) {
  x_.resize(batch, static_cast<Eigen::Index>(obs_size_));
  if (pixels_) {
    // A plain loop, which the compiler vectorises; Eigen's cast from bytes runs one pixel at a
    // time (4% of the main job). The same float products either way.
    float* x = x_.data();
    const std::size_t n = obs_size_ * static_cast<std::size_t>(batch);
    for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(obs[i]) * (1.f / 255.f);
  } else {
    std::memcpy(x_.data(), obs, sizeof(float) * obs_size_ * batch);
  }
}

void ActorCritic::forward(bool training) {
  for (nn::Sequential<float>* s : {trunk_pi_.get(), trunk_v_.get(), head_pi_.get(), head_v_.get()})
    if (s) s->set_training(training);
  const Matf& f = trunk_pi_->forward(x_);
  features_ = &f;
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

// The count, then the parameters under their own checksum.
void ActorCritic::save(std::ostream& out) const {
  const std::uint64_t n = params_.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  util::BinaryWriter w(out);
  w.bytes(params_.data(), n * sizeof(float));
  w.finish("the model weights");
}

void ActorCritic::load(std::istream& in) {
  std::uint64_t n = 0;
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n)) throw std::runtime_error("model weights are truncated");
  if (n != params_.size())
    throw std::runtime_error("model weights hold " + std::to_string(n) + " parameters; this model has " +
                             std::to_string(params_.size()) + " (a different network config?)");
  util::BinaryReader r(in, "model weights");
  std::vector<float> staged(n);
  r.bytes(staged.data(), n * sizeof(float), "parameters");
  r.finish();
  std::memcpy(params_.data(), staged.data(), n * sizeof(float));
}

namespace {

const std::string kWeightsMagic = "KERBAC01";
constexpr std::uint32_t kWeightsVersion = 1;

}  // namespace

// Each part in buffer order, with its layers; the log std last as a part of its own.
std::vector<std::pair<std::string, const nn::Sequential<float>*>> ActorCritic::parts() const {
  std::vector<std::pair<std::string, const nn::Sequential<float>*>> p{{"policy trunk", trunk_pi_.get()}};
  if (trunk_v_) p.emplace_back("value trunk", trunk_v_.get());
  p.emplace_back("policy head", head_pi_.get());
  p.emplace_back("value head", head_v_.get());
  return p;
}

void ActorCritic::save_weights(std::ostream& out) const {
  util::BinaryWriter w(out);
  w.bytes(kWeightsMagic.data(), kWeightsMagic.size());
  w.pod(kWeightsVersion);
  const auto ps = parts();
  w.pod(static_cast<std::uint32_t>(ps.size()));
  for (const auto& [name, net] : ps) {
    w.str<std::uint32_t>(name);
    w.pod(static_cast<std::uint32_t>(net->num_layers()));
    for (std::size_t i = 0; i < net->num_layers(); ++i) {
      w.str<std::uint32_t>(net->layer(i).name());
      w.pod(static_cast<std::uint64_t>(net->layer(i).num_params()));
    }
  }
  w.pod(static_cast<std::uint64_t>(log_std_size()));
  w.pod(static_cast<std::uint64_t>(params_.size()));
  w.bytes(params_.data(), params_.size() * sizeof(float));
  w.finish("the model weights");
}

void ActorCritic::load_weights(std::istream& in) {
  const auto start = in.tellg();
  char head[8] = {};
  in.read(head, sizeof head);
  in.clear();
  in.seekg(start);
  if (std::string(head, sizeof head) != kWeightsMagic) return load(in);  // the flat form older runs wrote
  util::BinaryReader r(in, "model weights");
  r.expect_magic(kWeightsMagic, "not Kerb model weights (bad header)");
  const auto version = r.pod<std::uint32_t>("version");
  if (version != kWeightsVersion)
    r.fail("of version " + std::to_string(version) + ", which is not supported (expected " +
           std::to_string(kWeightsVersion) + ")");
  const auto ps = parts();
  const auto nparts = r.pod<std::uint32_t>("part count");
  if (nparts != ps.size())
    r.fail("for a network of " + std::to_string(nparts) + " parts; this model has " + std::to_string(ps.size()) +
           " (" + describe() + ")");
  for (const auto& [name, net] : ps) {
    const std::string got = r.str<std::uint32_t>("part name", 256);
    if (got != name) r.fail("for a network whose next part is the " + got + "; this model's is the " + name);
    const auto layers = r.pod<std::uint32_t>("layer count");
    if (layers != net->num_layers())
      r.fail("for a " + name + " of " + std::to_string(layers) + " layers; this model's is " + net->describe());
    for (std::size_t i = 0; i < layers; ++i) {
      const std::string layer = r.str<std::uint32_t>("layer name", 4096);
      const auto n = r.pod<std::uint64_t>("layer size");
      if (layer != net->layer(i).name() || n != net->layer(i).num_params())
        r.fail("for a " + name + " whose layer " + std::to_string(i + 1) + " is " + layer + " (" + std::to_string(n) +
               " parameters); this model's is " + net->layer(i).name() + " (" +
               std::to_string(net->layer(i).num_params()) + ")");
    }
  }
  if (r.pod<std::uint64_t>("log std size") != log_std_size()) r.fail("for another action size");
  if (r.pod<std::uint64_t>("parameter count") != params_.size()) r.fail("for another parameter count");
  std::vector<float> staged(params_.size());
  r.bytes(staged.data(), staged.size() * sizeof(float), "parameters");
  r.finish();
  std::memcpy(params_.data(), staged.data(), staged.size() * sizeof(float));
}

}  // namespace kerb::ppo
