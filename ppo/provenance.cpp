#include "ppo/provenance.h"

#include <cstdio>

#include <Eigen/Core>
#include <box2d/b2_common.h>
#include <fmt/format.h>
#include <opencv2/core/version.hpp>

namespace kerb::ppo {
namespace {

std::string shell(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r")) {
    char buf[256];
    while (fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

const std::string kGit = "git -C " + std::string(KERB_SOURCE_DIR);

}  // namespace

std::string source_commit() {
  const std::string c = shell(kGit + " rev-parse HEAD");
  return c.empty() ? "unknown" : c;
}

bool source_dirty() { return !shell(kGit + " status --porcelain --untracked-files=no").empty(); }

std::string versions_json() {
  return fmt::format(R"({{"eigen": "{}.{}.{}", "opencv": "{}", "box2d": "{}.{}.{}", "compiler": "{}"}})",
                     EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, CV_VERSION, b2_version.major,
                     b2_version.minor, b2_version.revision, __VERSION__);
}

}  // namespace kerb::ppo
