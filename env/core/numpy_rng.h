#pragma once
// numpy's np.random.default_rng(seed) stream, bit for bit: SeedSequence -> PCG64 (XSL-RR 128/64),
// random() as 53-bit doubles, uniform(low, high) as low + (high-low)*random(), integers(n) through
// the buffered 32-bit Lemire path, standard_normal() through numpy's 256-layer ziggurat. A seed therefore gives Gymnasium's CarRacing track.
// This file is compiled with -ffp-contract=off: a fused multiply-add in uniform() changes ~15% of draws.
#include <array>
#include <cstdint>
#include <optional>

namespace kerb::env {
__extension__ using uint128 = unsigned __int128;  // GCC/Clang 128-bit integer (PCG64 state)
}

namespace kerb::env {

class NumpyRng {
 public:
  explicit NumpyRng(std::uint64_t seed = 0) { seed_with(seed); }
  void seed_with(std::uint64_t seed);
  // What Gymnasium's Env.reset(seed=...) does to np_random: a seed reseeds; no seed continues the
  // stream, which is seeded from the OS the first time.
  void reseed_for_reset(std::optional<std::uint64_t> seed);

  std::uint64_t next_uint64();
  std::uint32_t next_uint32();
  double random();                        // [0, 1)
  double uniform(double low, double high);
  double standard_normal();
  std::int64_t integers(std::int64_t n);  // [0, n), 1 <= n <= 2^32

  // Raw generator state, for checkpoints and tests.
  struct State {
    uint128 state = 0, inc = 0;
    bool has_uint32 = false;
    std::uint32_t uinteger = 0;
  };
  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s, seeded_ = true; }

 private:
  State s_;
  bool seeded_ = false;  // by reseed_for_reset or set_state
};

// SeedSequence(seed).generate_state(4, uint64), exposed for tests against numpy's vectors.
std::array<std::uint64_t, 4> seed_sequence_state(std::uint64_t seed);

}  // namespace kerb::env
