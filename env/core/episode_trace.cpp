#include "env/core/episode_trace.h"

#include <fmt/format.h>

#include "util/file_io.h"

namespace kerb::env {

EpisodeTrace::EpisodeTrace(std::string path, const EnvSpec& spec) : path_(std::move(path)) {
  std::string header = "step";
  if (spec.discrete()) {
    header += ",action";
  } else {
    action_width_ = spec.action_dim;
    const bool named = spec.action_names.size() == static_cast<std::size_t>(action_width_);
    for (int j = 0; j < action_width_; ++j) header += named ? "," + spec.action_names[j] : fmt::format(",a{}", j);
  }
  csv_ = header + ",reward,tiles_visited,off_road,wrong_way,standing,tiles_skipped\n";
}

void EpisodeTrace::on_result(int episode_index, const float* action, const EnvStep& r) {
  if (episode_index != episode_) return;
  csv_ += fmt::format("{}", steps_++);
  for (int j = 0; j < action_width_; ++j) csv_ += fmt::format(",{}", action[j]);
  csv_ += fmt::format(",{},{},{:d},{:d},{:d},{}\n", r.true_reward, r.tiles_visited, r.off_road, r.wrong_way, r.standing,
                      r.tiles_skipped);
}

void EpisodeTrace::on_end(int episode_index) {
  if (episode_index == episode_) util::write_file_atomic(path_, csv_);
}

void EpisodeTrace::attach(EpisodeObserver& observer, int episode) {
  episode_ = episode;
  auto chain_result = observer.on_result;
  observer.on_result = [this, chain_result](int ep, const float* action, const EnvStep& r) {
    if (chain_result) chain_result(ep, action, r);
    on_result(ep, action, r);
  };
  auto chain_end = observer.on_end;
  observer.on_end = [this, chain_end](int ep) {
    if (chain_end) chain_end(ep);
    on_end(ep);
  };
}

std::unique_ptr<EpisodeTrace> trace_episode(const std::string& path, const EnvSpec& spec, EpisodeObserver& observer) {
  if (path.empty()) return nullptr;
  auto trace = std::make_unique<EpisodeTrace>(path, spec);
  trace->attach(observer);
  return trace;
}

}  // namespace kerb::env
