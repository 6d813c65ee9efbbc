#pragma once
// Gymnasium's own v4 MuJoCo output (tests/data/mujoco-vectors) for the locomotion tests.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/mujoco/locomotion.h"

namespace kerb::test {

struct TaskFiles {
  env::LocomotionTask task;
  std::string stem;  // file prefix: hopper, walker2d, half_cheetah, ant
};
const std::vector<TaskFiles>& all_tasks();

std::string mujoco_vectors_path(const std::string& name);
// One JSON value per line (parsed once per file, cached).
const std::vector<nlohmann::json>& jsonl(const std::string& name);
const nlohmann::json& json_file(const std::string& name);
std::vector<double> doubles(const nlohmann::json& array);

}  // namespace kerb::test
