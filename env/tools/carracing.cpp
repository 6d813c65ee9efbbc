// carracing: check and use the CarRacing port from the shell.
//   carracing track  --seed S                       the track as JSON
//   carracing replay --seed S --actions A.csv --out OUT.csv [--discrete] [--frames DIR --frame-steps 0,10]
//   carracing bench  [--steps N] [--repeat R]       steps/s, physics only and with a 96x96 frame
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "env/carracing/car_racing.h"
#include "env/carracing/carracing_agent_env.h"
#include "env/core/action_csv.h"
#include "env/core/vector_env.h"
#include "env/core/video.h"
#include <opencv2/highgui.hpp>
#include <cstdlib>
#include "util/file_io.h"
#include "env/carracing/pure_pursuit.h"

namespace ke = kerb::env;

namespace {

struct Script {
  std::vector<ke::Action> continuous;
  std::vector<int> discrete;
  std::size_t size() const { return continuous.empty() ? discrete.size() : continuous.size(); }
};

// Actions are parsed as float32, then widened: Gymnasium's action space is float32 and its step()
// casts to float64, so 0.3 arrives as 0.30000001192092896.
Script read_script(const std::string& path, bool discrete) {
  Script s;
  if (discrete) {
    for (const auto& row : ke::read_action_csv(path, {"action"}, ke::ActionCell::kInteger, " (with --discrete)"))
      s.discrete.push_back(static_cast<int>(row[0]));
  } else {
    for (const auto& row : ke::read_action_csv(path, {"steer", "gas", "brake"}, ke::ActionCell::kFloat32, " (without --discrete)"))
      s.continuous.push_back({row[0], row[1], row[2]});
  }
  return s;
}

void write_png_rgb(const std::string& path, const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(path, bgr)) throw std::runtime_error("cannot write '" + path + "'");
}

std::set<int> parse_steps(const std::string& list) {
  std::set<int> out;
  if (list.empty()) return out;
  for (const auto& cell : kerb::util::split_csv_line(list)) {
    try {
      out.insert(std::stoi(cell));
    } catch (const std::exception&) {
      throw std::runtime_error("--frame-steps: '" + cell + "' is not a step number (use e.g. 0,10,49)");
    }
  }
  return out;
}

int cmd_track(std::uint64_t seed) {
  ke::NumpyRng rng(seed);
  const ke::Track t = ke::generate_track(rng);
  std::cout << ke::track_to_json(t, static_cast<std::int64_t>(seed)) << "\n";
  return 0;
}

int cmd_replay(std::uint64_t seed, const std::string& actions, bool discrete, const std::string& out_path,
               const std::string& frames_dir, const std::string& frame_steps, const std::string& track_file) {
  const Script script = read_script(actions, discrete);
  const std::set<int> want_frames = parse_steps(frame_steps);
  if (!frames_dir.empty()) std::filesystem::create_directories(frames_dir);
  ke::CarRacingConfig cfg;
  cfg.continuous = !discrete;
  ke::CarRacing env(cfg);
  if (!track_file.empty()) env.set_custom_track(ke::load_track_file(track_file));
  const cv::Mat& obs0 = env.reset(seed);
  if (!frames_dir.empty()) write_png_rgb(frames_dir + "/reset.png", obs0);

  std::string csv =
      "step,reward,terminated,truncated,x,y,angle,vx,vy,angular_velocity,"
      "wheel_omega0,wheel_omega1,wheel_omega2,wheel_omega3,tiles_visited\n";
  double total = 0;
  std::size_t i = 0;
  for (; i < script.size(); ++i) {
    const ke::StepResult r = discrete ? env.step(script.discrete[i]) : env.step(script.continuous[i]);
    total += r.reward;
    const b2Body* hull = env.car().hull();
    const auto& w = env.car().wheels();
    csv += fmt::format("{},{:.17g},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", i,
                       r.reward, int(r.terminated), int(r.truncated), hull->GetPosition().x, hull->GetPosition().y,
                       hull->GetAngle(), hull->GetLinearVelocity().x, hull->GetLinearVelocity().y,
                       hull->GetAngularVelocity(), w[0].omega, w[1].omega, w[2].omega, w[3].omega,
                       r.info.tiles_visited);
    if (!frames_dir.empty() && want_frames.count(static_cast<int>(i)))
      write_png_rgb(fmt::format("{}/step{:03d}.png", frames_dir, i), env.observation());
    if (r.terminated || r.truncated) {
      ++i;
      std::cerr << fmt::format("episode ended at step {} ({}), return {:.4f}\n", i - 1,
                               r.terminated ? "terminated" : "truncated", total);
      break;
    }
  }
  kerb::util::write_file_atomic(out_path, csv);
  std::cerr << fmt::format("wrote {} steps to {} (return {:.4f}, {} of {} tiles)\n", i, out_path, total,
                           env.tile_visited_count(), env.track().size());
  return 0;
}

using clock_type = std::chrono::steady_clock;

// Drives the pure-pursuit car over several tracks. Each step is timed as physics, then its 96x96
// frame is drawn and timed apart, so both figures come from the same states, interleaved (drift on
// a shared machine hits both alike). Resets are timed apart too.
// FNV-1a over an image's bytes, chained from h.
std::uint64_t fnv1a(const cv::Mat& img, std::uint64_t h) {
  for (int y = 0; y < img.rows; ++y) {
    const std::uint8_t* p = img.ptr<std::uint8_t>(y);
    for (std::size_t i = 0; i < img.cols * img.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

// One pass of the bench: the same seeds and driver every pass, so passes differ only in timing.
struct BenchPass {
  double physics_s = 0, render_s = 0, reset_s = 0;
  int resets = 0;
  std::uint64_t digest = 14695981039346656037ull;
};

BenchPass bench_pass(int steps) {
  using clock = std::chrono::steady_clock;
  ke::CarRacingConfig cfg;
  cfg.render_observation = false;
  ke::CarRacing env(cfg);
  std::uint64_t seed = 0;
  BenchPass b;
  auto t0 = clock::now();
  auto lap = [&](double& acc) {
    const auto t1 = clock::now();
    acc += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  env.reset(seed++);
  lap(b.reset_s);
  ++b.resets;
  for (int i = 0; i < steps; ++i) {
    const ke::Action a = ke::pure_pursuit_action(env);
    t0 = clock::now();
    const ke::StepResult r = env.step(a);
    lap(b.physics_s);
    env.render_observation();
    lap(b.render_s);
    b.digest = fnv1a(env.observation(), b.digest);
    if (r.terminated || r.truncated) {
      env.reset(seed++);
      lap(b.reset_s);
      ++b.resets;
    }
  }
  return b;
}

// Reports the fastest of `repeat` identical passes: on a shared machine interference only adds
// time, and physics and frame are timed step by step in the same pass, so their ratio is taken in
// one time window. Every pass's ratio is printed too.
int cmd_bench(int steps, int repeat) {
  std::vector<BenchPass> passes;
  for (int k = 0; k < repeat; ++k) passes.push_back(bench_pass(steps));
  const BenchPass& b = *std::min_element(passes.begin(), passes.end(), [](const BenchPass& x, const BenchPass& y) {
    return x.physics_s + x.render_s < y.physics_s + y.render_s;
  });
  const double phys_us = 1e6 * b.physics_s / steps, render_us = 1e6 * b.render_s / steps;
  std::cout << fmt::format("carracing bench: {} steps, one core, pure-pursuit driver, seeds from 0 ({} resets); "
                           "fastest of {} passes\n",
                           steps, b.resets, repeat);
  std::cout << fmt::format("  physics only          {:9.0f} steps/s  ({:6.1f} us/step)\n", 1e6 / phys_us, phys_us);
  std::cout << fmt::format("  96x96 frame alone                       ({:6.1f} us/frame)\n", render_us);
  std::cout << fmt::format("  physics + 96x96 frame {:9.0f} steps/s  ({:6.1f} us/step)\n", 1e6 / (phys_us + render_us),
                           phys_us + render_us);
  std::cout << fmt::format("  rendered step / physics step = {:.2f}\n", (phys_us + render_us) / phys_us);
  std::string each;
  for (const BenchPass& p : passes) each += fmt::format(" {:.2f}", (p.physics_s + p.render_s) / p.physics_s);
  std::cout << "  ratio in each pass:" << each << "\n";
  std::cout << fmt::format("  reset (track + world + first step) {:.2f} ms\n", 1e3 * b.reset_s / b.resets);
  // Same steps, same frames: a rendering change that claims to change no pixel must keep this.
  std::cout << fmt::format("  frames digest (FNV-1a over every observation) {:016x}\n", b.digest);
  for (const BenchPass& p : passes)
    if (p.digest != b.digest) {
      std::cerr << "carracing bench: passes drew different frames (digest " << std::hex << p.digest << " vs "
                << b.digest << "): the env is not deterministic\n";
      return 1;
    }
  return 0;
}

// A person drives with the arrow keys at 50 FPS. OpenCV reports key presses, not releases, so a
// key acts for the frames its auto-repeat covers: hold it to keep steering or accelerating.
int cmd_play(std::uint64_t seed, const std::string& record) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland)) {
    std::cerr << "carracing play: no display (DISPLAY is not set). Run it on a desktop, or under Xvfb:\n"
                 "  xvfb-run build/env/carracing play\n";
    return 2;
  }
  ke::CarRacing env;
  env.reset(seed);
  const std::string win = "Kerb CarRacing — arrows drive, r resets, q quits";
  try {
    cv::namedWindow(win, cv::WINDOW_AUTOSIZE);
  } catch (const cv::Exception& e) {
    std::cerr << "carracing play: cannot open a window: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<ke::VideoRecorder> rec;
  if (!record.empty()) rec = std::make_unique<ke::VideoRecorder>(record, ke::kVideoW, ke::kVideoH, ke::kFps);
  double total = 0;
  int steps = 0;
  auto next_frame = clock_type::now();
  while (true) {
    cv::Mat frame = env.render_frame();
    if (rec) rec->add(frame);
    cv::Mat bgr;
    cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
    cv::putText(bgr, fmt::format("score {:.1f}   lap time {:.2f} s", total, steps / 50.0), {10, 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
    cv::imshow(win, bgr);
    next_frame += std::chrono::milliseconds(20);
    const int wait = std::max(1, static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                      next_frame - clock_type::now()).count()));
    const int key = cv::waitKeyEx(wait);
    ke::Action a;
    if (key == 'q' || key == 27) break;
    if (key == 'r') {
      env.reset(seed);
      total = 0, steps = 0;
      continue;
    }
    if (key == 65361 || key == 2424832) a.steer = -1.0;  // left (GTK, Windows codes)
    if (key == 65363 || key == 2555904) a.steer = +1.0;  // right
    if (key == 65362 || key == 2490368) a.gas = 1.0;     // up
    if (key == 65364 || key == 2621440) a.brake = 0.8;   // down
    const ke::StepResult r = env.step(a);
    total += r.reward;
    ++steps;
    if (r.terminated || r.truncated) {
      std::cout << fmt::format("episode over: score {:.1f} in {} steps ({:.2f} s), {} of {} tiles\n", total, steps,
                               steps / 50.0, env.tile_visited_count(), env.track().size());
      env.reset(++seed);
      total = 0, steps = 0;
    }
  }
  if (rec) rec->close();
  return 0;
}

// Drives the scripted pure-pursuit car for one episode and records it (MP4 or GIF, 600x400).
int cmd_record(std::uint64_t seed, const std::string& out, int max_steps) {
  ke::CarRacingConfig cfg;
  cfg.render_observation = false;
  ke::CarRacing env(cfg);
  env.reset(seed);
  ke::VideoRecorder rec(out, ke::kVideoW, ke::kVideoH, ke::kFps);
  double total = 0;
  for (int i = 0; i < max_steps; ++i) {
    const ke::StepResult r = env.step(ke::pure_pursuit_action(env));
    total += r.reward;
    rec.add(env.render_frame());
    if (r.terminated || r.truncated) break;
  }
  rec.close();
  std::cerr << fmt::format("wrote {} frames to {} (return {:.1f})\n", rec.frames(), out, total);
  return 0;
}

// What the agent sees: the pipeline's stacked observations for a few agent steps, as one PNG.
int cmd_sheet(std::uint64_t seed, const std::string& out, int steps) {
  ke::CarRacingEnv env;
  std::vector<std::uint8_t> obs(env.spec().obs_bytes());
  env.reset(seed, obs.data());
  std::vector<cv::Mat> rows;
  auto snap = [&] { rows.push_back(cv::Mat(env.spec().obs_shape[0], 84 * 84, CV_8UC1, obs.data()).clone()); };
  snap();
  const float a[3] = {0.2f, 0.5f, 0.f};
  for (int i = 0; i < steps; ++i) {
    env.step(a, obs.data());
    if (i % 5 == 4) snap();
  }
  ke::write_contact_sheet(out, rows, 84, 84, 2);
  std::cerr << fmt::format("wrote {} ({} rows of {} stacked 84x84 frames)\n", out, rows.size(), env.spec().obs_shape[0]);
  return 0;
}

// Agent steps/s through the full pipeline (skip zoom, frame skip 4, gray 84, stack 4) in a
// VectorEnv, for each thread count and env count, on random-ish actions with auto-reset.
int cmd_bench_vector(int steps) {
  std::cout << "carracing bench-vector: agent steps/s through skip-zoom, frame skip 4, gray 84x84, stack 4\n";
  for (int envs : {8, 16}) {
    for (int threads : {1, 2}) {
      ke::VectorEnv v(envs, [](int) { return std::make_unique<ke::CarRacingEnv>(); }, threads);
      v.reset(0);
      std::vector<float> act(3 * envs);
      std::mt19937 gen(1);
      std::uniform_real_distribution<float> steer(-1, 1), gas(0, 1);
      const auto t0 = clock_type::now();
      const int rounds = std::max(1, steps / envs);
      for (int r = 0; r < rounds; ++r) {
        for (int i = 0; i < envs; ++i) act[3 * i] = steer(gen), act[3 * i + 1] = gas(gen), act[3 * i + 2] = 0;
        v.step(act.data());
      }
      const double s = std::chrono::duration<double>(clock_type::now() - t0).count();
      std::cout << fmt::format("  {:2d} envs, {} thread(s): {:8.0f} agent steps/s ({:7.0f} frames/s)\n", envs, threads,
                               rounds * envs / s, 4 * rounds * envs / s);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"carracing: Kerb's CarRacing-v3 port"};
  app.require_subcommand(1);

  std::uint64_t seed = 0;
  auto* track = app.add_subcommand("track", "print the track of a seed as JSON");
  track->add_option("--seed", seed, "track seed (numpy default_rng)")->required();

  auto* replay = app.add_subcommand("replay", "step a scripted action file and write one CSV row per step");
  std::string actions, out, frames, frame_steps, track_file;
  bool discrete = false;
  replay->add_option("--seed", seed, "reset seed")->required();
  replay->add_option("--actions", actions, "CSV with header steer,gas,brake (or action with --discrete)")->required();
  replay->add_option("--out", out, "output CSV")->required();
  replay->add_flag("--discrete", discrete, "actions are discrete 0..4");
  replay->add_option("--frames", frames, "directory for 96x96 PNG observations");
  replay->add_option("--frame-steps", frame_steps, "comma-separated steps whose observation is saved");
  replay->add_option("--track", track_file, "race this track JSON instead of the seed's");

  auto* bench = app.add_subcommand("bench", "steps/s: physics only, and physics + 96x96 frame");
  int steps = 20000;
  bench->add_option("--steps", steps, "steps per measurement")->check(CLI::PositiveNumber);
  int repeat = 3;
  bench->add_option("--repeat", repeat, "identical passes; the fastest is reported")->check(CLI::PositiveNumber);

  auto* play = app.add_subcommand("play", "drive with the arrow keys in a window (50 FPS)");
  std::string record;
  play->add_option("--seed", seed, "track seed");
  play->add_option("--record", record, "also record the drive (.mp4 or .gif)");

  auto* rec = app.add_subcommand("record", "record the scripted pure-pursuit driver (.mp4 or .gif, 600x400)");
  std::string video_out;
  int max_steps = 1000;
  rec->add_option("--seed", seed, "track seed");
  rec->add_option("--out", video_out, "output .mp4 or .gif")->required();
  rec->add_option("--steps", max_steps, "at most this many frames")->check(CLI::PositiveNumber);

  auto* sheet = app.add_subcommand("sheet", "contact sheet PNG of the preprocessed observations");
  std::string sheet_out;
  int sheet_steps = 40;
  sheet->add_option("--seed", seed, "track seed");
  sheet->add_option("--out", sheet_out, "output PNG")->required();
  sheet->add_option("--steps", sheet_steps, "agent steps (a row every 5)")->check(CLI::PositiveNumber);

  auto* bench_vec = app.add_subcommand("bench-vector", "agent steps/s through the pipeline in a VectorEnv");
  int vec_steps = 8000;
  bench_vec->add_option("--steps", vec_steps, "agent steps per measurement")->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*track) return cmd_track(seed);
    if (*replay) return cmd_replay(seed, actions, discrete, out, frames, frame_steps, track_file);
    if (*bench) return cmd_bench(steps, repeat);
    if (*play) return cmd_play(seed, record);
    if (*rec) return cmd_record(seed, video_out, max_steps);
    if (*sheet) return cmd_sheet(seed, sheet_out, sheet_steps);
    if (*bench_vec) return cmd_bench_vector(vec_steps);
  } catch (const std::exception& e) {
    std::cerr << "carracing: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
