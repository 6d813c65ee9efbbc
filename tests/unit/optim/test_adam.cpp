// Adam against steps computed by hand (in double, from the formulas of torch.optim.Adam/AdamW),
// the beta1 = beta2 step bound, resets, presets and validation.
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "optim/adam.h"

using namespace kerb::optim;

namespace {

// Reference Adam on one coordinate, in double.
struct RefAdam {
  AdamConfig c;
  double m = 0, v = 0, vmax = 0;
  long t = 0;
  double step(double p, double g) {
    ++t;
    if (c.weight_decay != 0 && !c.decoupled_weight_decay) g += c.weight_decay * p;
    if (c.decoupled_weight_decay) p *= 1 - c.lr * c.weight_decay;
    m = c.beta1 * m + (1 - c.beta1) * g;
    v = c.beta2 * v + (1 - c.beta2) * g * g;
    vmax = std::max(vmax, v);
    const double second = c.amsgrad ? vmax : v;
    if (!c.bias_correction) return p - c.lr * m / (std::sqrt(second) + c.eps);
    const double mhat_scale = 1 / (1 - std::pow(c.beta1, t));
    const double bc2 = std::sqrt(1 - std::pow(c.beta2, t));
    return p - c.lr * mhat_scale * m / (std::sqrt(second) / bc2 + c.eps);
  }
};

// 37 coordinates: the update loop's vectorised body and its scalar remainder both meet the reference.
void expect_matches_reference(const AdamConfig& cfg) {
  constexpr int n = 37;
  std::mt19937 rng(3);
  std::normal_distribution<float> nd(0.f, 1.f);
  std::vector<float> p(n);
  for (float& x : p) x = nd(rng);
  std::vector<RefAdam> ref(n, RefAdam{cfg});
  std::vector<double> rp(p.begin(), p.end());
  Adam opt(n, cfg);
  for (int step = 0; step < 6; ++step) {
    std::vector<float> g(n);
    for (int i = 0; i < n; ++i) g[i] = step == 2 && i % 5 == 0 ? 0.f : nd(rng) * (i % 3 == 0 ? 1e-3f : 1.f);
    opt.step(p, g);
    for (int i = 0; i < n; ++i) {
      rp[i] = ref[i].step(rp[i], g[i]);
      ASSERT_NEAR(p[i], rp[i], 2e-6) << "coordinate " << i << " step " << opt.steps();
    }
  }
}

}  // namespace

TEST(Adam, MatchesHandComputedStepsWithBiasCorrection) { expect_matches_reference(AdamConfig{}); }

TEST(Adam, MatchesHandComputedStepsWithoutBiasCorrection) {
  AdamConfig c;
  c.bias_correction = false;
  c.lr = 0.01;
  expect_matches_reference(c);
}

TEST(Adam, CoupledWeightDecayIsL2InTheGradient) {
  AdamConfig c;
  c.weight_decay = 0.1;
  expect_matches_reference(c);
}

TEST(Adam, DecoupledWeightDecayIsAdamW) {
  AdamConfig c;
  c.weight_decay = 0.1;
  c.decoupled_weight_decay = true;
  c.lr = 0.05;
  expect_matches_reference(c);
}

TEST(Adam, AmsgradUsesTheRunningMax) {
  AdamConfig c;
  c.amsgrad = true;
  c.beta2 = 0.9;
  expect_matches_reference(c);
}

TEST(Adam, FirstStepIsLrTimesSignOfGradient) {
  // With bias correction, step 1 is lr * g / (|g| + eps): the first step is always ~lr.
  Adam opt(2, adam_preset("adam"));
  std::vector<float> p = {0, 0};
  const std::vector<float> g = {3.0f, -1e-3f};
  const StepDiagnostics d = opt.step(p, g);
  EXPECT_NEAR(p[0], -1e-3, 1e-9);
  EXPECT_NEAR(p[1], 1e-3 * 1e-3 / (1e-3 + 1e-8), 1e-9);  // eps shows on small gradients
  EXPECT_NEAR(d.grad_norm, std::sqrt(9.0 + 1e-6), 1e-6);
  EXPECT_NEAR(d.max_step_over_lr, 1.0, 1e-4);
  EXPECT_NEAR(d.update_norm, std::sqrt(2.0) * 1e-3, 1e-8);
}

// A coordinate's value cannot depend on where it sits in the buffer (in the loop's vector body or in
// its remainder): resumed runs and thread-count comparisons rely on that.
TEST(Adam, ACoordinateGetsTheSameBitsInALongBufferAsAlone) {
  for (const char* preset : {"adam", "adam_ppo"}) {
    for (const bool amsgrad : {false, true}) {
      AdamConfig c = adam_preset(preset);
      c.amsgrad = amsgrad;
      c.weight_decay = amsgrad ? 1e-3 : 0;
      constexpr int n = 45;
      std::mt19937 rng(7);
      std::normal_distribution<float> nd(0.f, 1.f);
      std::vector<float> p(n);
      for (float& x : p) x = nd(rng);
      std::vector<float> alone = p;
      Adam all(n, c);
      std::vector<Adam> one;
      one.reserve(n);
      for (int i = 0; i < n; ++i) one.emplace_back(1, c);
      for (int step = 0; step < 5; ++step) {
        std::vector<float> g(n);
        for (float& x : g) x = nd(rng);
        all.step(p, g);
        for (int i = 0; i < n; ++i) one[i].step(std::span<float>(&alone[i], 1), std::span<const float>(&g[i], 1));
      }
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(p[i]), std::bit_cast<std::uint32_t>(alone[i]))
            << preset << (amsgrad ? " amsgrad" : "") << ", coordinate " << i;
    }
  }
}

TEST(Adam, EqualBetasBoundEveryStepWhileDefaultAdamOvershoots) {
  // Dohare et al. 2023: after a long run of small gradients a spike makes default Adam step about
  // (1 - beta1) / sqrt(1 - beta2) = 3.16 lr; with beta1 = beta2, |m_hat| <= sqrt(v_hat) (Jensen),
  // so no coordinate ever moves more than lr (up to eps).
  const std::size_t n = 64;
  std::mt19937 gen(3);
  std::normal_distribution<float> small(0.f, 1e-4f);
  Adam def(n, adam_preset("adam")), ns(n, adam_preset("nonstationary_adam"));
  std::vector<float> pd(n, 0.f), pn(n, 0.f), g(n);
  double worst_ns = 0, spike_def = 0;
  for (int t = 0; t < 3000; ++t) {
    for (auto& x : g) x = small(gen);
    if (t == 2500) std::fill(g.begin(), g.end(), 1.0f);  // the spike
    const StepDiagnostics dd = def.step(pd, g);
    const StepDiagnostics dn = ns.step(pn, g);
    worst_ns = std::max(worst_ns, dn.max_step_over_lr);
    if (t == 2500) spike_def = dd.max_step_over_lr;
  }
  EXPECT_LE(worst_ns, 1.0 + 1e-5);
  EXPECT_GT(spike_def, 2.5);
}

TEST(Adam, ResetsClearTheStateOrOnlyTheClock) {
  Adam opt(1, AdamConfig{});
  std::vector<float> p = {0}, g = {1};
  for (int i = 0; i < 3; ++i) opt.step(p, g);
  EXPECT_EQ(opt.bias_timestep(), 3);
  opt.reset_timestep();
  EXPECT_EQ(opt.bias_timestep(), 0);
  EXPECT_GT(opt.first_moment()[0], 0.f);  // Adam-Rel keeps the moments
  opt.reset_state();
  EXPECT_EQ(opt.first_moment()[0], 0.f);
  EXPECT_EQ(opt.second_moment()[0], 0.f);

  // Every N updates: after a reset the step behaves like a first step again (size ~lr).
  AdamConfig c;
  c.reset_every = 5;
  Adam periodic(1, c);
  std::vector<float> q = {0};
  for (int i = 0; i < 5; ++i) periodic.step(q, std::vector<float>{1e-3f});
  const StepDiagnostics d = periodic.step(q, std::vector<float>{1.0f});
  EXPECT_EQ(periodic.bias_timestep(), 1);
  EXPECT_NEAR(d.max_step_over_lr, 1.0, 1e-4);
}

TEST(Adam, PresetsAndValidation) {
  EXPECT_EQ(adam_preset("adam_ppo").eps, 1e-5);
  EXPECT_EQ(adam_preset("nonstationary_adam").beta1, 0.99);
  EXPECT_EQ(adam_preset("nonstationary_adam").beta2, 0.99);
  EXPECT_THROW(adam_preset("adamm"), std::invalid_argument);
  AdamConfig bad;
  bad.beta2 = 1.0;
  try {
    Adam a(1, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("adam.beta2"), std::string::npos) << e.what();
  }
  bad = AdamConfig{};
  bad.lr = -1;
  EXPECT_THROW(Adam(1, bad), std::invalid_argument);
  Adam ok(3, AdamConfig{});
  std::vector<float> p(2), g(2);
  EXPECT_THROW(ok.step(p, g), std::invalid_argument);  // wrong size
}

TEST(OptimizerState, SaveLoadResumesBitForBit) {
  AdamConfig c;
  c.amsgrad = true;
  Adam a(4, c), b(4, c);
  std::vector<float> pa = {1, 2, 3, 4};
  std::mt19937 gen(1);
  std::normal_distribution<float> nd;
  auto grads = [&] {
    std::vector<float> g(4);
    for (auto& x : g) x = nd(gen);
    return g;
  };
  for (int i = 0; i < 5; ++i) a.step(pa, grads());
  std::stringstream ss;
  a.save_state(ss);
  b.load_state(ss);
  std::vector<float> pb = pa;
  for (int i = 0; i < 5; ++i) {
    const auto g = grads();
    a.step(pa, g);
    b.step(pb, g);
  }
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(a.steps(), b.steps());
}

TEST(OptimizerState, TruncatedCorruptedAndMismatchedStatesAreErrors) {
  Adam a(8, AdamConfig{});
  std::vector<float> p(8, 1.f), g(8, 0.5f);
  a.step(p, g);
  std::stringstream ss;
  a.save_state(ss);
  const std::string blob = ss.str();
  auto load = [](Optimizer& o, const std::string& bytes) {
    std::stringstream in(bytes);
    try {
      o.load_state(in);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  Adam b(8, AdamConfig{});
  EXPECT_NE(load(b, blob.substr(0, blob.size() - 20)).find("truncated"), std::string::npos);
  std::string corrupt = blob;
  corrupt[corrupt.size() - 12] ^= 0x40;
  EXPECT_NE(load(b, corrupt).find("checksum"), std::string::npos);
  Adam wrong(9, AdamConfig{});
  EXPECT_NE(load(wrong, blob).find("holds 8 parameters"), std::string::npos);
  EXPECT_NE(load(b, "garbage").find("bad header"), std::string::npos);
  EXPECT_EQ(load(b, blob), "loaded");
}
