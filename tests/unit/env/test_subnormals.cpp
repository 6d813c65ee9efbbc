// The learners flush subnormals to zero, the simulators keep IEEE arithmetic: under
// util::flush_subnormals_in_all_threads() an env stepped by VectorEnv (on every OpenMP thread) or
// by play_episodes computes a subnormal product as IEEE does, while the caller's own arithmetic
// (a learner's) flushes it. Each case runs in a fresh child process (the death tests' threadsafe
// style re-executes the binary: a forked copy of a process with an OpenMP pool would hang), as the
// mode is process-wide.
#include <cstdlib>
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "env/core/episodes.h"
#include "env/core/vector_env.h"
#include "util/subnormals.h"

using namespace kerb;

namespace {

// 1e-30 * 1e-10 = 1e-40: subnormal in IEEE, zero when flushed (volatile: computed at run time).
bool product_is_subnormal() {
  volatile float a = 1e-30f, b = 1e-10f;
  const float p = a * b;
  return p != 0.f;
}

// An env whose observation says whether its step computed with IEEE subnormals.
class ModeProbe final : public env::Env {
 public:
  const env::EnvSpec& spec() const override { return spec_; }

 protected:
  void reset_episode(std::optional<std::uint64_t>, void* obs) override { write(obs); }
  env::EnvStep step_episode(const float*, void* obs) override {
    write(obs);
    env::EnvStep r;
    r.terminated = ++t_ % 3 == 0;
    return r;
  }

 private:
  void write(void* obs) { static_cast<float*>(obs)[0] = product_is_subnormal() ? 1.f : 0.f; }
  env::EnvSpec spec_{"probe", {1}, env::ObsType::kF32, 1, {-1.f}, {1.f}, 0, 0, {}};
  int t_ = 0;
};

// Each exits with 0 when the modes are as promised, else with the number of the broken check.
[[noreturn]] void flush_then_scope() {
  if (!product_is_subnormal()) std::exit(2);  // IEEE by default
  util::flush_subnormals_in_all_threads();
  if (product_is_subnormal() || !util::subnormals_flushed()) std::exit(3);
  {
    const util::IeeeSubnormals keep;
    if (!product_is_subnormal()) std::exit(4);
  }
  std::exit(product_is_subnormal() ? 5 : 0);  // flushed again after the scope
}

[[noreturn]] void envs_under_a_flushing_learner() {
  util::flush_subnormals_in_all_threads();
  env::VectorEnv v(4, [](int) { return std::make_unique<ModeProbe>(); }, 2);
  v.reset(1);
  for (int i = 0; i < 4; ++i)
    if (reinterpret_cast<const float*>(v.obs())[i] != 1.f) std::exit(2);
  const std::vector<float> act(4, 0.f);
  for (int t = 0; t < 5; ++t) {  // steps and auto-resets, on both threads
    v.step(act.data());
    for (int i = 0; i < 4; ++i)
      if (reinterpret_cast<const float*>(v.obs())[i] != 1.f) std::exit(3);
  }
  ModeProbe single;
  bool as_promised = true;
  env::play_episodes(single, 2, 0, [&](const std::uint8_t* obs, float* a) {
    a[0] = 0;  // the env saw IEEE, the policy (the learner's side) flushes
    as_promised = as_promised && reinterpret_cast<const float*>(obs)[0] == 1.f && !product_is_subnormal();
  });
  std::exit(as_promised ? 0 : 4);
}

}  // namespace

TEST(Subnormals, TheCallerFlushesThemAndAScopeKeepsThem) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(flush_then_scope(), ::testing::ExitedWithCode(0), "");
}

TEST(Subnormals, EnvsComputeWithIeeeSubnormalsUnderAFlushingLearner) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(envs_under_a_flushing_learner(), ::testing::ExitedWithCode(0), "");
}
