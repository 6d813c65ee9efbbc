// dqn-train: Double DQN with prioritized replay on CarRacing's five actions (the report's pipeline).
//   dqn-train                                   defaults (dqn/config.h)
//   --config run.yaml --set key=value ...       defaults < config file < flags < --set
//   --print-config                              the resolved config, then exit
//   --seed S --steps N --threads T --out DIR    --resume DIR continues a run (bit for bit with its replay)
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dqn/config.h"
#include "dqn/trainer.h"
#include "util/run_files.h"
#include "util/subnormals.h"

using namespace kerb::dqn;
namespace util = kerb::util;

int main(int argc, char** argv) {
  kerb::util::flush_subnormals_in_all_threads();  // the learner's arithmetic; envs keep IEEE (util/subnormals.h)
  CLI::App app{"dqn-train: Double DQN with prioritized replay on CarRacing's five discrete actions"};
  bool print_config = false;
  std::string config_file, out, resume;
  std::vector<std::string> sets;
  std::string seed, steps, threads, stop_after_text;  // through the registry's integer checks
  app.add_option("--config", config_file, "YAML run config");
  app.add_option("--set", sets, "override one key: --set lr=1e-4 (repeatable)");
  app.add_flag("--print-config", print_config, "print the resolved config and exit");
  app.add_option("--seed", seed, "run seed");
  app.add_option("--steps", steps, "total agent steps");
  app.add_option("--threads", threads, "threads for envs and networks");
  app.add_option("--out", out, "run directory (default runs/dqn-carracing-seed<S>-<time>)");
  app.add_option("--resume", resume, "continue the run in this directory from its checkpoint");
  app.add_option("--stop-after", stop_after_text, "checkpoint and exit after this many agent steps (resume later)");
  CLI11_PARSE(app, argc, argv);

  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  try {
    long stop_after = 0;
    if (!stop_after_text.empty()) {
      DqnConfig probe;
      try {
        set_key(probe, "total_steps", stop_after_text);
      } catch (const std::invalid_argument&) {
        probe.total_steps = 0;
      }
      if (probe.total_steps < 1 || probe.total_steps > 1'000'000'000'000)
        throw std::invalid_argument("--stop-after needs a whole number of agent steps in [1, 1e12], got '" +
                                    stop_after_text + "'");
      stop_after = probe.total_steps;
    }
    DqnConfig cfg;
    if (!resume.empty()) {
      if (!config_file.empty() || !sets.empty() || !seed.empty() || !steps.empty() || !threads.empty())
        throw std::invalid_argument("--resume takes the run's own config.yaml; drop --config/--set/--seed/--steps/--threads");
      cfg = load_run_config(resume);
    } else {
      if (!config_file.empty()) apply_yaml_file(cfg, config_file);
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
    const std::string name = fmt::format("dqn-{}-seed{}", cfg.env, cfg.seed);
    const std::string dir = resume.empty() ? util::new_run_dir(out, name) : resume;
    Trainer trainer(cfg, dir, RunInfo{command});
    util::install_pause_handlers();  // the first signal pauses at the next step (checkpoint, exit 75)
    return trainer.run(!resume.empty(), stop_after);
  } catch (const std::exception& e) {
    std::cerr << "dqn-train: " << e.what() << "\n";
    return 1;
  }
}
