#pragma once
// Where a result came from: the source commit, whether the tree had uncommitted changes, and the
// versions of the libraries and compiler that built it. Written beside every run and study.
#include <string>

namespace kerb::util {

// Recorded when the binary was built (not when it runs): a study that keeps running while the
// tree moves on still names the code that made its results.
std::string source_commit();  // "unknown" outside a git checkout
bool source_dirty();          // tracked files differed from that commit at build time
// {"eigen": "3.4.0", "opencv": "4.6.0", "box2d": "2.4.1", "compiler": "..."} as a JSON object.
std::string versions_json();
// The machine a result was made on, as /proc/cpuinfo names its processor ("AMD EPYC", "Intel(R)
// Xeon(R) ..."), read when called; "unknown" where there is no such file. Speeds are figures of a
// machine, and a run may be resumed on another.
std::string cpu_model();

}  // namespace kerb::util
