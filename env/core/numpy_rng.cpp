#include "env/core/numpy_rng.h"

#include <cmath>
#include <random>
#include <vector>

#include "env/core/ziggurat_tables.h"

namespace kerb::env {
namespace {

constexpr std::uint32_t kInitA = 0x43b0d7e5u, kMultA = 0x931e8875u;
constexpr std::uint32_t kInitB = 0x8b51f9ddu, kMultB = 0x58f38dedu;
constexpr std::uint32_t kMixMultL = 0xca01f9ddu, kMixMultR = 0x4973f715u;
constexpr int kXShift = 16;
constexpr int kPoolSize = 4;

std::uint32_t hashmix(std::uint32_t value, std::uint32_t& hash_const) {
  value ^= hash_const;
  hash_const *= kMultA;
  value *= hash_const;
  value ^= value >> kXShift;
  return value;
}

std::uint32_t mix(std::uint32_t x, std::uint32_t y) {
  std::uint32_t r = kMixMultL * x - kMixMultR * y;
  r ^= r >> kXShift;
  return r;
}

std::vector<std::uint32_t> to_uint32_words(std::uint64_t n) {
  if (n == 0) return {0u};
  std::vector<std::uint32_t> w;
  while (n != 0) {
    w.push_back(static_cast<std::uint32_t>(n & 0xFFFFFFFFu));
    n >>= 32;
  }
  return w;
}

const uint128 kMultiplier =
    (static_cast<uint128>(0x2360ED051FC65DA4ull) << 64) | 0x4385DF649FCCF645ull;

}  // namespace

std::array<std::uint64_t, 4> seed_sequence_state(std::uint64_t seed) {
  const std::vector<std::uint32_t> ent = to_uint32_words(seed);
  std::array<std::uint32_t, kPoolSize> pool{};
  std::uint32_t hc = kInitA;
  for (int i = 0; i < kPoolSize; ++i)
    pool[i] = hashmix(i < static_cast<int>(ent.size()) ? ent[i] : 0u, hc);
  for (int src = 0; src < kPoolSize; ++src)
    for (int dst = 0; dst < kPoolSize; ++dst)
      if (src != dst) pool[dst] = mix(pool[dst], hashmix(pool[src], hc));
  for (std::size_t src = kPoolSize; src < ent.size(); ++src)
    for (int dst = 0; dst < kPoolSize; ++dst) pool[dst] = mix(pool[dst], hashmix(ent[src], hc));

  std::array<std::uint32_t, 8> out32{};
  std::uint32_t hb = kInitB;
  for (int i = 0; i < 8; ++i) {
    std::uint32_t v = pool[i % kPoolSize];
    v ^= hb;
    hb *= kMultB;
    v *= hb;
    v ^= v >> kXShift;
    out32[i] = v;
  }
  std::array<std::uint64_t, 4> out{};
  for (int k = 0; k < 4; ++k)
    out[k] = static_cast<std::uint64_t>(out32[2 * k]) | (static_cast<std::uint64_t>(out32[2 * k + 1]) << 32);
  return out;
}

void NumpyRng::seed_with(std::uint64_t seed) {
  const auto s = seed_sequence_state(seed);
  const uint128 initstate = (static_cast<uint128>(s[0]) << 64) | s[1];
  const uint128 initseq = (static_cast<uint128>(s[2]) << 64) | s[3];
  s_ = State{};
  s_.inc = (initseq << 1) | 1u;
  s_.state = s_.inc;  // one step from state 0
  s_.state += initstate;
  s_.state = s_.state * kMultiplier + s_.inc;
}

std::uint64_t NumpyRng::next_uint64() {
  s_.state = s_.state * kMultiplier + s_.inc;
  const auto hi = static_cast<std::uint64_t>(s_.state >> 64);
  const auto lo = static_cast<std::uint64_t>(s_.state);
  const std::uint64_t x = hi ^ lo;
  const unsigned rot = static_cast<unsigned>(s_.state >> 122);
  return (x >> rot) | (x << ((-rot) & 63u));
}

std::uint32_t NumpyRng::next_uint32() {
  if (s_.has_uint32) {
    s_.has_uint32 = false;
    return s_.uinteger;
  }
  const std::uint64_t u = next_uint64();
  s_.uinteger = static_cast<std::uint32_t>(u >> 32);
  s_.has_uint32 = true;
  return static_cast<std::uint32_t>(u & 0xFFFFFFFFu);
}

void NumpyRng::reseed_for_reset(std::optional<std::uint64_t> seed) {
  if (seed) {
    seed_with(*seed);
  } else if (!seeded_) {
    std::random_device rd;
    seed_with((static_cast<std::uint64_t>(rd()) << 32) | rd());
  }
  seeded_ = true;
}

double NumpyRng::random() { return static_cast<double>(next_uint64() >> 11) * 0x1p-53; }

double NumpyRng::uniform(double low, double high) {
  const double range = high - low;
  const double scaled = range * random();  // kept apart from the add: no FMA (numpy does not fuse)
  return low + scaled;
}

// random_standard_normal in numpy's distributions.c: one 64-bit draw picks a layer (8 bits), a sign
// (1 bit) and a 52-bit position; 99.3% of draws land inside their layer's rectangle and return at
// once. The rest try the wedge, or the tail beyond r (idx 0), with more draws.
double NumpyRng::standard_normal() {
  namespace z = ziggurat;
  for (;;) {
    std::uint64_t r = next_uint64();
    const int idx = static_cast<int>(r & 0xff);
    r >>= 8;
    const bool negative = r & 0x1;
    const std::uint64_t rabs = (r >> 1) & 0x000fffffffffffffull;
    double x = static_cast<double>(rabs) * z::kWi[idx];
    if (negative) x = -x;
    if (rabs < z::kKi[idx]) return x;
    if (idx == 0) {
      for (;;) {
        // log1p(-u) rather than log(u): numpy's choice, so that u = 0 cannot reach log(0).
        const double xx = -z::kInvR * std::log1p(-random());
        const double yy = -std::log1p(-random());
        if (yy + yy > xx * xx) return ((rabs >> 8) & 0x1) ? -(z::kR + xx) : z::kR + xx;
      }
    }
    const double u = random();
    const double f = (z::kFi[idx - 1] - z::kFi[idx]) * u;
    if (f + z::kFi[idx] < std::exp(-0.5 * x * x)) return x;
  }
}

std::int64_t NumpyRng::integers(std::int64_t n) {
  const std::uint32_t rng = static_cast<std::uint32_t>(n - 1);
  if (rng == 0) return 0;
  const std::uint64_t rng_excl = static_cast<std::uint64_t>(rng) + 1;
  std::uint64_t m = static_cast<std::uint64_t>(next_uint32()) * rng_excl;
  auto leftover = static_cast<std::uint32_t>(m);
  if (leftover < rng_excl) {
    const auto threshold = static_cast<std::uint32_t>((0xFFFFFFFFull - rng) % rng_excl);
    while (leftover < threshold) {
      m = static_cast<std::uint64_t>(next_uint32()) * rng_excl;
      leftover = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::int64_t>(m >> 32);
}

}  // namespace kerb::env
