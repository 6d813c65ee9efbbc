#include "ppo/obs_normalizer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "util/checksum.h"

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

void ObsNormalizer::save(std::ostream& out) const {
  std::vector<double> body;
  body.reserve(2 + 2 * mean_.size());
  body.push_back(static_cast<double>(mean_.size()));
  body.push_back(count_);
  body.insert(body.end(), mean_.begin(), mean_.end());
  body.insert(body.end(), var_.begin(), var_.end());
  const std::uint64_t h = util::fnv1a(body.data(), body.size() * sizeof(double));
  out.write(kMagic, sizeof kMagic);
  out.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size() * sizeof(double)));
  out.write(reinterpret_cast<const char*>(&h), sizeof h);
}

void ObsNormalizer::load(std::istream& in) {
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0)
    throw std::runtime_error("observation normaliser missing (the run was trained with norm_obs)");
  std::vector<double> body(2 + 2 * mean_.size());
  std::uint64_t h = 0;
  if (!in.read(reinterpret_cast<char*>(body.data()), 2 * sizeof(double)))
    throw std::runtime_error("observation normaliser is truncated");
  if (body[0] != static_cast<double>(mean_.size()))
    throw std::runtime_error("observation normaliser has " + std::to_string(static_cast<long>(body[0])) +
                             " features; the env has " + std::to_string(mean_.size()));
  if (!in.read(reinterpret_cast<char*>(body.data() + 2), static_cast<std::streamsize>(2 * mean_.size() * sizeof(double))) ||
      !in.read(reinterpret_cast<char*>(&h), sizeof h))
    throw std::runtime_error("observation normaliser is truncated");
  if (h != util::fnv1a(body.data(), body.size() * sizeof(double)))
    throw std::runtime_error("observation normaliser is corrupted (checksum)");
  count_ = body[1];
  std::copy(body.begin() + 2, body.begin() + 2 + static_cast<std::ptrdiff_t>(mean_.size()), mean_.begin());
  std::copy(body.begin() + 2 + static_cast<std::ptrdiff_t>(mean_.size()), body.end(), var_.begin());
}

}  // namespace kerb::ppo
