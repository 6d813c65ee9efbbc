#include "util/provenance.h"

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

}  // namespace kerb::util
