// Short dqn-train runs on a small network: a run paused and resumed from its checkpoint (replay
// buffer included) ends bit for bit where the uninterrupted run ends; without the buffer it
// resumes and refills; bad checkpoints and configs are refused by name; dqn-eval scores the result.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_run.h"
#include "dqn/trainer.h"
#include "util/csv_table.h"
#include "util/file_io.h"

using namespace kerb::dqn;
namespace fs = std::filesystem;

namespace {

DqnConfig small() {
  DqnConfig c;
  c.total_steps = 1000;
  c.num_envs = 2;
  c.threads = 2;
  c.cnn_width = 0.25;
  c.hidden = 32;
  c.buffer_size = 2000;
  c.learning_starts = 200;
  c.target_sync_every = 200;
  c.eval_every = 500;
  c.eval_episodes = 1;
  c.checkpoint_every = 500;
  c.no_progress_steps = 40;  // short episodes, so some end inside the run
  return c;
}

std::string read(const fs::path& p) { return kerb::util::read_file(p.string()); }

// updates.csv without its timing columns (time_s, steps_per_s).
std::vector<std::vector<double>> untimed(const fs::path& p) {
  auto t = kerb::util::read_csv_table(p.string());
  const int a = t.column("time_s"), b = t.column("steps_per_s");
  for (auto& r : t.rows) r[a] = r[b] = 0;
  return t.rows;
}

}  // namespace

TEST(DqnTraining, APausedRunResumesBitForBit) {
  const fs::path root = fs::temp_directory_path() / "kerb_dqn_training_test";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  ASSERT_EQ(Trainer(small(), a.string(), {"test"}).run(false), 0);
  ASSERT_EQ(Trainer(small(), b.string(), {"test"}).run(false, 600), 0);
  ASSERT_EQ(Trainer(small(), b.string(), {"test"}).run(true), 0);
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));
  EXPECT_EQ(read(a / "eval.csv"), read(b / "eval.csv"));
  EXPECT_EQ(read(a / "episodes.csv"), read(b / "episodes.csv"));
  const auto rows = untimed(a / "updates.csv");
  EXPECT_EQ(rows, untimed(b / "updates.csv"));
  ASSERT_EQ(rows.size(), 1u);  // one row per 1000 agent steps
  const auto t = kerb::util::read_csv_table((a / "updates.csv").string());
  EXPECT_GT(t.col("grad_steps").back(), 0);
  EXPECT_EQ(kerb::util::read_csv_table((a / "eval.csv").string()).rows.size(), 2u);
  for (const char* f : {"config.yaml", "run.json", "curve.png", "checkpoint.bin"}) EXPECT_TRUE(fs::exists(a / f)) << f;

  // A truncated checkpoint is refused by name, and the run directory keeps its files.
  const std::string ck = read(b / "checkpoint.bin");
  std::ofstream(b / "checkpoint.bin", std::ios::binary) << ck.substr(0, ck.size() / 2);
  const std::string eval_before = read(b / "eval.csv");
  try {
    Trainer(small(), b.string(), {"test"}).run(true);
    FAIL() << "a truncated checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(b / "eval.csv"), eval_before);
  // Another config is refused.
  std::ofstream(b / "checkpoint.bin", std::ios::binary) << ck;
  DqnConfig other = small();
  other.lr = 3e-4;
  EXPECT_THROW(Trainer(other, b.string(), {"test"}).run(true), std::runtime_error);

  // dqn-eval scores the run on held-out tracks.
  const auto r = kerb::test::run_cli(KERB_DQN_EVAL_BIN, "--checkpoint " + a.string() + " --episodes 2");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{'), r.out.rfind('}') - r.out.find('{') + 1));
  EXPECT_EQ(j["returns"].size(), 2u);
  EXPECT_EQ(j["first_seed"], 2'000'000'000ull);
}

TEST(DqnTraining, WithoutTheReplayInTheCheckpointAResumeRefillsIt) {
  const fs::path dir = fs::temp_directory_path() / "kerb_dqn_noreplay_test";
  fs::remove_all(dir);
  DqnConfig c = small();
  c.checkpoint_replay = false;
  ASSERT_EQ(Trainer(c, dir.string(), {"test"}).run(false, 600), 0);
  const auto size_with = fs::file_size(dir / "checkpoint.bin");
  ASSERT_EQ(Trainer(c, dir.string(), {"test"}).run(true), 0);
  const auto t = kerb::util::read_csv_table((dir / "updates.csv").string());
  EXPECT_EQ(t.col("step").back(), 1000);
  EXPECT_LT(size_with, 2'000'000u);  // weights, optimizer and envs only: no 2000 frames of 7 KB
  EXPECT_NE(kerb::util::read_file((dir / "resumes.jsonl").string()).find("\"step\": 600"), std::string::npos);
}

TEST(DqnTraining, TheCommandRefusesBadInputByName) {
  using kerb::test::run_cli;
  auto r = run_cli(KERB_DQN_TRAIN_BIN, "--set batch_sise=64 --print-config");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("did you mean 'batch_size'"), std::string::npos) << r.out;
  r = run_cli(KERB_DQN_TRAIN_BIN, "--steps 100000000000000000000 --print-config");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("total_steps"), std::string::npos) << r.out;
  r = run_cli(KERB_DQN_TRAIN_BIN, "--set n_step=0 --print-config");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("n_step"), std::string::npos) << r.out;
  r = run_cli(KERB_DQN_TRAIN_BIN, "--set learning_starts=300000 --print-config");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("buffer_size"), std::string::npos) << r.out;
  r = run_cli(KERB_DQN_TRAIN_BIN, "--set lr=1e-4 --print-config");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("double_dqn: true"), std::string::npos) << r.out;
}
