// ppo-eval: the deterministic policy of a run on held-out tracks, true reward, as JSON.
//   ppo-eval --checkpoint DIR --episodes 100 [--seed BASE] [--video out.mp4] [--worst-video worst.gif]
//            [--trace first.csv] [--worst-trace worst.csv]
//            [--out eval.json] [--threads N] [--stochastic [--sample-seed S]] [--beta-action mean|mode]
//            [--fit-value-scale]
//            [--ensemble DIR2 DIR3 ... [--ensemble-rule mean|median|nearest|value
//             [--value-scales S1 S2 ... [--value-offsets O1 O2 ...] [--value-margin M]]]]
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "ppo/actor_critic.h"
#include "ppo/evaluate.h"
#include "ppo/nn/threads.h"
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
  std::string dir, video, worst_video, trace, worst_trace, out;
  int episodes = 100;
  std::uint64_t seed = 2'000'000'000ull;  // disjoint from training (seed*1000+...) and periodic eval (1e9+k)
  app.add_option("--checkpoint", dir, "run directory (holds config.yaml and model.bin)")->required();
  app.add_option("--episodes", episodes, "episodes (tracks BASE, BASE+1, ...)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "first track seed");
  app.add_option("--video", video, "record the first episode (.mp4 or .gif)");
  app.add_option("--worst-video", worst_video, "record the lowest-scoring episode, re-played on its track (.mp4 or .gif)");
  app.add_option("--trace", trace, "write the first episode step by step as CSV (action, reward, tiles, off road, ...)");
  app.add_option("--worst-trace", worst_trace, "the same for the lowest-scoring episode, re-played on its track");
  app.add_option("--out", out, "also write the JSON here");
  bool stochastic = false;
  std::uint64_t sample_seed = 0;
  app.add_flag("--stochastic", stochastic, "run the sampling policy instead of the deterministic one");
  app.add_option("--sample-seed", sample_seed, "seed of the action noise with --stochastic");
  std::string beta_action;
  app.add_option("--beta-action", beta_action, "a Beta policy's deterministic action, instead of the run's beta_action")
      ->check(CLI::IsMember({"mean", "mode"}));
  std::vector<std::string> ensemble;
  app.add_option("--ensemble", ensemble,
                 "further run directories of the same task: drive with the average of their and --checkpoint's "
                 "deterministic actions");
  std::string ensemble_rule = "mean";
  app.add_option("--ensemble-rule", ensemble_rule,
                 "how the members' actions combine: per action dimension, mean (default; on CarRacing the better) or "
                 "median; or nearest, the one member's action nearest their mean; or value, one member drives at a "
                 "time, the one whose critic rates the observation highest (needs --value-scales)")
      ->check(CLI::IsMember({"mean", "median", "nearest", "value"}));
  bool fit_value_scale = false;
  app.add_flag("--fit-value-scale", fit_value_scale,
               "also fit the run's value scale on these episodes (true-reward units per unit of its critic's "
               "value), as value_scale in the JSON; one run, deterministic policy");
  std::vector<double> value_scales;
  app.add_option("--value-scales", value_scales,
                 "the value rule's scales, one per run in the order given (--checkpoint first), each from "
                 "--fit-value-scale");
  std::vector<double> value_offsets;
  app.add_option("--value-offsets", value_offsets,
                 "the value rule's offsets, one per run, subtracted from its scaled value (e.g. its value_mean "
                 "from --fit-value-scale, so that each run's level counts as zero)");
  double value_margin = 0;
  app.add_option("--value-margin", value_margin,
                 "the value rule's margin in true-reward units: another run takes over only when its value beats "
                 "the driver's by more")
      ->check(CLI::NonNegativeNumber);
  int threads = 1;
  app.add_option("--threads", threads,
                 "compute threads (one env at batch 1 gains little from more; several evaluations side by side "
                 "want one each)")
      ->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  kerb::nn::set_compute_threads(threads);
  if (stochastic && (!worst_video.empty() || !worst_trace.empty())) {
    std::cerr << "ppo-eval: --worst-video and --worst-trace re-play one track, which only the deterministic policy drives "
                 "the same way (the sampling policy's noise on a track depends on the tracks before it); drop --stochastic "
                 "or those\n";
    return 2;
  }
  if (fit_value_scale && (stochastic || !ensemble.empty())) {
    std::cerr << "ppo-eval: --fit-value-scale fits one run's critic on its deterministic policy; drop --stochastic "
                 "and --ensemble\n";
    return 2;
  }
  if ((!value_scales.empty() || !value_offsets.empty() || value_margin != 0) && ensemble_rule != "value") {
    std::cerr << "ppo-eval: --value-scales, --value-offsets and --value-margin are the value rule's; add --ensemble-rule value\n";
    return 2;
  }
  if (stochastic && !ensemble.empty()) {
    std::cerr << "ppo-eval: --ensemble averages deterministic actions; drop --stochastic or --ensemble\n";
    return 2;
  }
  try {
    EnsembleChoice choice(parse_ensemble_rule(ensemble_rule));
    choice.value_scales = value_scales;
    choice.value_offsets = value_offsets;
    choice.value_margin = value_margin;
    PpoConfig cfg = load_run_config(dir);
    if (!beta_action.empty()) cfg.beta_action = beta_action;
    const Policy policy = load_policy(dir, cfg);
    // The members after the first; an empty list is the one run's policy.
    std::vector<std::string> dirs{dir};
    std::vector<PpoConfig> cfgs{cfg};
    std::vector<Policy> others;
    for (const std::string& d : ensemble) {
      PpoConfig c = load_run_config(d);
      if (!beta_action.empty()) c.beta_action = beta_action;
      dirs.push_back(d);
      cfgs.push_back(c);
      others.push_back(load_policy(d, c));
    }
    check_ensemble(cfgs, dirs);
    std::vector<const Policy*> members{&policy};
    for (const Policy& p : others) members.push_back(&p);
    ValueScale value_scale;
    EnsembleDrivers drivers;
    // The scored episodes fill value_scale and drivers; a worst-track replay passes neither.
    const auto run = [&](int n, std::uint64_t first, const std::string& v, const std::string& t, ValueScale* fit,
                         EnsembleDrivers* tally) {
      if (others.empty())
        return evaluate(*policy.model, cfg, n, first, v, stochastic, sample_seed, policy.norm.get(), t, fit);
      return evaluate_ensemble(members, cfg, n, first, v, t, choice, tally);
    };
    const EvalResult r = run(episodes, seed, video, trace, fit_value_scale ? &value_scale : nullptr, &drivers);
    const bool one_driver = choice.rule == EnsembleRule::kNearest || choice.rule == EnsembleRule::kValue;
    const std::string label =
        others.empty() ? policy_label(cfg, stochastic)
                       : "deterministic, ensemble of " + std::to_string(members.size()) + " runs" +
                             (choice.rule == EnsembleRule::kMean ? "" : " (" + ensemble_rule + ")");
    std::string text = kerb::env::scores_json(r, dir, cfg.env, cfg.continuous, seed, label);
    if (!others.empty() || fit_value_scale) {
      auto j = nlohmann::ordered_json::parse(text);
      if (fit_value_scale) j["value_scale"] = value_scale.scale, j["value_mean"] = value_scale.mean_value;
      if (!others.empty()) j["ensemble"] = dirs;  // which runs drove, beside "checkpoint" (the first)
      if (choice.rule == EnsembleRule::kValue) {
        j["value_scales"] = choice.value_scales;
        if (!choice.value_offsets.empty()) j["value_offsets"] = choice.value_offsets;
        j["value_margin"] = choice.value_margin;
      }
      if (!others.empty() && one_driver) j["drivers"] = {{"steps", drivers.steps}, {"changes", drivers.changes}};
      text = j.dump(2) + "\n";
    }
    std::cout << text;
    if (!out.empty()) kerb::util::write_file_atomic(out, text);
    std::cerr << "ppo-eval: " << kerb::env::scores_summary(r, cfg.env == "carracing") << "\n";
    if (fit_value_scale)
      std::cerr << "ppo-eval: value scale " << value_scale.scale << " true-reward units per unit of value; mean scaled value "
                << value_scale.mean_value << "\n";
    if (!others.empty() && one_driver) {
      long total = 0;
      for (long n : drivers.steps) total += n;
      std::cerr << "ppo-eval: steps driven by each run:";
      for (long n : drivers.steps) std::cerr << " " << (total ? 100.0 * n / total : 0.0) << "%";
      std::cerr << "; the driver changed " << drivers.changes << " times in " << r.returns.size() << " episodes\n";
    }
    if (!worst_video.empty() || !worst_trace.empty())
      std::cerr << "ppo-eval: "
                << kerb::env::record_worst(r, worst_video, worst_trace,
                                           [&](std::uint64_t track, const std::string& v, const std::string& t) {
                                             return run(1, track, v, t, nullptr, nullptr);
                                           })
                << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ppo-eval: " << e.what() << "\n";
    return 1;
  }
}
