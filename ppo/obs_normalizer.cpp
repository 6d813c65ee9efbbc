#include "ppo/obs_normalizer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "util/binary_io.h"

namespace kerb::ppo {

namespace {
constexpr char kMagic[8] = {'K', 'E', 'R', 'B', 'O', 'N', 'R', 'M'};
}

ObsNormalizer::ObsNormalizer(std::size_t dim, double clip) : mean_(dim, 0.0), var_(dim, 1.0), clip_(clip) {}

void ObsNormalizer::update(const float* obs) {
  // A batch of one: batch mean x, batch variance 0.
  const double tot = count_ + 1.0;
  for (std::size_t i = 0; i < mean_.size(); ++i) {
    const double delta = static_cast<double>(obs[i]) - mean_[i];
    mean_[i] += delta / tot;
    var_[i] = (var_[i] * count_ + delta * delta * count_ / tot) / tot;
  }
  count_ = tot;
}

void ObsNormalizer::normalize(const float* in, float* out) const {
  for (std::size_t i = 0; i < mean_.size(); ++i) {
    const double z = (static_cast<double>(in[i]) - mean_[i]) / std::sqrt(var_[i] + 1e-8);
    out[i] = static_cast<float>(std::clamp(z, -clip_, clip_));
  }
}

// The magic, then the body (size, count, means, variances) under its own checksum.
void ObsNormalizer::save(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  util::BinaryWriter w(out);
  w.pod(static_cast<double>(mean_.size()));
  w.pod(count_);
  w.bytes(mean_.data(), mean_.size() * sizeof(double));
  w.bytes(var_.data(), var_.size() * sizeof(double));
  w.finish("the observation normaliser");
}

void ObsNormalizer::load(std::istream& in) {
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0)
    throw std::runtime_error("observation normaliser missing (the run was trained with norm_obs)");
  util::BinaryReader r(in, "observation normaliser");
  const auto size = r.pod<double>("size");
  // The size is stored as a double; one that is no feature count is corruption, not another env.
  if (!(size >= 0 && size <= 1e9) || size != std::floor(size)) r.fail("corrupted (size)");
  if (size != static_cast<double>(mean_.size()))
    throw std::runtime_error("observation normaliser has " + std::to_string(static_cast<long>(size)) +
                             " features; the env has " + std::to_string(mean_.size()));
  const auto count = r.pod<double>("count");
  std::vector<double> mean(mean_.size()), var(var_.size());
  r.bytes(mean.data(), mean.size() * sizeof(double), "means");
  r.bytes(var.data(), var.size() * sizeof(double), "variances");
  r.finish();
  count_ = count, mean_ = std::move(mean), var_ = std::move(var);
}

}  // namespace kerb::ppo
