#include "optim/optimizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "util/binary_io.h"

namespace kerb::optim {
namespace {

const std::string kMagic = "KERBOPT1";
constexpr std::uint32_t kVersion = 1;
// Reductions over kLanes interleaved partial results, which the compiler keeps in one vector
// register each: a single running double sum is a chain of dependent adds, and it was most of
// Adam's time. f(i, lane) folds coordinate i into its lane; the remainder goes to lane 0.
constexpr int kLanes = 8;
template <class F>
void over_lanes(std::size_t n, F&& f) {
  const std::size_t whole = n - n % kLanes;
  for (std::size_t i = 0; i < whole; i += kLanes)
    for (int l = 0; l < kLanes; ++l) f(i + l, l);
  for (std::size_t i = whole; i < n; ++i) f(i, 0);
}

double sum_of_squares(const float* x, std::size_t n) {
  double s[kLanes] = {};
  over_lanes(n, [&](std::size_t i, int l) { s[l] += double(x[i]) * x[i]; });
  for (int l = 1; l < kLanes; ++l) s[0] += s[l];
  return s[0];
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
  d.grad_norm = std::sqrt(sum_of_squares(grads.data(), n_));
  ++t_;
  std::copy(params.begin(), params.end(), before_.begin());
  update(params.data(), grads.data());
  measure_step(params.data(), d);
  return d;
}

void Optimizer::measure_step(const float* params, StepDiagnostics& d) const {
  double sq[kLanes] = {}, max[kLanes] = {}, over[kLanes] = {};
  over_lanes(n_, [&](std::size_t i, int lane) {
    const double a = std::fabs(double(params[i]) - double(before_[i]));
    sq[lane] += a * a;
    max[lane] = a > max[lane] ? a : max[lane];
    over[lane] += a > lr_ ? 1.0 : 0.0;
  });
  for (int l = 1; l < kLanes; ++l) sq[0] += sq[l], max[0] = std::max(max[0], max[l]), over[0] += over[l];
  d.update_norm = std::sqrt(sq[0]);
  d.max_step_over_lr = max[0] / lr_;
  d.frac_step_exceeds_lr = n_ ? over[0] / static_cast<double>(n_) : 0;
}

void Optimizer::save_state(std::ostream& out) const {
  util::BinaryWriter w(out);
  w.bytes(kMagic.data(), kMagic.size());
  w.pod(kVersion);
  w.str<std::uint32_t>(name());
  w.pod(static_cast<std::uint64_t>(n_));
  w.pod(static_cast<std::int64_t>(t_));
  const auto counters = const_cast<Optimizer*>(this)->state_counters();
  w.pod(static_cast<std::uint32_t>(counters.size()));
  for (std::int64_t c : counters) w.pod(c);
  const auto bufs = state_buffers_const();
  w.pod(static_cast<std::uint32_t>(bufs.size()));
  for (const auto& b : bufs) w.bytes(b.data(), b.size_bytes());
  w.finish("the optimizer state");
}

void Optimizer::load_state(std::istream& in) {
  util::BinaryReader r(in, "optimizer state");
  r.expect_magic(kMagic, "not a Kerb optimizer state (bad header)");
  const auto version = r.pod<std::uint32_t>("version");
  if (version != kVersion)
    r.fail("of version " + std::to_string(version) + ", which is not supported (expected " + std::to_string(kVersion) + ")");
  const std::string kind = r.str<std::uint32_t>("kind", 256);
  if (kind != name()) r.fail("for '" + kind + "', not '" + name() + "'");
  const auto n = r.pod<std::uint64_t>("size");
  if (n != n_)
    throw std::runtime_error("optimizer state holds " + std::to_string(n) + " parameters; this model has " +
                             std::to_string(n_));
  const auto t = r.pod<std::int64_t>("step count");
  const auto counters = state_counters();
  if (r.pod<std::uint32_t>("counter count") != counters.size()) r.fail("of a different set of counters");
  std::vector<std::int64_t> staged_counters(counters.size());
  for (auto& c : staged_counters) c = r.pod<std::int64_t>("counters");
  const auto bufs = state_buffers();
  if (r.pod<std::uint32_t>("buffer count") != bufs.size()) r.fail("of a different set of buffers");
  std::vector<std::vector<float>> staged(bufs.size(), std::vector<float>(n_));
  for (auto& b : staged) r.bytes(b.data(), b.size() * sizeof(float), "buffers");
  r.finish();
  // Only now, with everything checked, replace the live state.
  for (std::size_t k = 0; k < bufs.size(); ++k) std::memcpy(bufs[k].data(), staged[k].data(), n_ * sizeof(float));
  for (std::size_t k = 0; k < counters.size(); ++k) counters[k] = staged_counters[k];
  t_ = t;
}

}  // namespace kerb::optim
