// Kerb's locomotion tasks against what Gymnasium's own v4 code produced on this MuJoCo 2.2.2
// (tests/data/mujoco-vectors): every number is compared for equality, bit for bit.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "env/core/vector_env.h"
#include "env/mujoco/locomotion.h"
#include "env/mujoco/locomotion_env.h"
#include "env/mujoco/offscreen.h"
#include "mujoco_vectors.h"

namespace ke = kerb::env;
namespace kt = kerb::test;

namespace {

// Index of the first entry that differs (or the shorter size), -1 when equal.
long first_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return static_cast<long>(std::min(a.size(), b.size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return static_cast<long>(i);
  return -1;
}

// One step against Gymnasium's: obs, reward, the flags, and whichever info terms the reference
// holds (the scripted runs keep them beside the step, the seeded ones in Gymnasium's info dict).
void expect_step(const ke::Locomotion& env, const ke::LocomotionStep& r, const nlohmann::json& s,
                 const nlohmann::json& info) {
  const int step = s["t"].get<int>();
  ASSERT_EQ(first_difference(env.observation(), kt::doubles(s["obs"])), -1) << "obs at step " << step;
  ASSERT_EQ(r.reward, s["reward"].get<double>()) << "step " << step;
  ASSERT_EQ(r.terminated, s["terminated"].get<bool>()) << "step " << step;
  ASSERT_EQ(r.truncated, s["truncated"].get<bool>()) << "step " << step;
  const std::pair<const char*, double> terms[] = {
      {"x_position", r.info.x_position}, {"x_velocity", r.info.x_velocity},   {"y_position", r.info.y_position},
      {"y_velocity", r.info.y_velocity}, {"reward_forward", r.info.reward_forward}, {"reward_run", r.info.reward_forward},
      {"reward_ctrl", r.info.reward_ctrl}, {"reward_survive", r.info.reward_survive}};
  for (const auto& [key, value] : terms) {
    if (info.contains(key)) {
      ASSERT_EQ(value, info[key].get<double>()) << key << " at step " << step;
    }
  }
}

ke::LocomotionConfig noiseless(ke::LocomotionTask task) {
  auto cfg = ke::LocomotionConfig::defaults(task);
  cfg.reset_noise_scale = 0;
  return cfg;
}

}  // namespace

TEST(Locomotion, ModelsHaveGymnasiumsSizes) {
  for (const auto& t : kt::all_tasks()) {
    ke::Locomotion env(ke::LocomotionConfig::defaults(t.task));
    const auto& ref = kt::json_file(t.stem + "_v4_script_reset.json");
    SCOPED_TRACE(t.stem);
    EXPECT_EQ(env.model()->nq, ref["nq"].get<int>());
    EXPECT_EQ(env.model()->nv, ref["nv"].get<int>());
    EXPECT_EQ(env.model()->nu, ref["nu"].get<int>());
    EXPECT_EQ(env.model()->nbody, ref["nbody"].get<int>());
    EXPECT_EQ(env.obs_size(), ref["obs_size"].get<int>());
    EXPECT_EQ(env.frame_skip(), ref["frame_skip"].get<int>());
    EXPECT_EQ(env.model()->opt.timestep, ref["timestep"].get<double>());
    EXPECT_EQ(env.dt(), ref["dt"].get<double>());
    EXPECT_EQ(first_difference(std::vector<double>(env.model()->qpos0, env.model()->qpos0 + env.model()->nq),
                               kt::doubles(ref["init_qpos"])), -1);
    for (int i = 0; i < env.action_size(); ++i) {
      EXPECT_EQ(env.action_low(i), -1.0);
      EXPECT_EQ(env.action_high(i), 1.0);
    }
  }
}

// The scripted runs with no reset noise: the whole trajectory, every info term, the step that ends it.
TEST(Locomotion, ScriptedRunsAreGymnasiumsBitForBit) {
  for (const auto& t : kt::all_tasks()) {
    SCOPED_TRACE(t.stem);
    ke::Locomotion env(noiseless(t.task));
    const auto& ref_reset = kt::json_file(t.stem + "_v4_script_reset.json");
    EXPECT_EQ(first_difference(env.reset(0), kt::doubles(ref_reset["reset_obs"])), -1);
    const auto& steps = kt::jsonl(t.stem + "_v4_script.jsonl");
    ASSERT_FALSE(steps.empty());
    std::size_t n = 0;
    for (const auto& s : steps) {
      const auto action = kt::doubles(s["action"]);
      const ke::LocomotionStep r = env.step(action.data());
      expect_step(env, r, s, s);
      if (HasFatalFailure()) return;
      if (s.contains("qpos_x")) {
        ASSERT_EQ(env.data()->qpos[0], s["qpos_x"].get<double>()) << "step " << s["t"];
        ASSERT_EQ(env.data()->qpos[1], s["qpos_y"].get<double>()) << "step " << s["t"];
      }
      ++n;
      if (r.terminated || r.truncated) break;
    }
    EXPECT_EQ(n, steps.size()) << "the run ended on another step than Gymnasium's";
  }
}

// Seeds 0-9: Gymnasium's reset noise from numpy's stream, the state after reset, the first steps,
// and (seed 0) a second reset that keeps drawing from the same generator.
TEST(Locomotion, SeededResetsAndStepsAreGymnasiumsBitForBit) {
  for (const auto& t : kt::all_tasks()) {
    SCOPED_TRACE(t.stem);
    const auto& runs = kt::jsonl(t.stem + "_v4_seeded.jsonl");
    ASSERT_EQ(runs.size(), 10u);
    for (const auto& run : runs) {
      const auto seed = run["seed"].get<std::uint64_t>();
      SCOPED_TRACE("seed " + std::to_string(seed));
      ke::Locomotion env(ke::LocomotionConfig::defaults(t.task));
      ASSERT_EQ(env.config().reset_noise_scale, run["reset_noise_scale"].get<double>());
      EXPECT_EQ(first_difference(env.reset(seed), kt::doubles(run["reset_obs"])), -1);
      const mjData* d = env.data();
      EXPECT_EQ(first_difference(std::vector<double>(d->qpos, d->qpos + env.model()->nq), kt::doubles(run["reset_qpos"])), -1);
      EXPECT_EQ(first_difference(std::vector<double>(d->qvel, d->qvel + env.model()->nv), kt::doubles(run["reset_qvel"])), -1);
      int n = 0;
      for (const auto& s : run["steps"]) {
        const auto action = kt::doubles(s["action"]);
        const ke::LocomotionStep r = env.step(action.data());
        expect_step(env, r, s, s["info"]);
        if (HasFatalFailure()) return;
        ++n;
        if (r.terminated || r.truncated) break;
      }
      EXPECT_EQ(n, run["n_steps"].get<int>());
      if (run.contains("second_reset_obs")) {
        EXPECT_EQ(first_difference(env.reset(), kt::doubles(run["second_reset_obs"])), -1);
        EXPECT_EQ(first_difference(std::vector<double>(d->qvel, d->qvel + env.model()->nv), kt::doubles(run["second_reset_qvel"])), -1);
      }
    }
  }
}

TEST(Locomotion, ZeroActionEndsWhereGymnasiumsDoes) {
  // Measured on Gymnasium's code (mujoco-vectors/README.md): no noise, zero action.
  const std::pair<ke::LocomotionTask, int> cases[] = {{ke::LocomotionTask::kHopper, 140},
                                                      {ke::LocomotionTask::kWalker2d, 130},
                                                      {ke::LocomotionTask::kHalfCheetah, 999},
                                                      {ke::LocomotionTask::kAnt, 999}};
  for (const auto& [task, last] : cases) {
    ke::Locomotion env(noiseless(task));
    env.reset(0);
    const std::vector<double> zero(env.action_size(), 0.0);
    int t = 0;
    ke::LocomotionStep r;
    for (;; ++t) {
      r = env.step(zero.data());
      if (r.terminated || r.truncated) break;
    }
    EXPECT_EQ(t, last) << ke::locomotion_task_name(task);
    EXPECT_EQ(r.truncated, last == 999) << ke::locomotion_task_name(task);
  }
}

TEST(Locomotion, NoTerminateRunsToTheTimeLimitAndPaysSurviveOnlyWhileHealthy) {
  auto cfg = noiseless(ke::LocomotionTask::kHopper);
  cfg.terminate_when_unhealthy = false;
  ke::Locomotion env(cfg);
  env.reset(0);
  const std::vector<double> zero(3, 0.0);
  int unhealthy_steps = 0;
  for (int t = 0; t < 1000; ++t) {
    const auto r = env.step(zero.data());
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, t == 999);
    EXPECT_EQ(r.info.reward_survive, r.info.healthy ? 1.0 : 0.0);
    unhealthy_steps += !r.info.healthy;
  }
  EXPECT_GT(unhealthy_steps, 800);  // it falls at step 140 and stays down
}

TEST(Locomotion, CtrlCostIsOnTheUnclippedAction) {
  // |a| = 2 and |a| = 1 drive the motors alike (MuJoCo clamps ctrl), but cost 4x as much.
  ke::Locomotion one(noiseless(ke::LocomotionTask::kHopper)), two(noiseless(ke::LocomotionTask::kHopper));
  one.reset(0);
  two.reset(0);
  const double a1[] = {1, -1, 1}, a2[] = {2, -2, 2};
  const auto r1 = one.step(a1), r2 = two.step(a2);
  EXPECT_EQ(one.observation(), two.observation());
  EXPECT_DOUBLE_EQ(r2.info.reward_ctrl, 4 * r1.info.reward_ctrl);
}

TEST(Locomotion, AntContactForcesJoinObservationAndReward) {
  auto cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kAnt);
  cfg.use_contact_forces = true;
  ke::Locomotion env(cfg);
  EXPECT_EQ(env.obs_size(), 27 + 14 * 6);
  env.reset(3);
  const std::vector<double> a(8, 0.5);
  double total_contact = 0;
  for (int t = 0; t < 30; ++t) {
    const auto r = env.step(a.data());
    EXPECT_GE(r.info.contact_cost, 0);
    EXPECT_NEAR(r.reward, r.info.reward_forward + r.info.reward_survive + r.info.reward_ctrl - r.info.contact_cost, 1e-12);
    for (int i = 27; i < env.obs_size(); ++i) ASSERT_LE(std::abs(env.observation()[i]), 1.0);
    total_contact += r.info.contact_cost;
  }
  EXPECT_GT(total_contact, 0);  // the legs touch the floor, so cfrc_ext was filled in
}

TEST(Locomotion, FloorFrictionScaleChangesTheRunAndOneRestoresIt) {
  auto run = [](ke::Locomotion& env) {
    env.reset(5);
    const std::vector<double> a(8, 0.7);
    for (int t = 0; t < 100; ++t) env.step(a.data());
    return env.data()->qpos[0];
  };
  ke::Locomotion env(ke::LocomotionConfig::defaults(ke::LocomotionTask::kAnt));
  const double normal = run(env);
  env.set_floor_friction_scale(0.02);
  EXPECT_EQ(env.floor_friction_scale(), 1.0);  // not before the next reset
  const double slippery = run(env);
  EXPECT_EQ(env.floor_friction_scale(), 0.02);
  EXPECT_EQ(env.model()->geom_friction[0], 0.02);  // the floor, as Dohare et al.'s friction value
  EXPECT_NE(slippery, normal);
  env.set_floor_friction_scale(1.0);
  EXPECT_EQ(run(env), normal);
  EXPECT_THROW(env.set_floor_friction_scale(0.0), std::invalid_argument);
  EXPECT_THROW(env.set_floor_friction_scale(std::nan("")), std::invalid_argument);
}

TEST(Locomotion, BadInputIsAClearError) {
  ke::Locomotion env(ke::LocomotionConfig::defaults(ke::LocomotionTask::kWalker2d));
  env.reset(0);
  std::vector<double> a(6, 0.0);
  a[4] = std::nan("");
  try {
    env.step(a.data());
    FAIL() << "a NaN action was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action[4] is NaN"), std::string::npos) << e.what();
  }
  a[4] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(env.step(a.data()), std::invalid_argument);

  try {
    ke::parse_locomotion_task("humanoid");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hopper, walker2d, halfcheetah, ant"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ke::parse_locomotion_task("HalfCheetah-v4"), ke::LocomotionTask::kHalfCheetah);
  EXPECT_EQ(ke::parse_locomotion_task("Walker2d"), ke::LocomotionTask::kWalker2d);

  auto cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kHopper);
  cfg.model_path = "/nonexistent/hopper.xml";
  try {
    ke::Locomotion missing(cfg);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hopper.xml"), std::string::npos) << e.what();
  }
  const auto bad = std::filesystem::temp_directory_path() / "kerb_bad_model.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body><geom type=\"capsule\" size=\"oops\"/></body></worldbody></mujoco>\n";
  cfg.model_path = bad.string();
  try {
    ke::Locomotion malformed(cfg);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad.string()), std::string::npos) << what;
    EXPECT_GT(what.size(), bad.string().size() + 20) << "MuJoCo's own message is missing: " << what;
  }

  // A model that loads but whose physics blows up (found by fuzzing: Kerb's Walker2d file, mangled,
  // with a 5 s timestep, loaded as the Hopper) is an error naming the file, not a NaN reward handed
  // to a learner.
  const std::string unstable = KERB_FUZZ_REGRESSIONS_DIR "/mujoco_unstable_hopper.xml";
  cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kHopper);
  cfg.model_path = unstable;
  ke::Locomotion blows_up(cfg);
  blows_up.reset(1);
  const std::vector<double> zero(static_cast<std::size_t>(blows_up.action_size()), 0.0);
  try {
    blows_up.step(zero.data());
    FAIL() << "a model whose simulation blows up stepped to a finite reward";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(unstable), std::string::npos) << what;
    EXPECT_NE(what.find("unstable"), std::string::npos) << what;
  }

  cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kHopper);
  cfg.use_contact_forces = true;
  EXPECT_THROW(ke::Locomotion{cfg}, std::invalid_argument);
  cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kHopper);
  cfg.reset_noise_scale = -1;
  EXPECT_THROW(ke::Locomotion{cfg}, std::invalid_argument);
}

TEST(LocomotionEnv, FloatObservationsAndEpisodeStatistics) {
  ke::LocomotionEnv env(ke::LocomotionConfig::defaults(ke::LocomotionTask::kHalfCheetah));
  const auto& spec = env.spec();
  EXPECT_EQ(spec.name, "halfcheetah");
  EXPECT_EQ(spec.obs_size(), 17u);
  EXPECT_EQ(spec.action_dim, 6);
  EXPECT_EQ(spec.max_episode_steps, 1000);
  std::vector<float> obs(spec.obs_size());
  env.reset(4, obs.data());
  for (std::size_t i = 0; i < obs.size(); ++i) EXPECT_EQ(obs[i], static_cast<float>(env.task().observation()[i]));
  const std::vector<float> a(6, 0.3f);
  double sum = 0;
  for (int t = 0; t < 1000; ++t) {
    const auto r = env.step(a.data(), obs.data());
    sum += r.reward;
    EXPECT_EQ(r.episode_done, t == 999);
    if (r.episode_done) {
      EXPECT_TRUE(r.truncated);
      EXPECT_EQ(r.episode_length, 1000);
      EXPECT_EQ(r.episode_return, sum);
    }
  }
}

TEST(Offscreen, RendersTheRobotAndFollowsItsMotion) {
  ke::Locomotion env(ke::LocomotionConfig::defaults(ke::LocomotionTask::kHopper));
  env.reset(0);
  ke::OffscreenRenderer camera(env.mutable_model(), 160, 120);
  const cv::Mat first = camera.render(env.mutable_data(), ke::chase_camera(ke::LocomotionTask::kHopper)).clone();
  ASSERT_EQ(first.rows, 120);
  ASSERT_EQ(first.cols, 160);
  ASSERT_EQ(first.type(), CV_8UC3);
  // The robot's orange (0.85, 0.55, 0.3 before lighting): red well above blue, in the middle columns.
  int orange = 0;
  for (int y = 0; y < first.rows; ++y)
    for (int x = 0; x < first.cols; ++x) {
      const auto p = first.at<cv::Vec3b>(y, x);
      orange += p[0] > p[2] + 60 && p[0] > 100;
    }
  EXPECT_GT(orange, 100);
  const std::vector<double> a = {1.0, -1.0, 1.0};
  for (int t = 0; t < 20; ++t) env.step(a.data());
  const cv::Mat later = camera.render(env.mutable_data(), ke::chase_camera(ke::LocomotionTask::kHopper));
  EXPECT_GT(cv::norm(first, later, cv::NORM_L1), 1000.0);  // the legs moved
}

TEST(LocomotionEnv, FrictionDrawsAreNumpysLogUniform) {
  // /usr/bin/python3: np.exp(np.random.default_rng(7).uniform(np.log(0.02), np.log(2), 4))
  const double numpy[] = {0x1.6c5a0db3960cfp-2, 0x1.3eee7de18f716p+0, 0x1.6c7a5f3046fd0p-1, 0x1.ce34649031c2ep-5};
  const auto f = ke::log_uniform_frictions(7, 4, 0.02, 2.0);
  ASSERT_EQ(f.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(f[k], numpy[k], 1e-15 * numpy[k]) << k;  // exp may differ by an ulp
  EXPECT_THROW(ke::log_uniform_frictions(7, 4, 0.0, 2.0), std::invalid_argument);
}

TEST(LocomotionEnv, FrictionScheduleChangesAtTheFirstResetOfEachRegime) {
  const auto cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kAnt);
  ke::LocomotionEnv env(cfg, ke::FrictionSchedule{50, {0.1, 0.5}});
  std::vector<float> obs(env.spec().obs_size());
  const std::vector<float> a(8, 0.f);
  env.reset(1, obs.data());
  EXPECT_EQ(env.floor_friction(), 0.1);
  for (int t = 0; t < 80; ++t) env.step(a.data(), obs.data());
  EXPECT_EQ(env.floor_friction(), 0.1);  // past the boundary, but the episode goes on
  env.reset(2, obs.data());
  EXPECT_EQ(env.floor_friction(), 0.5);
  for (int t = 0; t < 100; ++t) env.step(a.data(), obs.data());
  env.reset(3, obs.data());
  EXPECT_EQ(env.floor_friction(), 0.5);  // the last value repeats
  EXPECT_THROW(ke::LocomotionEnv(cfg, ke::FrictionSchedule{10, {}}), std::invalid_argument);
}

TEST(LocomotionEnv, ResumeRebuildsTheFrictionRegime) {
  auto cfg = ke::LocomotionConfig::defaults(ke::LocomotionTask::kAnt);
  cfg.max_episode_steps = 60;  // episodes begin at steps 0, 60, 120, ...
  auto make = [&](int) { return std::make_unique<ke::LocomotionEnv>(cfg, ke::FrictionSchedule{200, {1.0, 0.05, 2.0}}); };
  ke::VectorEnv a(1, make), b(1, make);
  a.reset(9);
  const std::vector<float> act(8, 0.5f);
  std::stringstream state;
  for (int t = 0; t < 500; ++t) {
    a.step(act.data());
    if (t == 250) a.save_state(state);  // inside the episode begun at step 240, on friction 0.05
  }
  b.load_state(state);
  const auto& ea = dynamic_cast<ke::LocomotionEnv&>(a.env(0));
  const auto& eb = dynamic_cast<ke::LocomotionEnv&>(b.env(0));
  EXPECT_EQ(eb.floor_friction(), 0.05);
  for (int t = 251; t < 500; ++t) b.step(act.data());
  EXPECT_EQ(ea.floor_friction(), 2.0);  // the episode begun at step 420
  EXPECT_EQ(eb.floor_friction(), 2.0);
  EXPECT_EQ(std::memcmp(a.obs(), b.obs(), a.spec().obs_bytes()), 0);
}
