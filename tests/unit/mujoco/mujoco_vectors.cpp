#include "mujoco_vectors.h"

#include <fstream>
#include <map>
#include <stdexcept>

namespace kerb::test {

const std::vector<TaskFiles>& all_tasks() {
  static const std::vector<TaskFiles> t = {{env::LocomotionTask::kHopper, "hopper"},
                                           {env::LocomotionTask::kWalker2d, "walker2d"},
                                           {env::LocomotionTask::kHalfCheetah, "half_cheetah"},
                                           {env::LocomotionTask::kAnt, "ant"}};
  return t;
}

std::string mujoco_vectors_path(const std::string& name) { return std::string(KERB_MUJOCO_VECTORS_DIR) + "/" + name; }

const std::vector<nlohmann::json>& jsonl(const std::string& name) {
  static std::map<std::string, std::vector<nlohmann::json>> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  std::ifstream f(mujoco_vectors_path(name));
  if (!f) throw std::runtime_error("missing reference vector " + mujoco_vectors_path(name));
  std::vector<nlohmann::json> rows;
  std::string line;
  while (std::getline(f, line))
    if (!line.empty()) rows.push_back(nlohmann::json::parse(line));
  return cache[name] = std::move(rows);
}

const nlohmann::json& json_file(const std::string& name) {
  static std::map<std::string, nlohmann::json> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  std::ifstream f(mujoco_vectors_path(name));
  if (!f) throw std::runtime_error("missing reference vector " + mujoco_vectors_path(name));
  return cache[name] = nlohmann::json::parse(f);
}

std::vector<double> doubles(const nlohmann::json& array) { return array.get<std::vector<double>>(); }

}  // namespace kerb::test
