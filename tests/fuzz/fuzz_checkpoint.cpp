// checkpoint.bin as `ppo-train --resume` reads it, mutated from a real checkpoint of a short
// Pendulum run that this target makes at start-up (the committed corpus holds one too). Holds: a
// rejected file is a std::runtime_error that names checkpoint.bin and leaves every file of the run
// directory as it was; an accepted one resumes, and what the resumed run saves loads and saves
// again to the same bytes.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_check.h"
#include "optim/adam.h"
#include "ppo/checkpoint.h"
#include "ppo/trainer.h"
#include "ppo/update.h"
#include "util/file_io.h"

namespace fs = std::filesystem;
using namespace kerb;

namespace {

ppo::PpoConfig config() {
  ppo::PpoConfig c = ppo::defaults_for("pendulum");
  c.mlp_hidden = {8};
  c.num_envs = 2;
  c.rollout_steps = 16;
  c.minibatches = 2;
  c.epochs = 1;
  c.total_steps = 64;  // two updates
  c.eval_every = 0;
  c.eval_episodes = 1;
  c.checkpoint_every = 32;
  c.threads = 1;
  return c;
}

std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = util::read_file(e.path().string());
  return files;
}

// The checkpoint bytes a run state loaded from `from` saves.
std::string resave(const std::string& from, const std::string& to) {
  const ppo::PpoConfig cfg = config();
  ppo::RunCounters counters;
  ppo::SamplingRng rng;
  std::deque<double> recent;
  ppo::RolloutCollector collector(cfg);
  ppo::ActorCritic model(collector.spec(), cfg);
  optim::Adam opt(model.params().size(), ppo::adam_config(cfg));
  const ppo::RunState s{cfg, counters, rng, recent, collector, model, opt};
  ppo::load_checkpoint(from, s);
  fs::create_directories(to);
  ppo::save_checkpoint(to, s);
  return util::read_file(to + "/checkpoint.bin");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  static const fs::path root = fs::temp_directory_path() / ("kerb_fuzz_checkpoint_" + std::to_string(::getpid()));
  static std::stringstream quiet;
  static const std::map<std::string, std::string> base = [] {
    std::cout.rdbuf(quiet.rdbuf());  // the trainer's progress lines
    const std::string dir = (root / "base").string();
    fs::remove_all(dir);
    ppo::Trainer(config(), dir, {"fuzz"}).run(false, 32);  // stops at the first checkpoint
    return snapshot(dir);
  }();
  quiet.str("");
  const std::string dir = (root / "run").string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, text] : base)
    if (name != "checkpoint.bin") util::write_file_atomic(dir + "/" + name, text);
  util::write_file_atomic(dir + "/checkpoint.bin", std::string(reinterpret_cast<const char*>(data), size));
  const auto before = snapshot(dir);
  try {
    ppo::Trainer(config(), dir, {"fuzz"}).run(true);
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).find("checkpoint.bin") != std::string::npos, "a rejection names checkpoint.bin");
    FUZZ_REQUIRE(snapshot(dir) == before, "a rejected checkpoint leaves the run directory as it was");
    return 0;
  }
  const std::string once = resave(dir, (root / "once").string());
  const std::string twice = resave((root / "once").string(), (root / "twice").string());
  FUZZ_REQUIRE(once == twice, "a resumed run's checkpoint loads and saves again to the same bytes");
  return 0;
}
