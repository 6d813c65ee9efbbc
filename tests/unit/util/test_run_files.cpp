// run.json and resumes.jsonl name the machine a run was made on, as valid JSON.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "util/provenance.h"
#include "util/run_files.h"

namespace fs = std::filesystem;

TEST(RunFiles, RunJsonAndResumesNameTheCpu) {
  const fs::path dir = fs::temp_directory_path() / ("kerb_run_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  kerb::util::write_run_json(dir.string(), "ppo-train --continuous", "a model");
  kerb::util::append_resume(dir.string(), "ppo-train --resume x", 3, 3072);
  const auto run = nlohmann::json::parse(kerb::util::read_file((dir / "run.json").string()));
  const std::string cpu = kerb::util::cpu_model();
  EXPECT_FALSE(cpu.empty());
  EXPECT_EQ(run.at("cpu").get<std::string>(), cpu);
  EXPECT_GE(run.at("hardware_threads").get<int>(), 1);
  std::ifstream f(dir / "resumes.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  const auto resume = nlohmann::json::parse(line);
  EXPECT_EQ(resume.at("cpu").get<std::string>(), cpu);
  EXPECT_EQ(resume.at("step").get<long>(), 3072);
#if defined(__linux__) && defined(__x86_64__)
  EXPECT_NE(cpu, "unknown");  // x86 Linux names its processor in /proc/cpuinfo
#endif
  fs::remove_all(dir);
}
