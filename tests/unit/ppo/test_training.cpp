// Short seeded Pendulum runs: learning improves the held-out return, and a run paused and resumed
// from its checkpoint ends bit for bit where the uninterrupted run ends.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "util/csv_table.h"
#include "ppo/evaluate.h"
#include "ppo/trainer.h"

using namespace kerb::ppo;
namespace fs = std::filesystem;

namespace {
PpoConfig quick() {
  PpoConfig c = defaults_for("pendulum");
  c.total_steps = 61440;
  c.eval_every = 20480;
  c.eval_episodes = 10;
  c.checkpoint_every = 20480;
  c.threads = 2;
  return c;
}
std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
std::vector<double> eval_means(const fs::path& dir) {
  std::ifstream f(dir / "eval.csv");
  std::string line;
  std::getline(f, line);
  std::vector<double> out;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (int k = 0; k < 3; ++k) std::getline(ss, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}
}  // namespace

TEST(Training, PendulumImprovesAndResumesBitForBit) {
  const fs::path root = fs::temp_directory_path() / "kerb_training_test";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  ASSERT_EQ(Trainer(quick(), a.string(), {"test"}).run(false), 0);
  const auto means = eval_means(a);
  ASSERT_EQ(means.size(), 3u);
  // A random policy scores about -1200 on Pendulum; 60k steps of PPO must have learnt something.
  EXPECT_GT(means.back(), -900.0) << "eval curve: " << means[0] << ", " << means[1] << ", " << means[2];
  EXPECT_GT(means.back(), means.front());

  ASSERT_EQ(Trainer(quick(), b.string(), {"test"}).run(false, 30000), 0);
  EXPECT_LT(eval_means(b).size(), 3u);
  // The paused run's logs compacted as a finished study's are (scripts/compact-study.sh): the
  // resume restores them, so its logs still equal the straight run's.
  ASSERT_EQ(std::system(("gzip -f " + (b / "episodes.csv").string() + " " + (b / "updates.csv").string()).c_str()), 0);
  ASSERT_EQ(Trainer(quick(), b.string(), {"test"}).run(true), 0);
  EXPECT_FALSE(fs::exists(b / "episodes.csv.gz"));
  const auto rows = [](const std::string& text) { return std::count(text.begin(), text.end(), '\n'); };
  EXPECT_EQ(rows(read(a / "updates.csv")), rows(read(b / "updates.csv")));
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));
  EXPECT_EQ(read(a / "eval.csv"), read(b / "eval.csv"));
  EXPECT_EQ(read(a / "episodes.csv"), read(b / "episodes.csv"));

  // A truncated checkpoint is refused with a message, and the run dir is left as it was.
  const std::string ck = read(b / "checkpoint.bin");
  std::ofstream(b / "checkpoint.bin", std::ios::binary) << ck.substr(0, ck.size() / 2);
  try {
    Trainer(quick(), b.string(), {"test"}).run(true);
    FAIL() << "a truncated checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
  }
  // A changed config is detected and named.
  PpoConfig other = quick();
  other.lr = 5e-4;
  std::ofstream(b / "checkpoint.bin", std::ios::binary) << ck;
  try {
    Trainer(other, b.string(), {"test"}).run(true);
    FAIL() << "a checkpoint from another config was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lr: 0.001"), std::string::npos) << e.what();
  }
  // A checkpoint from an older Kerb, whose stored config lacks a key added since (`fault` came
  // after the first long runs), resumes with that key's default.
  {
    std::uint64_t n = 0;
    std::memcpy(&n, ck.data() + 8, sizeof n);
    std::string yaml = ck.substr(16, n);
    const auto at = yaml.find("fault: none\n");
    ASSERT_NE(at, std::string::npos) << yaml;
    yaml.erase(at, std::string("fault: none\n").size());
    const std::uint64_t m = yaml.size();
    std::ofstream(b / "checkpoint.bin", std::ios::binary)
        << ck.substr(0, 8) + std::string(reinterpret_cast<const char*>(&m), sizeof m) + yaml + ck.substr(16 + n);
    EXPECT_EQ(Trainer(quick(), b.string(), {"test"}).run(true), 0);
  }
  // Counters no run of this config can have (an update count far below zero would have the resumed
  // run train for billions of updates) are refused, naming the file, before anything is written.
  {
    std::uint64_t n = 0;
    std::memcpy(&n, ck.data() + 8, sizeof n);
    const std::size_t counters = 16 + n;
    for (const long bad_update : {-5'000'000'000L, 1L << 40}) {
      std::string corrupt = ck;
      std::memcpy(corrupt.data() + counters, &bad_update, sizeof bad_update);
      std::ofstream(b / "checkpoint.bin", std::ios::binary) << corrupt;
      const std::string updates = read(b / "updates.csv");
      try {
        Trainer(quick(), b.string(), {"test"}).run(true);
        FAIL() << "a checkpoint at update " << bad_update << " was accepted";
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("counters"), std::string::npos) << e.what();
      }
      EXPECT_EQ(read(b / "updates.csv"), updates);
    }
  }
  fs::remove_all(root);
}

// The Beta policy through the whole loop: it learns Pendulum as the Gaussian does, and its samples
// (two Gamma draws per dimension on the checkpointed streams) resume bit for bit.
TEST(Training, BetaPolicyLearnsAndResumesBitForBit) {
  const fs::path root = fs::temp_directory_path() / "kerb_training_beta_test";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  PpoConfig c = quick();
  c.distribution = "beta";
  ASSERT_EQ(Trainer(c, a.string(), {"test"}).run(false), 0);
  const auto means = eval_means(a);
  ASSERT_EQ(means.size(), 3u);
  EXPECT_GT(means.back(), -900.0) << "eval curve: " << means[0] << ", " << means[1] << ", " << means[2];
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(false, 30000), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(true), 0);
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));
  EXPECT_EQ(read(a / "episodes.csv"), read(b / "episodes.csv"));
  fs::remove_all(root);
}

// The same on a MuJoCo task with the cleanrl recipe (observation normalisation included): the
// recipe learns Hopper in 40K steps (three seeds scored 291-338 without normalisation here; a
// random policy scores ~20), a resumed run rebuilds physics and normaliser from the checkpoint
// exactly, and the policy ppo-eval loads (weights and frozen normaliser from model.bin) scores what
// the run's own last evaluation scored.
TEST(Training, HopperLearnsAndResumesBitForBit) {
  PpoConfig c = defaults_for("hopper");
  apply_yaml_file(c, recipe_path("cleanrl"));
  ASSERT_TRUE(c.norm_obs);
  c.total_steps = 40960;
  c.eval_every = 8192;
  c.eval_episodes = 5;
  c.checkpoint_every = 8192;
  const fs::path root = fs::temp_directory_path() / "kerb_training_test_hopper";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  ASSERT_EQ(Trainer(c, a.string(), {"test"}).run(false), 0);
  const auto means = eval_means(a);
  ASSERT_EQ(means.size(), 5u);
  EXPECT_GT(means.back(), 200.0) << "first eval " << means.front() << ", last " << means.back();
  EXPECT_GT(means.back(), means.front() + 100.0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(false, 20000), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(true), 0);
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));
  EXPECT_EQ(read(a / "episodes.csv"), read(b / "episodes.csv"));

  const Policy p = load_policy(a.string(), c);
  ASSERT_TRUE(p.norm);
  const EvalResult e = evaluate(*p.model, c, c.eval_episodes, c.eval_seed, "", false, 0, p.norm.get());
  EXPECT_NEAR(e.mean(), means.back(), 1e-3);
  const EvalResult raw = evaluate(*p.model, c, c.eval_episodes, c.eval_seed);
  EXPECT_NE(raw.mean(), e.mean()) << "the normaliser made no difference";
  // ppo-eval --worst-video re-plays the lowest-scoring episode alone on its track: the same episode.
  const std::size_t w = e.worst(1).front();
  EXPECT_NO_THROW(kerb::env::check_replay(e, w, evaluate(*p.model, c, 1, e.seeds[w], "", false, 0, p.norm.get())));

  // model.bin cut inside the normaliser is refused, naming the file.
  const std::string m = read(a / "model.bin");
  std::ofstream(a / "model.bin", std::ios::binary) << m.substr(0, m.size() - 20);
  try {
    load_policy(a.string(), c);
    FAIL() << "a truncated normaliser was accepted";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("model.bin: observation normaliser is truncated"), std::string::npos) << err.what();
  }
  fs::remove_all(root);
}

// Dohare's recipe on the slippery Ant: a run paused and resumed across a friction change ends where
// the straight run does, and every update logs the plasticity diagnostics.
TEST(Training, SlipperyAntResumesAcrossAFrictionChangeAndLogsPlasticity) {
  PpoConfig c = defaults_for("ant");
  apply_yaml_file(c, recipe_path("dohare"));
  ASSERT_EQ(c.norm_adv_over, "batch");
  c.total_steps = 8192;
  c.friction_change_every = 3000;
  c.eval_every = 4096;
  c.eval_episodes = 2;
  c.checkpoint_every = 4096;
  const fs::path root = fs::temp_directory_path() / "kerb_training_test_slippery";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  ASSERT_EQ(Trainer(c, a.string(), {"test"}).run(false), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(false, 4096), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(true), 0);
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));
  EXPECT_EQ(read(a / "episodes.csv"), read(b / "episodes.csv"));
  EXPECT_EQ(read(a / "eval.csv"), read(b / "eval.csv"));

  const kerb::util::CsvTable t = kerb::util::read_csv_table((a / "updates.csv").string());
  for (const char* col : {"dead_frac", "approx_rank", "effective_rank", "weight_change", "abs_w_pi1", "abs_w_pi3", "abs_w_v3"})
    ASSERT_GE(t.column(col), 0) << col;
  ASSERT_EQ(t.rows.size(), 4u);
  for (const auto& r : t.rows) {
    EXPECT_GE(r[t.column("dead_frac")], 0);
    EXPECT_LE(r[t.column("dead_frac")], 1);
    EXPECT_GT(r[t.column("approx_rank")], 100);  // fresh LeCun features span most of the 256 units
    EXPECT_LE(r[t.column("approx_rank")], 256);
    EXPECT_GT(r[t.column("weight_change")], 0);
    EXPECT_NEAR(r[t.column("abs_w_pi2")], 0.0625 * std::sqrt(2 / M_PI), 0.005);  // E|N(0, 1/256)|
  }
  fs::remove_all(root);
}

// A linear log-std schedule is followed, not trained: every update's entropy is the Gaussian's at
// the scheduled log std (weight decay, which would pull a parameter towards 0, included), and a
// paused run resumes onto the same weights.
TEST(Training, LinearLogStdScheduleIsFollowedNotTrained) {
  PpoConfig c = quick();
  c.total_steps = 6 * c.num_envs * c.rollout_steps;
  c.eval_every = 0;
  c.checkpoint_every = 0;
  c.log_std_schedule = "linear";
  c.log_std_init = -0.5;
  c.log_std_final = -2.0;
  c.weight_decay = 1e-3;
  const fs::path root = fs::temp_directory_path() / "kerb_training_log_std_test";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  ASSERT_EQ(Trainer(c, a.string(), {"test"}).run(false), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(false, 2 * c.num_envs * c.rollout_steps), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(true), 0);
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));

  const kerb::util::CsvTable t = kerb::util::read_csv_table((a / "updates.csv").string());
  ASSERT_EQ(t.rows.size(), 6u);
  const double per_dim = 0.5 * (1 + std::log(2 * M_PI));  // Pendulum: one action dimension
  for (std::size_t u = 0; u < t.rows.size(); ++u) {
    const double log_std = static_cast<float>(-0.5 + (-2.0 + 0.5) * u / 6.0);
    EXPECT_NEAR(t.rows[u][t.column("entropy")], per_dim + log_std, 1e-5) << "update " << u;
  }
  c.distribution = "beta";
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.distribution = "gaussian";
  c.log_std_schedule = "cosine";
  EXPECT_THROW(validate(c), std::invalid_argument);
  fs::remove_all(root);
}

// The main job's pixel network (oneDNN's convolutions where the build has them, on two threads:
// data-parallel halves of each minibatch) is deterministic: a run paused after two updates and
// resumed ends on the uninterrupted run's weights and episodes, bit for bit.
TEST(Training, CarRacingPixelsResumeBitForBit) {
  const fs::path root = fs::temp_directory_path() / "kerb_training_carracing_test";
  fs::remove_all(root);
  const fs::path a = root / "straight", b = root / "paused";
  PpoConfig c = defaults_for("carracing");
  c.rollout_steps = 64;  // 512 steps an update
  c.total_steps = 2048;
  c.checkpoint_every = 1024;
  c.eval_every = 0;
  c.eval_episodes = 1;
  c.threads = 2;
  ASSERT_EQ(Trainer(c, a.string(), {"test"}).run(false), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(false, 1024), 0);
  ASSERT_EQ(Trainer(c, b.string(), {"test"}).run(true), 0);
  EXPECT_EQ(read(a / "model.bin"), read(b / "model.bin"));
  EXPECT_EQ(read(a / "episodes.csv"), read(b / "episodes.csv"));
  fs::remove_all(root);
}
