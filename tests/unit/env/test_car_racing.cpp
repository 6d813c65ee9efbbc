// CarRacing-v3 semantics against Gymnasium's scripted runs for seed 0, plus the rules that the
// scripts do not reach: whole-lap reward accounting, the time limit, discrete actions, bad input.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "env/carracing/car_racing.h"
#include "env/carracing/pure_pursuit.h"
#include "vectors.h"

using namespace kerb::env;
using kerb::test::script_actions;
using kerb::test::vectors_json;

namespace {

struct Deviation {
  double max_pos = 0;
  int first_reward_mismatch = -1, first_tiles_mismatch = -1;
};

// Replays a run's actions from reset(seed 0) and compares every step with the reference.
Deviation replay(CarRacing& env, const nlohmann::json& run, int exact_until, double exact_tol, bool discrete = false) {
  env.reset(0);
  Deviation d;
  const auto actions = discrete ? std::vector<Action>{} : script_actions(run);
  const auto& steps = run["steps"];
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const StepResult r = discrete ? env.step(steps[i]["action"].get<int>()) : env.step(actions[i]);
    const auto& s = steps[i];
    const b2Vec2 p = env.car().hull()->GetPosition();
    const double dp = std::hypot(p.x - s["hull_pos"][0].get<double>(), p.y - s["hull_pos"][1].get<double>());
    d.max_pos = std::max(d.max_pos, dp);
    if (static_cast<int>(i) < exact_until) {
      EXPECT_LT(dp, exact_tol) << "step " << i;
    }
    if (d.first_reward_mismatch < 0 && std::abs(r.reward - s["reward"].get<double>()) > 1e-9)
      d.first_reward_mismatch = static_cast<int>(i);
    if (d.first_tiles_mismatch < 0 && r.info.tiles_visited != s["tile_visited_count"].get<int>())
      d.first_tiles_mismatch = static_cast<int>(i);
    EXPECT_EQ(r.terminated, s["terminated"].get<bool>()) << "step " << i;
    EXPECT_EQ(r.truncated, s["truncated"].get<bool>()) << "step " << i;
  }
  return d;
}

}  // namespace

TEST(CarRacing, ResetMatchesGymnasium) {
  const auto& j = vectors_json("track_seed0.json");
  CarRacing env;
  const cv::Mat& obs = env.reset(0);
  EXPECT_EQ(obs.rows, 96);
  EXPECT_EQ(obs.cols, 96);
  EXPECT_EQ(obs.type(), CV_8UC3);
  const auto& st = j["state_after_reset"];
  const b2Body* hull = env.car().hull();
  EXPECT_NEAR(hull->GetPosition().x, st["hull_pos"][0].get<double>(), 1e-5);
  EXPECT_NEAR(hull->GetPosition().y, st["hull_pos"][1].get<double>(), 1e-5);
  EXPECT_NEAR(hull->GetAngle(), st["hull_angle"].get<double>(), 1e-6);
  // The reset step already touches tiles 0 and 1 (the first-step reward quirk).
  EXPECT_DOUBLE_EQ(env.reward_internal(), j["reward_internal_after_reset"].get<double>());
  EXPECT_EQ(env.tile_visited_count(), 2);
  EXPECT_DOUBLE_EQ(env.time(), 0.02);
}

TEST(CarRacing, ScriptAStraightPartIsExactAndRewardsAgreeThroughout) {
  // 60 steps of full gas, then +-0.5 steering: positions match to the micrometre until the front
  // wheels reach Box2D's joint limit (~step 66); Box2D 2.4's limit solver then drifts from 2.3's.
  // Measured drift by step 259: 0.59 m (tolerance 1.0 m). Rewards and tile counts stay equal.
  const auto& run = vectors_json("run_seed0_scriptA.json");
  CarRacing env;
  const Deviation d = replay(env, run, 66, 1e-3);
  EXPECT_LT(d.max_pos, 1.0);
  EXPECT_EQ(d.first_reward_mismatch, -1);
  EXPECT_EQ(d.first_tiles_mismatch, -1);
}

TEST(CarRacing, ScriptDLeavesThePlayfieldOnTheSameStep) {
  const auto& run = vectors_json("run_seed0_scriptD.json");
  CarRacing env;
  const Deviation d = replay(env, run, static_cast<int>(run["steps"].size()), 1e-3);  // measured 2e-5
  EXPECT_EQ(d.first_reward_mismatch, -1);
  EXPECT_EQ(d.first_tiles_mismatch, -1);
  const auto& last = run["steps"].back();
  EXPECT_EQ(run["steps"].size(), 310u);
  EXPECT_TRUE(last["terminated"].get<bool>());
  EXPECT_EQ(last["reward"].get<double>(), -100.0);
}

TEST(CarRacing, ScriptBDiscreteMatches) {
  CarRacingConfig cfg;
  cfg.continuous = false;
  CarRacing env(cfg);
  const auto& run = vectors_json("run_seed0_scriptB_discrete.json");
  const Deviation d = replay(env, run, static_cast<int>(run["steps"].size()), 0.05, true);  // measured 0.010
  EXPECT_EQ(d.first_reward_mismatch, -1);
  EXPECT_EQ(d.first_tiles_mismatch, -1);
}

TEST(CarRacing, TimeLimitTruncatesAtTheThousandthStep) {
  const auto& ref = vectors_json("do_nothing_seed0.json");
  CarRacing env;
  env.reset(0);
  double total = 0;
  for (int i = 0; i < 1000; ++i) {
    const StepResult r = env.step(Action{});
    total += r.reward;
    ASSERT_FALSE(r.terminated);
    ASSERT_EQ(r.truncated, i == 999) << "step " << i;
  }
  EXPECT_NEAR(total, ref["total_reward_until_first_end"].get<double>(), 1e-9);
}

TEST(CarRacing, AFullLapPaysExactlyOneThousand) {
  // The pure-pursuit driver laps the track with the time limit off; every tile pays 1000/N once,
  // so the return is 1000 - 0.1 T, and the episode ends with lap_finished when all tiles are visited.
  CarRacingConfig cfg;
  cfg.max_episode_steps = 0;
  cfg.render_observation = false;
  for (std::uint64_t seed : {0u, 1u}) {
    CarRacing env(cfg);
    env.reset(seed);
    double total = 0;
    int steps = 0;
    StepResult r;
    while (steps < 5000) {
      r = env.step(pure_pursuit_action(env));
      total += r.reward;
      ++steps;
      if (r.terminated) break;
    }
    ASSERT_TRUE(r.terminated) << "seed " << seed << ": the lap did not finish in 5000 steps";
    ASSERT_TRUE(r.info.lap_finished.has_value());
    EXPECT_TRUE(*r.info.lap_finished);
    EXPECT_EQ(env.tile_visited_count(), static_cast<int>(env.track().size()));
    EXPECT_NEAR(total, 1000.0 - 0.1 * steps, 1e-6) << "seed " << seed;
  }
}

TEST(CarRacing, DiscreteActionsEqualTheirContinuousEquivalents) {
  CarRacingConfig dc;
  dc.continuous = false;
  CarRacing d(dc), c;
  d.reset(4);
  c.reset(4);
  for (int i = 0; i < 200; ++i) {
    const int a = (i / 7) % 5;
    d.step(a);
    c.step(discrete_to_continuous(a));
  }
  EXPECT_EQ(d.car().hull()->GetPosition().x, c.car().hull()->GetPosition().x);
  EXPECT_EQ(d.car().hull()->GetAngle(), c.car().hull()->GetAngle());
  EXPECT_EQ(d.reward_internal(), c.reward_internal());
  EXPECT_EQ(cv::norm(d.observation(), c.observation(), cv::NORM_L1), 0.0);
  // The table of spec §1.
  EXPECT_EQ(discrete_to_continuous(1).steer, 0.6);
  EXPECT_EQ(discrete_to_continuous(2).steer, -0.6);
  EXPECT_EQ(discrete_to_continuous(3).gas, 0.2);
  EXPECT_EQ(discrete_to_continuous(4).brake, 0.8);
}

TEST(CarRacing, SameSeedSameEverythingDifferentSeedDiffers) {
  CarRacing a, b;
  a.reset(11);
  b.reset(11);
  for (int i = 0; i < 120; ++i) {
    const Action act{std::sin(i * 0.1), 0.5, 0.0};
    const StepResult ra = a.step(act), rb = b.step(act);
    ASSERT_EQ(ra.reward, rb.reward);
  }
  EXPECT_EQ(cv::norm(a.observation(), b.observation(), cv::NORM_L1), 0.0);
  EXPECT_EQ(a.car().hull()->GetPosition().y, b.car().hull()->GetPosition().y);
  b.reset(12);
  a.reset(11);
  EXPECT_GT(cv::norm(a.observation(), b.observation(), cv::NORM_L1), 0.0);
  // A reset with the same seed after an episode gives the same start again.
  CarRacing fresh;
  fresh.reset(11);
  EXPECT_EQ(cv::norm(a.observation(), fresh.observation(), cv::NORM_L1), 0.0);
}

TEST(CarRacing, BadInputIsAClearError) {
  CarRacing env;
  EXPECT_THROW(env.step(Action{}), std::logic_error);  // before reset
  env.reset(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    env.step(Action{0, nan, 0});
    FAIL() << "a NaN action was stepped";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action.gas is NaN"), std::string::npos) << e.what();
  }
  EXPECT_THROW(env.step(Action{std::numeric_limits<double>::infinity(), 0, 0}), std::invalid_argument);
  EXPECT_THROW(env.step(2), std::invalid_argument);  // discrete action on a continuous env
  CarRacingConfig dc;
  dc.continuous = false;
  CarRacing d(dc);
  d.reset(0);
  EXPECT_THROW(d.step(5), std::invalid_argument);
  EXPECT_THROW(d.step(-1), std::invalid_argument);
  CarRacingConfig bad;
  bad.lap_complete_percent = 1.5;
  EXPECT_THROW(CarRacing{bad}, std::invalid_argument);
}

TEST(CarRacing, DomainRandomizeDrawsNumpysColoursBeforeTheTrack) {
  CarRacingConfig cfg;
  cfg.domain_randomize = true;
  CarRacing env(cfg);
  env.reset(0);
  NumpyRng rng(0);
  const Rgb road{rng.uniform(0, 210), rng.uniform(0, 210), rng.uniform(0, 210)};
  Rgb bg{rng.uniform(0, 210), rng.uniform(0, 210), rng.uniform(0, 210)};
  const std::int64_t idx = rng.integers(3);
  EXPECT_EQ(env.road_color().r, road.r);
  EXPECT_EQ(env.road_color().b, road.b);
  EXPECT_EQ(env.bg_color().g, bg.g);
  Rgb grass = bg;
  (idx == 0 ? grass.r : idx == 1 ? grass.g : grass.b) += 20;
  EXPECT_EQ(env.grass_color().r, grass.r);
  EXPECT_EQ(env.grass_color().g, grass.g);
  EXPECT_EQ(env.grass_color().b, grass.b);
  const Track t = generate_track(rng);  // the track comes from the stream after the colour draws
  EXPECT_EQ(env.track().size(), t.size());
  EXPECT_EQ(env.track().points[0].x, t.points[0].x);
  // randomize=false keeps the colours.
  env.reset(5, ResetOptions{false});
  EXPECT_EQ(env.road_color().r, road.r);
}

TEST(CarRacing, CustomTrackIsRaced) {
  NumpyRng rng(0);
  const Track t0 = generate_track(rng);
  CarRacing env, ref;
  env.set_custom_track(track_from_json(track_to_json(t0)));
  env.reset(123);
  ref.reset(0);
  EXPECT_EQ(env.track().size(), 319u);
  EXPECT_EQ(cv::norm(env.observation(), ref.observation(), cv::NORM_L1), 0.0);
}

TEST(CarRacing, InfoReportsGrassAndSpeed) {
  CarRacing env;
  env.reset(0);
  StepResult r = env.step(Action{0, 1, 0});
  EXPECT_FALSE(r.info.on_grass);
  EXPECT_GT(r.info.speed, 0.0);
  EXPECT_FALSE(r.info.lap_finished.has_value());
  // Full right lock at speed leaves the road within a couple of seconds.
  bool grass = false;
  for (int i = 0; i < 150 && !grass; ++i) grass = env.step(Action{1, 1, 0}).info.on_grass;
  EXPECT_TRUE(grass);
}
