// MuJoCo model loading as a locomotion task does it (env/mujoco/model.h, locomotion.h), mutated
// from Kerb's own model files; the first byte picks the task the file is loaded for. Holds: a file
// either becomes a task whose reset and a step give finite observations and reward, or is refused
// with a std::runtime_error or std::invalid_argument that names the model file.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "env/mujoco/locomotion.h"
#include "fuzz_check.h"
#include "util/file_io.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace kerb::env;
  if (size == 0) return 0;
  static const std::string path = [] {
    const auto d = std::filesystem::temp_directory_path() / ("kerb_fuzz_mujoco_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return (d / "model.xml").string();
  }();
  static const LocomotionTask tasks[] = {LocomotionTask::kHopper, LocomotionTask::kWalker2d, LocomotionTask::kHalfCheetah,
                                         LocomotionTask::kAnt};
  LocomotionConfig cfg = LocomotionConfig::defaults(tasks[data[0] % 4]);
  cfg.model_path = path;
  kerb::util::write_file_atomic(path, std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    Locomotion task(cfg);
    const std::vector<double>& obs = task.reset(1);
    for (double v : obs) FUZZ_REQUIRE(std::isfinite(v), "a loaded model resets to finite observations");
    const std::vector<double> zero(static_cast<std::size_t>(task.action_size()), 0.0);
    const LocomotionStep s = task.step(zero.data());
    FUZZ_REQUIRE(std::isfinite(s.reward), "a loaded model steps to a finite reward");
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).find(path) != std::string::npos, "a rejection names the model file");
  } catch (const std::invalid_argument& e) {
    FUZZ_REQUIRE(std::string(e.what()).find(path) != std::string::npos, "a rejection names the model file");
  }
  return 0;
}
