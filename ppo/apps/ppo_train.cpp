// ppo-train: trains PPO on CarRacing (continuous by default), Pendulum or a MuJoCo locomotion task.
//   ppo-train --continuous                      CarRacing, continuous actions, defaults that learn
//   ppo-train --discrete | --env pendulum       the 5 discrete actions | Pendulum-v1
//   --config run.yaml --set key=value ...       defaults < config file < flags < --set
//   --print-config                              the resolved config, then exit
//   --seed S --steps N --threads T --out DIR    --resume DIR continues a run bit for bit
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "ppo/config.h"
#include "ppo/trainer.h"
#include "util/run_files.h"
#include "util/subnormals.h"

namespace fs = std::filesystem;
using namespace kerb::ppo;
namespace util = kerb::util;

int main(int argc, char** argv) {
  kerb::util::flush_subnormals_in_all_threads();  // the learner's arithmetic; envs keep IEEE (util/subnormals.h)
  CLI::App app{"ppo-train: PPO on CarRacing, Pendulum or a MuJoCo locomotion task"};
  bool continuous = false, discrete = false, print_config = false;
  std::string env_name, config_file, out, resume;
  std::vector<std::string> sets;
  // Numbers from the command line go through the config registry, so they meet the same type and
  // range checks as YAML and --set (no silent clamp of --steps 1e20).
  std::string seed, steps, threads, stop_after_text;
  app.add_flag("--continuous", continuous, "CarRacing with continuous actions (the default)");
  app.add_flag("--discrete", discrete, "CarRacing with the 5 discrete actions");
  app.add_option("--env", env_name, "carracing (default), pendulum, hopper, walker2d, halfcheetah or ant");
  app.add_option("--config", config_file,
                 "YAML run config, or a recipe's name: " + fmt::format("{}", fmt::join(kerb::ppo::recipe_names(), ", ")));
  app.add_option("--set", sets, "override one key: --set lr=1e-4 (repeatable)");
  app.add_flag("--print-config", print_config, "print the resolved config and exit");
  app.add_option("--seed", seed, "run seed");
  app.add_option("--steps", steps, "total agent steps");
  app.add_option("--threads", threads, "threads for envs and networks");
  app.add_option("--out", out, "run directory (default runs/<env>-<mode>-seed<S>-<time>)");
  app.add_option("--resume", resume, "continue the run in this directory from its checkpoint");
  app.add_option("--stop-after", stop_after_text, "checkpoint and exit after this many agent steps (resume later)");
  CLI11_PARSE(app, argc, argv);

  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  try {
    if (continuous && discrete) throw std::invalid_argument("--continuous and --discrete exclude each other");
    long stop_after = 0;
    if (!stop_after_text.empty()) {
      PpoConfig probe;
      try {
        set_key(probe, "total_steps", stop_after_text);  // the same integer rules
      } catch (const std::invalid_argument&) {
        throw std::invalid_argument("--stop-after needs a whole number of agent steps in [1, 1e12], got '" +
                                    stop_after_text + "'");
      }
      stop_after = probe.total_steps;
      if (stop_after < 1 || stop_after > 1'000'000'000'000)
        throw std::invalid_argument("--stop-after needs a whole number of agent steps in [1, 1e12], got '" +
                                    stop_after_text + "'");
    }
    PpoConfig cfg;
    if (!resume.empty()) {
      if (!config_file.empty() || !sets.empty() || !seed.empty() || !steps.empty() || discrete)
        throw std::invalid_argument("--resume takes the run's own config.yaml; drop --config/--set/--seed/--steps");
      cfg = load_run_config(resume);
      if (!threads.empty()) throw std::invalid_argument("--resume keeps the run's threads (results depend on them)");
    } else {
      std::string env = env_name.empty() ? "carracing" : env_name;
      cfg = defaults_for(env, !discrete);
      if (!config_file.empty()) {
        config_file = resolve_config_path(config_file);
        PpoConfig probe = cfg;
        apply_yaml_file(probe, config_file);
        if (probe.env != cfg.env && env_name.empty()) cfg = defaults_for(probe.env, !discrete);
        apply_yaml_file(cfg, config_file);
      }
      if (!env_name.empty()) cfg.env = env_name;
      if (discrete) cfg.continuous = false;
      if (!seed.empty()) set_key(cfg, "seed", seed);
      if (!steps.empty()) set_key(cfg, "total_steps", steps);
      if (!threads.empty()) set_key(cfg, "threads", threads);
      for (const auto& kv : sets) {
        const auto [key, value] = util::split_set_argument(kv);
        set_key(cfg, key, value);
      }
    }
    validate(cfg);
    if (print_config) {
      std::cout << to_yaml(cfg);
      return 0;
    }
    const std::string name = fmt::format("{}-{}-seed{}", cfg.env, cfg.continuous ? "continuous" : "discrete", cfg.seed);
    const std::string dir = resume.empty() ? util::new_run_dir(out, name) : resume;
    Trainer trainer(cfg, dir, RunInfo{command});
    util::install_pause_handlers();  // the first signal pauses at the end of the update (checkpoint, exit 75)
    return trainer.run(!resume.empty(), stop_after);
  } catch (const std::exception& e) {
    std::cerr << "ppo-train: " << e.what() << "\n";
    return 1;
  }
}
