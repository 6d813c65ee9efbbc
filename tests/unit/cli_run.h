#pragma once
// Running one of Kerb's commands from a test: its exit status and everything it printed, and a
// scratch folder for its files.
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace kerb::test {

struct CliRun {
  int status;  // as pclose returns it: 0 for a clean exit
  std::string out;
};

inline CliRun run_cli(const std::string& binary, const std::string& args) {
  const std::string cmd = binary + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  return {pclose(p), out};
}

inline std::filesystem::path scratch_file(const std::string& folder, const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace kerb::test
