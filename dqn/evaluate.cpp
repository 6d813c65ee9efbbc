#include "dqn/evaluate.h"

#include <fstream>
#include <stdexcept>

#include "env/carracing/carracing_agent_env.h"
#include "env/core/episode_trace.h"
#include "env/core/video.h"

namespace kerb::dqn {

std::unique_ptr<env::Env> make_env(const DqnConfig& cfg, bool for_evaluation) {
  env::PipelineConfig p;
  p.car.continuous = false;
  p.frame_skip = cfg.frame_skip;
  p.stack = cfg.frame_stack;
  p.zoom_frames = cfg.zoom_frames;
  env::TrainingAids aids;
  if (!for_evaluation) {
    aids.no_progress_steps = cfg.no_progress_steps;
    aids.grass_penalty = cfg.grass_penalty;
    aids.reward_clip = cfg.reward_clip;
  }
  return std::make_unique<env::CarRacingEnv>(p, aids);
}

std::unique_ptr<QNetwork> make_network(const DqnConfig& cfg, std::uint64_t seed) {
  const auto probe = make_env(cfg, true);
  const env::EnvSpec& spec = probe->spec();
  return std::make_unique<QNetwork>(nn::Shape{spec.obs_shape[0], spec.obs_shape[1], spec.obs_shape[2]},
                                    spec.num_actions, cfg.cnn_width, cfg.hidden, seed);
}

std::unique_ptr<QNetwork> load_network(const std::string& dir, const DqnConfig& cfg) {
  auto q = make_network(cfg, cfg.seed);
  const std::string path = dir + "/model.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("no model.bin in '" + dir + "'");
  try {
    q->load_weights(in);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return q;
}

env::EpisodeScores evaluate(QNetwork& q, const DqnConfig& cfg, int episodes, std::uint64_t seed_base,
                            const std::string& video, const std::string& trace) {
  auto e = make_env(cfg, true);
  auto* car = dynamic_cast<env::CarRacingEnv*>(e.get());
  const env::ActFn greedy = [&](const std::uint8_t* obs, float* action) {
    q.load_obs(obs, 1);
    Eigen::Index a = 0;
    q.forward(false).row(0).maxCoeff(&a);
    action[0] = static_cast<float>(a);
  };
  std::unique_ptr<env::VideoRecorder> rec;
  env::EpisodeObserver observer;
  if (!video.empty() && car) {
    observer.on_start = [&](int ep) {
      if (ep == 0) rec = std::make_unique<env::VideoRecorder>(video, env::kVideoW, env::kVideoH, 50.0 / cfg.frame_skip);
    };
    observer.on_step = [&](int) {
      if (rec) rec->add(car->car_racing().render_frame());
    };
    observer.on_end = [&](int) {
      if (rec) rec->close();
      rec.reset();
    };
  }
  const auto steps = env::trace_episode(trace, e->spec(), observer);
  return env::play_episodes(*e, episodes, seed_base, greedy, observer);
}

}  // namespace kerb::dqn
