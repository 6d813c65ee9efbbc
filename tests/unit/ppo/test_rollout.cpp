// Collecting a rollout in two lanes (each thread running the policy on its half of the envs and
// stepping them) collects what one thread collects running the policy on the same halves, bit for
// bit: the rollout, the ended episodes, the random stream and the envs' state; and the halves
// compute the policy that one batch computes, up to rounding.
#include <cmath>
#include <cstring>
#include <sstream>

#include <gtest/gtest.h>
#include <omp.h>

#include "ppo/actor_critic.h"
#include "ppo/nn/threads.h"
#include "ppo/rollout.h"
#include "ppo/trainer.h"

using namespace kerb::ppo;

namespace {

std::string envs_state(RolloutCollector& c) {
  std::ostringstream s;
  c.save_envs(s);
  c.save_reward_scaling(s);
  return s.str();
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_same(const Rollout& a, const Rollout& b) {
  EXPECT_TRUE(same_bytes(a.obs, b.obs));
  EXPECT_TRUE(same_bytes(a.actions, b.actions));
  EXPECT_TRUE(same_bytes(a.logp, b.logp));
  EXPECT_TRUE(same_bytes(a.values, b.values));
  EXPECT_TRUE(same_bytes(a.rewards, b.rewards));
  EXPECT_TRUE(same_bytes(a.final_values, b.final_values));
  EXPECT_TRUE(same_bytes(a.terminated, b.terminated));
  EXPECT_TRUE(same_bytes(a.truncated, b.truncated));
  EXPECT_TRUE(same_bytes(a.last_values, b.last_values));
  ASSERT_EQ(a.features.rows(), b.features.rows());
  if (a.features.size() > 0) {
    EXPECT_EQ(std::memcmp(a.features.data(), b.features.data(), sizeof(float) * a.features.size()), 0);
  }
}

// Two rollouts in a row by each path, from the same start; returns how many steps were time-limited.
int compare_paths(const PpoConfig& cfg, bool with_features) {
  kerb::nn::set_compute_threads(cfg.threads);
  omp_set_max_active_levels(1);  // as the trainer runs: inside a lane, layers run on its thread
  RolloutCollector one(cfg), two(cfg);
  one.reset(cfg.seed), two.reset(cfg.seed);
  ActorCritic model(one.spec(), cfg), replica(one.spec(), cfg);
  EXPECT_TRUE(two.lanes_possible(model));
  const int aw = model.head().action_width();
  Rollout ra(cfg.rollout_steps, cfg.num_envs, one.spec().obs_bytes(), aw);
  Rollout rb(cfg.rollout_steps, cfg.num_envs, one.spec().obs_bytes(), aw);
  if (with_features) {
    const auto width = model.policy_trunk().output_shape().size();
    ra.features.resize(ra.size(), width);
    rb.features.resize(rb.size(), width);
  }
  SamplingRng ga(7), gb(7);
  long sa = 0, sb = 0;
  int truncated = 0;
  for (int k = 0; k < 2; ++k) {
    std::vector<FinishedEpisode> ea, eb;
    one.collect(model, ga, ra, sa, ea, RolloutCollector::Batches::kHalves);
    two.collect(model, gb, rb, sb, eb, RolloutCollector::Batches::kLanes, &replica);
    expect_same(ra, rb);
    EXPECT_EQ(sa, sb);
    EXPECT_EQ(ga.save(), gb.save());
    EXPECT_EQ(envs_state(one), envs_state(two));
    EXPECT_EQ(ea.size(), eb.size());
    for (std::size_t j = 0; j < std::min(ea.size(), eb.size()); ++j) {
      EXPECT_EQ(ea[j].step, eb[j].step);
      EXPECT_EQ(ea[j].env, eb[j].env);
      EXPECT_EQ(ea[j].ret, eb[j].ret);
      EXPECT_EQ(ea[j].length, eb[j].length);
    }
    for (unsigned char f : rb.truncated) truncated += f;
    // The next rollout starts from the same policy changed the same way.
    for (float& w : model.params()) w *= 0.999f;
  }
  // One batch over every env: the first step's policy agrees to rounding.
  RolloutCollector whole(cfg);
  whole.reset(cfg.seed);
  SamplingRng gc(7);
  Rollout rc(cfg.rollout_steps, cfg.num_envs, one.spec().obs_bytes(), aw);
  long sc = 0;
  std::vector<FinishedEpisode> ec;
  ActorCritic fresh(one.spec(), cfg);
  whole.collect(fresh, gc, rc, sc, ec);
  RolloutCollector halves(cfg);
  halves.reset(cfg.seed);
  SamplingRng gd(7);
  long sd = 0;
  halves.collect(fresh, gd, rb, sd, ec, RolloutCollector::Batches::kHalves);
  for (int k = 0; k < cfg.num_envs * aw; ++k) EXPECT_NEAR(rc.actions[k], rb.actions[k], 1e-4) << k;
  for (int i = 0; i < cfg.num_envs; ++i) EXPECT_NEAR(rc.values[i], rb.values[i], 1e-4 * (1 + std::abs(rc.values[i]))) << i;
  return truncated;
}

}  // namespace

TEST(PolicyHead, DrawsThenSampleFromThemIsSample) {
  kerb::env::EnvSpec cont;
  cont.name = "test";
  cont.action_dim = 3;
  cont.action_low = {-1, 0, 0};
  cont.action_high = {1, 1, 1};
  const float row[3] = {0.3f, -1.2f, 2.0f}, log_std[3] = {-0.5f, -1.0f, 0.2f};
  for (const char* d : {"gaussian", "tanh_gaussian"}) {
    const PolicyHead head(cont, d);
    ASSERT_EQ(head.noise_width(), 3);
    SamplingRng a(11), b(11);
    for (int k = 0; k < 5; ++k) {  // odd counts too: the normal distribution caches its second draw
      float ua[3], ub[3];
      double z[3];
      head.sample(row, log_std, a, ua);
      head.draw_noise(b, z);
      head.sample_from_noise(row, log_std, z, ub);
      EXPECT_EQ(std::memcmp(ua, ub, sizeof ua), 0) << d << " " << k;
    }
    EXPECT_EQ(a.save(), b.save()) << d;
  }
  kerb::env::EnvSpec disc;
  disc.name = "test";
  disc.num_actions = 5;
  const PolicyHead cat(disc, "gaussian");
  ASSERT_EQ(cat.noise_width(), 1);
  const float logits[5] = {0.1f, 1.5f, -0.3f, 0.9f, 0.0f};
  SamplingRng a(3), b(3);
  int seen[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 200; ++k) {
    float ua, ub;
    double z;
    cat.sample(logits, nullptr, a, &ua);
    cat.draw_noise(b, &z);
    cat.sample_from_noise(logits, nullptr, &z, &ub);
    ASSERT_EQ(ua, ub) << k;
    ++seen[static_cast<int>(ua)];
  }
  for (int n : seen) EXPECT_GT(n, 0);  // every action drawn: the draws are used, not a constant
  const PolicyHead beta(cont, "beta");
  EXPECT_EQ(beta.noise_width(), 0);
  double z[3];
  EXPECT_THROW(beta.draw_noise(a, z), std::logic_error);
}

TEST(Rollout, LanesEqualTheHalvesOnOneThreadOnPendulumAcrossTimeLimits) {
  PpoConfig c = defaults_for("pendulum");
  c.norm_obs = false;
  c.num_envs = 5;  // an odd count: the second lane has one env more
  c.rollout_steps = 130;  // two rollouts cross Pendulum's 200-step limit
  c.threads = 2;
  EXPECT_EQ(compare_paths(c, false), 5);
}

TEST(Rollout, LanesEqualTheHalvesOnOneThreadOnCarRacingPixels) {
  PpoConfig c = defaults_for("carracing");  // the main job's network: oneDNN's convolutions
  c.num_envs = 4;
  c.rollout_steps = 6;
  c.threads = 2;
  compare_paths(c, true);
  PpoConfig d = defaults_for("carracing", false);  // the categorical head's uniform draws
  d.num_envs = 4;
  d.rollout_steps = 6;
  d.threads = 2;
  compare_paths(d, true);
}

TEST(Rollout, LanesAreNotUsedWhereTheOrderOfEnvsMatters) {
  PpoConfig c = defaults_for("pendulum");
  c.threads = 2;
  c.num_envs = 4;
  c.norm_obs = true;  // the normaliser counts observations env by env
  RolloutCollector norm(c);
  ActorCritic model(norm.spec(), c);
  EXPECT_FALSE(norm.lanes_possible(model));
  c.norm_obs = false;
  c.threads = 1;
  EXPECT_FALSE(RolloutCollector(c).lanes_possible(model));
  c.threads = 2;
  EXPECT_TRUE(RolloutCollector(c).lanes_possible(model));
  c.distribution = "beta";  // its draws depend on its output
  const RolloutCollector beta(c);
  EXPECT_FALSE(beta.lanes_possible(ActorCritic(beta.spec(), c)));
}
