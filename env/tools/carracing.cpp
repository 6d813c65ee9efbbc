// carracing: check and use the CarRacing port from the shell.
//   carracing track  --seed S                       the track as JSON
//   carracing replay --seed S --actions A.csv --out OUT.csv [--discrete] [--frames DIR --frame-steps 0,10]
//   carracing bench  [--steps N]                    steps/s, physics only and with a 96x96 frame
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "env/car_racing.h"
#include "env/file_io.h"
#include "env/pure_pursuit.h"

namespace ke = kerb::env;

namespace {

struct Script {
  std::vector<ke::Action> continuous;
  std::vector<int> discrete;
  std::size_t size() const { return continuous.empty() ? discrete.size() : continuous.size(); }
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, sep)) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

// Actions are parsed as float32, then widened: Gymnasium's action space is float32 and its step()
// casts to float64, so 0.3 arrives as 0.30000001192092896.
Script read_script(const std::string& path, bool discrete) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open actions file '" + path + "'");
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(path + ": empty file; expected a header line");
  const auto header = split(line, ',');
  const std::vector<std::string> want = discrete ? std::vector<std::string>{"action"}
                                                 : std::vector<std::string>{"steer", "gas", "brake"};
  if (header != want)
    throw std::runtime_error(path + ": header must be '" + (discrete ? "action" : "steer,gas,brake") + "' (with" +
                             (discrete ? "" : "out") + " --discrete), got '" + line + "'");
  Script s;
  int lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto cells = split(line, ',');
    if (cells.size() != want.size())
      throw std::runtime_error(fmt::format("{}:{}: expected {} values, got {}", path, lineno, want.size(), cells.size()));
    try {
      if (discrete) {
        std::size_t used = 0;
        const int a = std::stoi(cells[0], &used);
        if (used != cells[0].size()) throw std::invalid_argument("trailing characters");
        s.discrete.push_back(a);
      } else {
        ke::Action a;
        double* dst[3] = {&a.steer, &a.gas, &a.brake};
        for (int k = 0; k < 3; ++k) {
          std::size_t used = 0;
          *dst[k] = static_cast<double>(std::stof(cells[k], &used));
          if (used != cells[k].size()) throw std::invalid_argument("trailing characters");
        }
        s.continuous.push_back(a);
      }
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("{}:{}: '{}' is not a valid action row", path, lineno, line));
    }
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
  for (const auto& cell : split(list, ',')) {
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
  ke::write_file_atomic(out_path, csv);
  std::cerr << fmt::format("wrote {} steps to {} (return {:.4f}, {} of {} tiles)\n", i, out_path, total,
                           env.tile_visited_count(), env.track().size());
  return 0;
}

// Drives the pure-pursuit car over several tracks. Each step is timed as physics, then its 96x96
// frame is drawn and timed apart, so both figures come from the same states, interleaved (drift on
// a shared machine hits both alike). Resets are timed apart too.
int cmd_bench(int steps) {
  using clock = std::chrono::steady_clock;
  ke::CarRacingConfig cfg;
  cfg.render_observation = false;
  ke::CarRacing env(cfg);
  std::uint64_t seed = 0;
  double physics_s = 0, render_s = 0, reset_s = 0;
  int resets = 0;
  auto t0 = clock::now();
  auto lap = [&](double& acc) {
    const auto t1 = clock::now();
    acc += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  env.reset(seed++);
  lap(reset_s);
  ++resets;
  for (int i = 0; i < steps; ++i) {
    const ke::Action a = ke::pure_pursuit_action(env);
    t0 = clock::now();
    const ke::StepResult r = env.step(a);
    lap(physics_s);
    env.render_observation();
    lap(render_s);
    if (r.terminated || r.truncated) {
      env.reset(seed++);
      lap(reset_s);
      ++resets;
    }
  }
  const double phys_us = 1e6 * physics_s / steps, render_us = 1e6 * render_s / steps;
  std::cout << fmt::format("carracing bench: {} steps, one core, pure-pursuit driver, seeds from 0 ({} resets)\n",
                           steps, resets);
  std::cout << fmt::format("  physics only          {:9.0f} steps/s  ({:6.1f} us/step)\n", 1e6 / phys_us, phys_us);
  std::cout << fmt::format("  96x96 frame alone                       ({:6.1f} us/frame)\n", render_us);
  std::cout << fmt::format("  physics + 96x96 frame {:9.0f} steps/s  ({:6.1f} us/step)\n", 1e6 / (phys_us + render_us),
                           phys_us + render_us);
  std::cout << fmt::format("  rendered step / physics step = {:.2f}\n", (phys_us + render_us) / phys_us);
  std::cout << fmt::format("  reset (track + world + first step) {:.2f} ms\n", 1e3 * reset_s / resets);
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

  CLI11_PARSE(app, argc, argv);
  try {
    if (*track) return cmd_track(seed);
    if (*replay) return cmd_replay(seed, actions, discrete, out, frames, frame_steps, track_file);
    if (*bench) return cmd_bench(steps);
  } catch (const std::exception& e) {
    std::cerr << "carracing: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
