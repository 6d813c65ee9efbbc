// numpy's default_rng stream against the vectors of shared/spec/numpy-rng.md and the raw draws
// Gymnasium made for seed 0 (track_seed0.json: rng_attempts).
#include <gtest/gtest.h>

#include "env/carracing/constants.h"
#include "env/core/numpy_rng.h"
#include "vectors.h"

using kerb::env::NumpyRng;
using kerb::env::seed_sequence_state;

TEST(NumpyRng, SeedSequenceStateMatchesNumpy) {
  using A = std::array<std::uint64_t, 4>;
  EXPECT_EQ(seed_sequence_state(0), (A{0xdb2cd7e7b0f478beull, 0xabf4641a2c71ba49ull, 0x20c6ed6d9d7b8d41ull, 0x2c4099de223c39d4ull}));
  EXPECT_EQ(seed_sequence_state(1), (A{0x672d8ee56d6791ffull, 0x8ae19ca14eb1072cull, 0x4915796d1322fc4aull, 0xd0cc2bdcaba049bdull}));
  EXPECT_EQ(seed_sequence_state(42), (A{0x9f1e2e6dcd540ab7ull, 0xd57873dc79fb94b6ull, 0x7d282a1b64d420b7ull, 0x336579714692d5ffull}));
  EXPECT_EQ(seed_sequence_state(4294967301ull),
            (A{0xf9c15bd6e249d9acull, 0xb2021b4036320ed7ull, 0x9388b47fe6dcf739ull, 0x5eeba8d9ad6439e1ull}));
}

TEST(NumpyRng, SeededStateAndIncMatchNumpy) {
  const NumpyRng r(0);
  const auto hi = [](kerb::env::uint128 v) { return static_cast<std::uint64_t>(v >> 64); };
  const auto lo = [](kerb::env::uint128 v) { return static_cast<std::uint64_t>(v); };
  EXPECT_EQ(hi(r.state().state), 0x1aa1b5345996452dull);
  EXPECT_EQ(lo(r.state().state), 0x09585eb7a69561e3ull);
  EXPECT_EQ(hi(r.state().inc), 0x418ddadb3af71a82ull);
  EXPECT_EQ(lo(r.state().inc), 0x588133bc447873a9ull);
}

TEST(NumpyRng, RawOutputsAndDoubles) {
  NumpyRng r0(0);
  EXPECT_EQ(r0.next_uint64(), 0xa30febcfd9c2825full);
  EXPECT_EQ(r0.next_uint64(), 0x4510bdf882d9d721ull);
  EXPECT_EQ(r0.random(), 0x1.4fa7b529d9bd0p-5);
  EXPECT_EQ(r0.random(), 0x1.0ec9ed84d0bc0p-6);
  EXPECT_EQ(r0.random(), 0x1.a064f4f059bcap-1);

  NumpyRng r42(42);
  const double want42[5] = {0x1.8c43f79a2db24p-1, 0x1.c16959869e47ep-2, 0x1.b79a2584ddb42p-1, 0x1.650d6c1c2c011p-1,
                            0x1.81c01b5339380p-4};
  for (double w : want42) EXPECT_EQ(r42.random(), w);

  NumpyRng big(4294967301ull);
  EXPECT_EQ(big.next_uint64(), 0xc6323ec321deb8d1ull);
  EXPECT_EQ(big.random(), 0x1.e20520871ce80p-2);
}

TEST(NumpyRng, CarRacingUniformDrawsAreUnfused) {
  // uniform(50, 150) is where an FMA would change the last bit (numpy-rng.md §7).
  NumpyRng r(0);
  const double two_pi_12 = 2 * kerb::env::kPi * 1 / 12;
  EXPECT_EQ(r.uniform(0, two_pi_12), 0x1.55844394e8d94p-2);
  EXPECT_EQ(r.uniform(150.0 / 3, 150.0), 0x1.33ea28d44c745p+6);
  EXPECT_EQ(r.uniform(0, two_pi_12), 0x1.5f7f48f9277c8p-6);
  EXPECT_EQ(r.uniform(150.0 / 3, 150.0), 0x1.9d38dc18fc313p+5);
  EXPECT_EQ(r.uniform(0, two_pi_12), 0x1.b40c127654773p-2);
  EXPECT_EQ(r.uniform(150.0 / 3, 150.0), 0x1.1a8d15e709e21p+7);
}

TEST(NumpyRng, IntegersUseTheBufferedHalves) {
  // [integers(3), random(), integers(3), random(), integers(3)] = [2, 0.2697..., 1, 0.0409..., 0]
  NumpyRng r(0);
  EXPECT_EQ(r.integers(3), 2);
  EXPECT_EQ(r.random(), 0.2697867137638703);
  EXPECT_EQ(r.integers(3), 1);
  EXPECT_EQ(r.random(), 0.04097352393619469);
  EXPECT_EQ(r.integers(3), 0);
}

TEST(NumpyRng, StreamMatchesGymnasiumTrackDraws) {
  const auto& j = kerb::test::vectors_json("track_seed0.json");
  NumpyRng r(0);
  int n = 0;
  for (const auto& attempt : j["rng_attempts"])
    for (const auto& d : attempt["draws"]) {
      ASSERT_EQ(r.random(), d["u_noise"].get<double>()) << "draw " << n;
      ASSERT_EQ(r.random(), d["u_rad"].get<double>()) << "draw " << n;
      ++n;
    }
  EXPECT_EQ(n, 12);
}

TEST(NumpyRng, StateRoundTrip) {
  NumpyRng a(7);
  a.random();
  a.integers(3);
  NumpyRng b(99);
  b.set_state(a.state());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next_uint32(), b.next_uint32());
}
