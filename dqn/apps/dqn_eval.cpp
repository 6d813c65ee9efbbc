// dqn-eval: the greedy policy of a DQN run on held-out tracks, true reward, as JSON (ppo-eval's
// fields, on the same default tracks).
//   dqn-eval --checkpoint DIR --episodes 100 [--seed BASE] [--video out.mp4] [--worst-video worst.gif]
//            [--trace first.csv] [--worst-trace worst.csv]
//            [--out eval.json] [--threads N]
#include <iostream>

#include <CLI/CLI.hpp>

#include "dqn/evaluate.h"
#include "dqn/trainer.h"
#include "ppo/nn/threads.h"
#include "util/file_io.h"
#include "util/subnormals.h"

using namespace kerb::dqn;

int main(int argc, char** argv) {
  kerb::util::flush_subnormals_in_all_threads();  // the learner's arithmetic; envs keep IEEE (util/subnormals.h)
  CLI::App app{"dqn-eval: evaluate a trained DQN run on held-out tracks"};
  std::string dir, video, worst_video, trace, worst_trace, out;
  int episodes = 100;
  std::uint64_t seed = 2'000'000'000ull;  // ppo-eval's: disjoint from training and periodic evaluation tracks
  app.add_option("--checkpoint", dir, "run directory (holds config.yaml and model.bin)")->required();
  app.add_option("--episodes", episodes, "episodes (tracks BASE, BASE+1, ...)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "first track seed");
  app.add_option("--video", video, "record the first episode (.mp4 or .gif)");
  app.add_option("--worst-video", worst_video, "record the lowest-scoring episode, re-played on its track (.mp4 or .gif)");
  app.add_option("--trace", trace, "write the first episode step by step as CSV (action, reward, tiles, off road, ...)");
  app.add_option("--worst-trace", worst_trace, "the same for the lowest-scoring episode, re-played on its track");
  app.add_option("--out", out, "also write the JSON here");
  int threads = 1;
  app.add_option("--threads", threads,
                 "compute threads (one env at batch 1 gains little from more; several evaluations side by side "
                 "want one each)")
      ->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  kerb::nn::set_compute_threads(threads);
  try {
    const DqnConfig cfg = load_run_config(dir);
    const auto q = load_network(dir, cfg);
    const kerb::env::EpisodeScores r = evaluate(*q, cfg, episodes, seed, video, trace);
    const std::string text = kerb::env::scores_json(r, dir, cfg.env, false, seed, "greedy");
    std::cout << text;
    if (!out.empty()) kerb::util::write_file_atomic(out, text);
    std::cerr << "dqn-eval: " << kerb::env::scores_summary(r, true) << "\n";
    if (!worst_video.empty() || !worst_trace.empty())
      std::cerr << "dqn-eval: "
                << kerb::env::record_worst(r, worst_video, worst_trace,
                                           [&](std::uint64_t track, const std::string& v, const std::string& t) {
                                             return evaluate(*q, cfg, 1, track, v, t);
                                           })
                << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dqn-eval: " << e.what() << "\n";
    return 1;
  }
}
