// locomotion: check and use Kerb's MuJoCo locomotion tasks from the shell.
//   locomotion replay --task TASK [--seed S] [--reset-noise-scale X] [--use-contact-forces] [--no-terminate]
//                     --actions A.csv --out OUT.jsonl     one JSON line per step, Gymnasium's vector keys
//   locomotion bench  --task TASK [--steps N] [--repeat R] [--envs N --threads T]
//                     env steps/s next to bare mj_step x frame_skip on the same model; VectorEnv scaling
//   locomotion record --task TASK [--checkpoint DIR | --actions A.csv] --out FILE.{mp4,gif} [--seed S]
//                     an episode rendered offscreen (OSMesa); a trained policy needs ppo-train's run
// This command links the PPO library only for `record --checkpoint`; kerb_env itself knows nothing of it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "util/file_io.h"
#include "env/core/action_csv.h"
#include "env/core/vector_env.h"
#include "env/core/video.h"
#include "env/mujoco/locomotion.h"
#include "env/mujoco/locomotion_env.h"
#include "env/mujoco/offscreen.h"
#include "ppo/evaluate.h"
#include "ppo/trainer.h"

namespace ke = kerb::env;

namespace {

// A header a0,a1,...,a{width-1} and one row of doubles per step. Values are taken as written, in
// double: Gymnasium's MuJoCo envs do not cast actions to float32.
std::vector<std::vector<double>> read_actions(const std::string& path, int width) {
  std::vector<std::string> columns;
  for (int i = 0; i < width; ++i) columns.push_back("a" + std::to_string(i));
  return ke::read_action_csv(path, columns, ke::ActionCell::kFloat64, " (" + std::to_string(width) + " actions)");
}

std::string json_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.17g}", i ? "," : "", v[i]);
  return s + "]";
}

ke::LocomotionConfig task_config(const std::string& task, double noise, bool contact, bool no_terminate) {
  auto cfg = ke::LocomotionConfig::defaults(ke::parse_locomotion_task(task));
  if (noise >= 0) cfg.reset_noise_scale = noise;
  cfg.use_contact_forces = contact;
  if (no_terminate) cfg.terminate_when_unhealthy = false;
  return cfg;
}

int cmd_replay(const ke::LocomotionConfig& cfg, std::uint64_t seed, const std::string& actions_path, const std::string& out) {
  ke::Locomotion env(cfg);
  const auto actions = read_actions(actions_path, env.action_size());
  std::string text = "{\"reset_obs\": " + json_array(env.reset(seed)) + "}\n";
  const bool ant = cfg.task == ke::LocomotionTask::kAnt;
  const bool survive = cfg.task != ke::LocomotionTask::kHalfCheetah;
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const ke::LocomotionStep r = env.step(actions[t].data());
    const ke::LocomotionInfo& i = r.info;
    text += fmt::format("{{\"t\": {}, \"action\": {}, \"obs\": {}, \"reward\": {:.17g}, \"terminated\": {}, \"truncated\": {}, "
                        "\"x_position\": {:.17g}, \"x_velocity\": {:.17g}, \"reward_forward\": {:.17g}, \"reward_ctrl\": {:.17g}",
                        t, json_array(actions[t]), json_array(env.observation()), r.reward, r.terminated, r.truncated,
                        i.x_position, i.x_velocity, i.reward_forward, i.reward_ctrl);
    if (survive) text += fmt::format(", \"reward_survive\": {:.17g}", i.reward_survive);
    if (ant)
      text += fmt::format(", \"y_position\": {:.17g}, \"y_velocity\": {:.17g}, \"qpos_x\": {:.17g}, \"qpos_y\": {:.17g}",
                          i.y_position, i.y_velocity, env.data()->qpos[0], env.data()->qpos[1]);
    if (cfg.use_contact_forces) text += fmt::format(", \"contact_cost\": {:.17g}", i.contact_cost);
    text += "}\n";
    if (r.terminated || r.truncated) break;
  }
  kerb::util::write_file_atomic(out, text);
  return 0;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Uniform random actions in [-1, 1], made before the clock starts so both loops step the same ones.
std::vector<double> random_actions(int steps, int nu) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(static_cast<std::size_t>(steps) * nu);
  for (double& x : a) x = u(g);
  return a;
}

int cmd_bench(const ke::LocomotionConfig& cfg, int steps, int repeat, int envs, int threads) {
  ke::Locomotion env(cfg);
  ke::MujocoModel bare(cfg.model_file());
  const int nu = env.action_size(), fs = env.frame_skip();
  const auto actions = random_actions(steps, nu);
  std::vector<char> reset_after(steps, 0);
  double best_env = 1e300, best_bare = 1e300;
  for (int pass = 0; pass < repeat; ++pass) {
    // the env, with its resets where episodes end
    env.reset(pass);
    auto t0 = Clock::now();
    for (int s = 0; s < steps; ++s) {
      const auto r = env.step(&actions[static_cast<std::size_t>(s) * nu]);
      if (r.terminated || r.truncated) {
        reset_after[s] = 1;
        env.reset();
      }
    }
    best_env = std::min(best_env, seconds_since(t0));
    // bare physics on the same model, reset where the env reset
    mjModel* m = bare.model();
    mjData* d = bare.data();
    mj_resetData(m, d);
    mj_forward(m, d);
    t0 = Clock::now();
    for (int s = 0; s < steps; ++s) {
      for (int i = 0; i < nu; ++i) d->ctrl[i] = actions[static_cast<std::size_t>(s) * nu + i];
      for (int k = 0; k < fs; ++k) mj_step(m, d);
      if (reset_after[s]) {
        mj_resetData(m, d);
        mj_forward(m, d);
      }
    }
    best_bare = std::min(best_bare, seconds_since(t0));
  }
  const std::string name = ke::locomotion_task_name(cfg.task);
  std::cout << fmt::format("{}: env {:.0f} steps/s, bare mj_step x {} {:.0f} steps/s, env/bare time {:.3f} (best of {}, {} steps)\n",
                           name, steps / best_env, fs, steps / best_bare, best_env / best_bare, repeat, steps);
  if (envs > 0) {
    // 1 thread and `threads` threads in alternating passes, so drift on this shared machine hits both.
    const std::vector<float> fa(actions.begin(), actions.begin() + static_cast<std::ptrdiff_t>(envs) * nu);
    auto make = [&](int) { return std::make_unique<ke::LocomotionEnv>(cfg); };
    ke::VectorEnv one(envs, make, 1), many(envs, make, threads);
    one.reset(0);
    many.reset(0);
    const int rounds = std::max(1, steps / envs);
    auto pass = [&](ke::VectorEnv& v) {
      const auto t0 = Clock::now();
      for (int s = 0; s < rounds; ++s) v.step(fa.data());
      return seconds_since(t0);
    };
    double best_one = 1e300, best_many = 1e300;
    for (int p = 0; p < 2 * repeat; ++p) {
      best_one = std::min(best_one, pass(one));
      best_many = std::min(best_many, pass(many));
    }
    const double n = static_cast<double>(rounds) * envs;
    std::cout << fmt::format("{}: VectorEnv of {} envs: 1 thread {:.0f} steps/s, {} threads {:.0f} steps/s, {:.2f}x\n", name,
                             envs, n / best_one, threads, n / best_many, best_one / best_many);
  }
  return 0;
}

int cmd_record(const ke::LocomotionConfig& cfg, std::uint64_t seed, const std::string& checkpoint,
               const std::string& actions_path, const std::string& out) {
  if (!checkpoint.empty()) {
    kerb::ppo::PpoConfig run = kerb::ppo::load_run_config(checkpoint);
    if (run.env != ke::locomotion_task_name(cfg.task))
      throw std::invalid_argument("the run in '" + checkpoint + "' trained on " + run.env + ", not " +
                                  ke::locomotion_task_name(cfg.task));
    const kerb::ppo::Policy policy = kerb::ppo::load_policy(checkpoint, run);
    const auto r = kerb::ppo::evaluate(*policy.model, run, 1, seed, out, false, 0, policy.norm.get());
    std::cerr << fmt::format("locomotion record: {} steps, return {:.1f}, written to {}\n", r.lengths[0], r.returns[0], out);
    return 0;
  }
  ke::Locomotion env(cfg);
  const auto actions = actions_path.empty() ? std::vector<std::vector<double>>{} : read_actions(actions_path, env.action_size());
  ke::OffscreenRenderer camera(env.mutable_model(), ke::kRobotVideoSize, ke::kRobotVideoSize);
  ke::VideoRecorder rec(out, ke::kRobotVideoSize, ke::kRobotVideoSize, 1.0 / env.dt());
  env.reset(seed);
  const std::vector<double> zero(env.action_size(), 0.0);
  double ret = 0;
  int t = 0;
  for (;; ++t) {
    const bool scripted = !actions.empty();
    if (scripted && t >= static_cast<int>(actions.size())) break;
    const auto r = env.step(scripted ? actions[t].data() : zero.data());
    ret += r.reward;
    rec.add(camera.render(env.mutable_data(), ke::chase_camera(cfg.task)));
    if (r.terminated || r.truncated) {
      ++t;
      break;
    }
  }
  rec.close();
  std::cerr << fmt::format("locomotion record: {} steps, return {:.1f}, written to {}\n", t, ret, out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"locomotion: Gymnasium's v4 MuJoCo tasks (hopper, walker2d, halfcheetah, ant) in Kerb"};
  app.require_subcommand(1);
  std::string task, actions, out, checkpoint;
  std::uint64_t seed = 0;
  double noise = -1;
  bool contact = false, no_terminate = false;
  int steps = 20000, repeat = 3, envs = 0, threads = 2;

  auto* replay = app.add_subcommand("replay", "step a scripted action CSV and write one JSON line per step");
  auto* bench = app.add_subcommand("bench", "env steps/s on one core against bare MuJoCo physics");
  auto* record = app.add_subcommand("record", "record an episode offscreen (.mp4 or .gif, 480x480)");
  for (auto* sub : {replay, bench, record}) {
    sub->add_option("--task", task, "hopper | walker2d | halfcheetah | ant")->required();
    sub->add_option("--reset-noise-scale", noise, "reset noise scale (default: the task's)");
    sub->add_flag("--use-contact-forces", contact, "Ant: contact forces in obs and reward");
    sub->add_flag("--no-terminate", no_terminate, "terminate_when_unhealthy = False");
  }
  for (auto* sub : {replay, record}) sub->add_option("--seed", seed, "reset seed (numpy's default_rng)");
  replay->add_option("--actions", actions, "CSV: header a0,a1,..., one row per step")->required();
  replay->add_option("--out", out, "JSONL output")->required();
  bench->add_option("--steps", steps, "agent steps per pass")->check(CLI::PositiveNumber);
  bench->add_option("--repeat", repeat, "passes (the fastest counts)")->check(CLI::PositiveNumber);
  bench->add_option("--envs", envs, "also time a VectorEnv of this many envs on 1 and --threads threads");
  bench->add_option("--threads", threads, "threads for the VectorEnv timing")->check(CLI::PositiveNumber);
  record->add_option("--checkpoint", checkpoint, "ppo-train run directory: its deterministic policy drives");
  record->add_option("--actions", actions, "CSV actions instead of a policy (neither: zero action)");
  record->add_option("--out", out, "video file (.mp4 or .gif)")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto cfg = task_config(task, noise, contact, no_terminate);
    if (*replay) return cmd_replay(cfg, seed, actions, out);
    if (*bench) return cmd_bench(cfg, steps, repeat, envs, threads);
    if (*record) {
      if (!checkpoint.empty() && !actions.empty()) throw std::invalid_argument("--checkpoint and --actions exclude each other");
      return cmd_record(cfg, seed, checkpoint, actions, out);
    }
  } catch (const std::exception& e) {
    std::cerr << "locomotion: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
