#include "optim/optimizer.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "optim/checksum.h"

namespace kerb::optim {
namespace {

using kerb::fnv1a;

constexpr char kMagic[8] = {'K', 'E', 'R', 'B', 'O', 'P', 'T', '1'};
constexpr std::uint32_t kVersion = 1;

template <class T>
void put(std::ostream& out, const T& v, std::uint64_t& h) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
  h = fnv1a(&v, sizeof v, h);
}

template <class T>
T get(std::istream& in, std::uint64_t& h, const char* what) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v))
    throw std::runtime_error(std::string("optimizer state is truncated (while reading ") + what + ")");
  h = fnv1a(&v, sizeof v, h);
  return v;
}

}  // namespace

void Optimizer::set_lr(double lr) {
  if (!(lr > 0) || !std::isfinite(lr))
    throw std::invalid_argument("lr = " + std::to_string(lr) + " is out of range: the learning rate must be > 0");
  lr_ = lr;
}

StepDiagnostics Optimizer::step(std::span<float> params, std::span<const float> grads) {
  if (params.size() != n_ || grads.size() != n_)
    throw std::invalid_argument(name() + ": step() got " + std::to_string(params.size()) + " parameters and " +
                                std::to_string(grads.size()) + " gradients; this optimizer was made for " +
                                std::to_string(n_));
  StepDiagnostics d;
  double g2 = 0;
  for (std::size_t i = 0; i < n_; ++i) g2 += double(grads[i]) * grads[i];
  d.grad_norm = std::sqrt(g2);
  ++t_;
  update(params.data(), grads.data(), d);
  d.update_norm = std::sqrt(d.update_norm);
  d.max_step_over_lr /= lr_;
  d.frac_step_exceeds_lr = n_ ? d.frac_step_exceeds_lr / static_cast<double>(n_) : 0;
  return d;
}

void Optimizer::save_state(std::ostream& out) const {
  std::uint64_t h = fnv1a(kMagic, sizeof kMagic);
  out.write(kMagic, sizeof kMagic);
  put(out, kVersion, h);
  const std::string kind = name();
  put(out, static_cast<std::uint32_t>(kind.size()), h);
  out.write(kind.data(), static_cast<std::streamsize>(kind.size()));
  h = fnv1a(kind.data(), kind.size(), h);
  put(out, static_cast<std::uint64_t>(n_), h);
  put(out, static_cast<std::int64_t>(t_), h);
  const auto counters = const_cast<Optimizer*>(this)->state_counters();
  put(out, static_cast<std::uint32_t>(counters.size()), h);
  for (std::int64_t c : counters) put(out, c, h);
  const auto bufs = state_buffers_const();
  put(out, static_cast<std::uint32_t>(bufs.size()), h);
  for (const auto& b : bufs) {
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size_bytes()));
    h = fnv1a(b.data(), b.size_bytes(), h);
  }
  out.write(reinterpret_cast<const char*>(&h), sizeof h);
  if (!out) throw std::runtime_error("writing the optimizer state failed (disk full?)");
}

void Optimizer::load_state(std::istream& in) {
  char magic[8];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error("not a Kerb optimizer state (bad header)");
  std::uint64_t h = fnv1a(kMagic, sizeof kMagic);
  const auto version = get<std::uint32_t>(in, h, "version");
  if (version != kVersion)
    throw std::runtime_error("optimizer state version " + std::to_string(version) + " is not supported (expected " +
                             std::to_string(kVersion) + ")");
  const auto kind_len = get<std::uint32_t>(in, h, "kind");
  if (kind_len > 256) throw std::runtime_error("optimizer state is corrupted (kind length)");
  std::string kind(kind_len, '\0');
  if (!in.read(kind.data(), kind_len)) throw std::runtime_error("optimizer state is truncated (while reading kind)");
  h = fnv1a(kind.data(), kind.size(), h);
  if (kind != name()) throw std::runtime_error("optimizer state is for '" + kind + "', not '" + name() + "'");
  const auto n = get<std::uint64_t>(in, h, "size");
  if (n != n_)
    throw std::runtime_error("optimizer state holds " + std::to_string(n) + " parameters; this model has " +
                             std::to_string(n_));
  const auto t = get<std::int64_t>(in, h, "step count");
  const auto counters = state_counters();
  const auto ncount = get<std::uint32_t>(in, h, "counter count");
  if (ncount != counters.size()) throw std::runtime_error("optimizer state has a different set of counters");
  std::vector<std::int64_t> staged_counters(ncount);
  for (auto& c : staged_counters) c = get<std::int64_t>(in, h, "counters");
  const auto nbuf = get<std::uint32_t>(in, h, "buffer count");
  const auto bufs = state_buffers();
  if (nbuf != bufs.size()) throw std::runtime_error("optimizer state has a different set of buffers");
  std::vector<std::vector<float>> staged(bufs.size(), std::vector<float>(n_));
  for (auto& b : staged) {
    if (!in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size() * sizeof(float))))
      throw std::runtime_error("optimizer state is truncated (while reading buffers)");
    h = fnv1a(b.data(), b.size() * sizeof(float), h);
  }
  std::uint64_t stored = 0;
  if (!in.read(reinterpret_cast<char*>(&stored), sizeof stored))
    throw std::runtime_error("optimizer state is truncated (checksum missing)");
  if (stored != h) throw std::runtime_error("optimizer state is corrupted (checksum mismatch)");
  // Only now, with everything checked, replace the live state.
  for (std::size_t k = 0; k < bufs.size(); ++k) std::memcpy(bufs[k].data(), staged[k].data(), n_ * sizeof(float));
  for (std::size_t k = 0; k < counters.size(); ++k) counters[k] = staged_counters[k];
  t_ = t;
}

}  // namespace kerb::optim
