// run.json and resumes.jsonl name the machine a run was made on, as valid JSON.
#include <unistd.h>

#include <cstdlib>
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

// A run's logs compacted to FILE.gz are restored when the run resumes: the rows up to the
// checkpoint's update are kept, the .gz is gone, and later rows append to the plain file.
TEST(RunFiles, ResumingAGzippedLogRestoresItCutAtTheCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("kerb_run_files_gz_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string csv = (dir / "updates.csv").string(), plain = (dir / "eval.csv").string();
  kerb::util::write_file_atomic(csv, "update,step\n1,10\n2,20\n3,30\n");
  ASSERT_EQ(std::system(("gzip -f " + csv).c_str()), 0);
  ASSERT_FALSE(fs::exists(csv));
  kerb::util::truncate_rows(csv, 2, false);
  EXPECT_EQ(kerb::util::read_file(csv), "update,step\n1,10\n2,20\n");
  EXPECT_FALSE(fs::exists(csv + ".gz"));
  kerb::util::append_line(csv, "3,31\n");
  EXPECT_EQ(kerb::util::read_file(csv), "update,step\n1,10\n2,20\n3,31\n");

  // A plain log is cut as before, and a missing one stays missing.
  kerb::util::write_file_atomic(plain, "update,step\n1,10\n2,20\n");
  kerb::util::truncate_rows(plain, 1, false);
  EXPECT_EQ(kerb::util::read_file(plain), "update,step\n1,10\n");
  kerb::util::truncate_rows((dir / "episodes.csv").string(), 1, false);
  EXPECT_FALSE(fs::exists(dir / "episodes.csv"));
  fs::remove_all(dir);
}
