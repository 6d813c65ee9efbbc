#include "util/provenance.h"

#include <fstream>
#include <string>

#include "util/eigen.h"
#include <box2d/b2_common.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <opencv2/core/version.hpp>

#include "kerb_build_info.h"  // generated at build time by cmake/KerbBuildInfo.cmake

namespace kerb::util {

std::string source_commit() { return KERB_BUILD_COMMIT; }

bool source_dirty() { return KERB_BUILD_DIRTY != 0; }

std::string versions_json() {
  return fmt::format(R"({{"eigen": "{}.{}.{}", "opencv": "{}", "box2d": "{}.{}.{}", "mujoco": "{}", "compiler": "{}"}})",
                     EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, CV_VERSION, b2_version.major,
                     b2_version.minor, b2_version.revision, mj_versionString(), __VERSION__);
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    std::string name = line.substr(colon + 1);
    name.erase(0, name.find_first_not_of(" \t"));
    std::string clean;  // a JSON string as it is: no quote, backslash or control character
    for (char c : name)
      if (c != '"' && c != '\\' && static_cast<unsigned char>(c) >= 0x20) clean += c;
    return clean.empty() ? "unknown" : clean;
  }
  return "unknown";
}

}  // namespace kerb::util
