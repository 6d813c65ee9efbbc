// PPO's loss: its gradient is zero where the clip is active, its derivatives in the network's
// outputs match finite differences in double precision for every head (with the harness and the
// tolerance the layers are checked at), and the whole loss's gradient through the actor-critic
// matches float finite differences.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "env/pendulum/pendulum.h"
#include "ppo/actor_critic.h"
#include "ppo/loss.h"
#include "../nn/gradient_check.h"
#include "action_spec.h"

using namespace kerb::ppo;

namespace {

struct Batch {
  std::vector<float> obs, act, logp, adv, ret, val;
  Minibatch mb(int n) {
    return {n, reinterpret_cast<const std::uint8_t*>(obs.data()), act.data(), logp.data(), adv.data(), ret.data(),
            val.data()};
  }
};

PpoConfig small_cfg(bool shared) {
  PpoConfig c = defaults_for("pendulum");
  c.mlp_hidden = {8, 8};
  c.shared_trunk = shared;
  c.seed = 3;
  return c;
}

// A batch whose old log-probs sit `offset` away from the current policy's.
Batch make_batch(ActorCritic& m, int n, double offset, std::uint64_t seed) {
  std::mt19937 gen(static_cast<unsigned>(seed));
  std::normal_distribution<float> nd;
  Batch b;
  b.obs.resize(3 * n);
  for (auto& x : b.obs) x = nd(gen);
  b.act.resize(n);
  b.adv.resize(n);
  b.ret.resize(n);
  b.val.resize(n);
  b.logp.resize(n);
  m.load_obs(reinterpret_cast<const std::uint8_t*>(b.obs.data()), n);
  m.forward(false);
  for (int i = 0; i < n; ++i) {
    b.act[i] = m.policy_out()(i, 0) + 0.5f * nd(gen);
    b.logp[i] = static_cast<float>(m.head().log_prob(m.policy_out().row(i).data(), m.log_std().data(), &b.act[i]) + offset);
    b.adv[i] = nd(gen);
    b.val[i] = m.values()(i, 0) + 0.01f * nd(gen);
    b.ret[i] = b.val[i] + nd(gen);
  }
  return b;
}

}  // namespace

TEST(PpoLoss, GradientIsZeroWhereTheClipIsActive) {
  kerb::env::Pendulum p;
  PpoConfig cfg = small_cfg(false);
  ActorCritic m(p.spec(), cfg);
  // old log p far below the new one: ratio = e^1 > 1 + clip. With A > 0 the clipped term is the
  // minimum, so the policy gets no gradient; with A < 0 the unclipped term is, and it does.
  Batch b = make_batch(m, 16, -1.0, 1);
  for (auto& a : b.adv) a = std::abs(a) + 0.1f;
  LossConfig lc{0.2, 0.0, 0.0, false};  // no value or entropy terms
  m.zero_grad();
  const LossStats s = ppo_loss(m, b.mb(16), lc, true);
  EXPECT_NEAR(s.clip_frac, 1.0, 1e-12);
  double gsum = 0;
  for (float g : m.grads()) gsum += std::abs(g);
  EXPECT_EQ(gsum, 0.0);
  for (auto& a : b.adv) a = -a;
  m.zero_grad();
  ppo_loss(m, b.mb(16), lc, true);
  gsum = 0;
  for (float g : m.grads()) gsum += std::abs(g);
  EXPECT_GT(gsum, 1e-3);
}

namespace {

// The derivatives of head_loss<double> in the policy rows, the values and the log std against
// central differences, on a minibatch where some ratios sit outside the clip range, some values
// outside the value clip, and the entropy bonus is on.
kerb::test::GradCheck check_head_loss(const PolicyHead& head, bool clip_value, std::uint64_t seed) {
  const int B = 24, A = head.dim(), aw = head.action_width();
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> nd;
  std::vector<double> pi(static_cast<std::size_t>(B) * A), v(B), log_std(head.log_std_size());
  for (double& x : pi) x = nd(gen);
  for (double& x : v) x = nd(gen);
  for (double& x : log_std) x = -0.5 + 0.3 * nd(gen);
  std::vector<float> act(static_cast<std::size_t>(B) * aw), logp(B), adv(B), ret(B), old_v(B);
  for (int b = 0; b < B; ++b) {
    for (int j = 0; j < aw; ++j)
      act[b * aw + j] = head.discrete()                     ? static_cast<float>(gen() % A)
                        : head.kind() == PolicyKind::kBeta ? static_cast<float>(0.05 + 0.9 * (gen() % 1000) / 1000.0)
                                                           : static_cast<float>(pi[b * A + j] + 0.7 * nd(gen));
    // Old log-probs up to +-0.5 away from the current ones: ratios from e^-0.5 to e^0.5 straddle the clip.
    logp[b] = static_cast<float>(head.log_prob(pi.data() + b * A, log_std.data(), act.data() + b * aw) + 0.5 * nd(gen));
    adv[b] = static_cast<float>(nd(gen));
    old_v[b] = static_cast<float>(v[b] + 0.4 * nd(gen));  // |V - V_old| beyond 0.2 for many samples
    ret[b] = static_cast<float>(v[b] + nd(gen));
  }
  const Minibatch mb{B, nullptr, act.data(), logp.data(), adv.data(), ret.data(), old_v.data()};
  const LossConfig lc{0.2, 0.5, 0.05, clip_value};
  const double inv_b = 1.0 / B;
  std::vector<double> dpi(pi.size()), dv(B), dls(log_std.size(), 0.0);
  head_loss<double>(head, pi.data(), v.data(), log_std.data(), mb, lc, inv_b, 1.0, dpi.data(), dv.data(), dls.data());
  auto loss = [&] {
    return head_loss<double>(head, pi.data(), v.data(), log_std.data(), mb, lc, inv_b, 1.0, nullptr, nullptr, nullptr).loss;
  };
  kerb::test::FiniteDifferences fd(true);  // the clips and the min are kinks
  for (std::size_t i = 0; i < pi.size(); ++i) fd.compare(dpi[i], pi[i], loss);
  for (std::size_t i = 0; i < v.size(); ++i) fd.compare(dv[i], v[i], loss);
  for (std::size_t i = 0; i < log_std.size(); ++i) fd.compare(dls[i], log_std[i], loss);
  return fd.result();
}

}  // namespace

TEST(PpoLoss, HeadGradientsMatchFiniteDifferencesInDouble) {
  const PolicyHead heads[] = {PolicyHead(kerb::test::action_spec(0, 5), "gaussian"), PolicyHead(kerb::test::action_spec(3, 0), "gaussian"),
                              PolicyHead(kerb::test::action_spec(2, 0), "tanh_gaussian"), PolicyHead(kerb::test::action_spec(3, 0), "beta")};
  for (const PolicyHead& head : heads) {
    for (bool clip_value : {true, false}) {
      const kerb::test::GradCheck r = check_head_loss(head, clip_value, 7 + head.dim());
      const int total = 24 * head.dim() + 24 + head.log_std_size();
      EXPECT_LT(r.max_rel_error, 1e-5) << "head dim " << head.dim() << " clip_value " << clip_value;
      EXPECT_GT(r.checked, total * 3 / 4) << "head dim " << head.dim() << " skipped " << r.skipped;
    }
  }
}

TEST(PpoLoss, WholeLossGradientMatchesFiniteDifferences) {
  for (bool shared : {false, true}) {
    kerb::env::Pendulum p;
    PpoConfig cfg = small_cfg(shared);
    ActorCritic m(p.spec(), cfg);
    Batch b = make_batch(m, 12, 0.05, 2);
    const LossConfig lc{0.2, 0.5, 0.01, true};
    m.zero_grad();
    ppo_loss(m, b.mb(12), lc, true);
    const std::vector<float> g(m.grads().begin(), m.grads().end());
    auto params = m.params();
    int checked = 0;
    double worst = 0;
    for (std::size_t i = 0; i < params.size(); ++i) {
      const float keep = params[i], h = 1e-2f;
      params[i] = keep + h;
      const double up = ppo_loss(m, b.mb(12), lc, false).loss;
      params[i] = keep - h;
      const double down = ppo_loss(m, b.mb(12), lc, false).loss;
      params[i] = keep;
      const double fd = (up - down) / (2 * h);
      if (std::abs(fd) + std::abs(g[i]) < 1e-3) continue;  // too small for float differences
      worst = std::max(worst, std::abs(fd - g[i]) / (std::abs(fd) + std::abs(g[i])));
      ++checked;
    }
    EXPECT_GT(checked, 20) << "shared " << shared;
    EXPECT_LT(worst, 3e-2) << "shared " << shared;  // float forward, h = 1e-2: O(h^2) + rounding
  }
}

// The data-parallel path: a minibatch split in parts, each part's loss taken over the whole
// minibatch's size, gives the whole minibatch's loss, statistics and gradient once the parts are
// summed (up to the float rounding of the forward pass at another batch size), with the entropy
// bonus on the log std counted once.
TEST(PpoLoss, PartsOfAMinibatchSumToTheWhole) {
  kerb::env::Pendulum p;
  PpoConfig cfg = small_cfg(false);
  ActorCritic m(p.spec(), cfg);
  Batch b = make_batch(m, 13, 0.1, 4);
  const LossConfig lc{0.2, 0.5, 0.01, true};
  m.zero_grad();
  const LossStats whole = ppo_loss(m, b.mb(13), lc, true);
  const std::vector<float> g_whole(m.grads().begin(), m.grads().end());
  m.zero_grad();
  const Minibatch all = b.mb(13);
  LossStats sum = ppo_loss(m, slice(all, 0, 6, 3 * sizeof(float), 1), lc, true, 13);
  sum += ppo_loss(m, slice(all, 6, 7, 3 * sizeof(float), 1), lc, true, 13);
  EXPECT_NEAR(sum.loss, whole.loss, 1e-6);
  EXPECT_NEAR(sum.policy_loss, whole.policy_loss, 1e-6);
  EXPECT_NEAR(sum.value_loss, whole.value_loss, 1e-6);
  EXPECT_NEAR(sum.entropy, whole.entropy, 1e-6);
  EXPECT_NEAR(sum.approx_kl, whole.approx_kl, 1e-6);
  EXPECT_NEAR(sum.clip_frac, whole.clip_frac, 1e-6);
  double scale = 0;
  for (float g : g_whole) scale = std::max(scale, double(std::abs(g)));
  ASSERT_GT(scale, 1e-3);
  for (std::size_t i = 0; i < g_whole.size(); ++i) ASSERT_NEAR(m.grads()[i], g_whole[i], 1e-5 * scale) << "parameter " << i;
}
