// ppo-eval: the deterministic policy of a run on held-out tracks, true reward, as JSON.
//   ppo-eval --checkpoint DIR --episodes 100 [--seed BASE] [--video out.mp4] [--out eval.json]
//            [--stochastic [--sample-seed S]] [--beta-action mean|mode]
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "util/file_io.h"
#include "ppo/actor_critic.h"
#include "ppo/evaluate.h"
#include "ppo/trainer.h"
#include "util/subnormals.h"

using namespace kerb::ppo;

namespace {

std::string policy_label(const PpoConfig& cfg, bool stochastic) {
  if (stochastic) return "stochastic";
  return cfg.continuous && cfg.distribution == "beta" ? "deterministic (" + cfg.beta_action + ")" : "deterministic";
}

}  // namespace

int main(int argc, char** argv) {
  kerb::util::flush_subnormals_in_all_threads();  // the learner's arithmetic; envs keep IEEE (util/subnormals.h)
  CLI::App app{"ppo-eval: evaluate a trained run on held-out tracks"};
  std::string dir, video, out;
  int episodes = 100;
  std::uint64_t seed = 2'000'000'000ull;  // disjoint from training (seed*1000+...) and periodic eval (1e9+k)
  app.add_option("--checkpoint", dir, "run directory (holds config.yaml and model.bin)")->required();
  app.add_option("--episodes", episodes, "episodes (tracks BASE, BASE+1, ...)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "first track seed");
  app.add_option("--video", video, "record the first episode (.mp4 or .gif)");
  app.add_option("--out", out, "also write the JSON here");
  bool stochastic = false;
  std::uint64_t sample_seed = 0;
  app.add_flag("--stochastic", stochastic, "run the sampling policy instead of the deterministic one");
  app.add_option("--sample-seed", sample_seed, "seed of the action noise with --stochastic");
  std::string beta_action;
  app.add_option("--beta-action", beta_action, "a Beta policy's deterministic action, instead of the run's beta_action")
      ->check(CLI::IsMember({"mean", "mode"}));
  CLI11_PARSE(app, argc, argv);
  try {
    PpoConfig cfg = load_run_config(dir);
    if (!beta_action.empty()) cfg.beta_action = beta_action;
    const Policy policy = load_policy(dir, cfg);
    const EvalResult r = evaluate(*policy.model, cfg, episodes, seed, video, stochastic, sample_seed, policy.norm.get());
    const std::string text = kerb::env::scores_json(r, dir, cfg.env, cfg.continuous, seed, policy_label(cfg, stochastic));
    std::cout << text;
    if (!out.empty()) kerb::util::write_file_atomic(out, text);
    std::cerr << fmt::format("ppo-eval: {:.2f} +- {:.2f} over {} episodes", r.mean(), r.std(), r.returns.size());
    if (cfg.env == "carracing") std::cerr << fmt::format(", lap finished {:.0f}%", 100 * r.lap_rate());
    std::cerr << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ppo-eval: " << e.what() << "\n";
    return 1;
  }
}
