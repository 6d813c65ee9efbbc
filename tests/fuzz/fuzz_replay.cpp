// DQN's replay buffer as checkpoint.bin stores it (FrameReplay::save), on a small shape (2 envs,
// 32 transitions each, 16-byte frames, stack 4, 3-step returns). The target appends the section's
// checksum to the input, so mutations reach what a load accepts, not only the checksum test.
// Holds: bad contents are a std::runtime_error naming the replay; an accepted buffer samples,
// gathers and rebuilds stacks (under ASan: without reading outside the buffer), its batches have
// finite returns, discounts in [0, 1] and weights in (0, 1], it takes new steps, and it saves and
// loads again to the same bytes. KERB_FUZZ_WRITE_SEED=FILE writes the seed input (a buffer filled
// by scripted episodes, terminated and truncated, past one ring wrap) to FILE and exits.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dqn/replay.h"
#include "fuzz_check.h"

using namespace kerb;

namespace {

dqn::ReplayConfig shape() {
  dqn::ReplayConfig c;
  c.num_envs = 2;
  c.capacity = 64;
  c.stack = 4;
  c.frame_bytes = 16;
  c.n_step = 3;
  return c;
}

std::string payload(const dqn::FrameReplay& r) {
  std::ostringstream out;
  util::BinaryWriter w(out);
  r.save(w);
  return out.str();
}

// Episodes of 5..20 steps on both envs, every third one truncated, 100 steps each, with priorities
// updated on the way: the ring wraps three times.
std::string seed_input() {
  dqn::FrameReplay r(shape());
  std::mt19937_64 rng(7);
  std::vector<std::uint8_t> obs(r.obs_bytes());
  auto fill = [&](std::uint8_t v) { std::fill(obs.begin(), obs.end(), v); };
  int episode[2] = {0, 0}, left[2] = {0, 0};
  std::uint8_t frame = 0;
  dqn::ReplayBatch b;
  for (int t = 0; t < 100; ++t)
    for (int e = 0; e < 2; ++e) {
      if (left[e] == 0) {
        fill(++frame);
        r.start_episode(e, obs.data());
        left[e] = 5 + static_cast<int>(rng() % 16);
        ++episode[e];
      }
      const bool end = --left[e] == 0;
      fill(++frame);
      r.add_step(e, static_cast<int>(rng() % 5), static_cast<float>(rng() % 7) - 3, end && episode[e] % 3 != 0,
                 end && episode[e] % 3 == 0, obs.data());
      if (r.size() > 8 && t % 10 == 0) {
        r.sample(4, 0.5, rng, b);
        const std::vector<float> td{0.5f, 2.f, 0.1f, 1.f};
        r.update_priorities(b.index, td);
      }
    }
  return payload(r);
}

void check_batch(const dqn::ReplayBatch& b) {
  for (std::size_t i = 0; i < b.index.size(); ++i) {
    FUZZ_REQUIRE(std::isfinite(b.ret[i]), "a sampled return is finite");
    FUZZ_REQUIRE(b.discount[i] >= 0 && b.discount[i] <= 1, "a sampled discount is in [0, 1]");
    FUZZ_REQUIRE(b.weight[i] > 0 && b.weight[i] <= 1, "an importance weight is in (0, 1]");
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* out = std::getenv("KERB_FUZZ_WRITE_SEED")) {
    std::ofstream(out, std::ios::binary) << seed_input();
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::ostringstream file;
  util::BinaryWriter w(file);
  w.bytes(data, size);
  w.finish("replay");
  dqn::FrameReplay r(shape());
  try {
    std::istringstream in(file.str());
    util::BinaryReader reader(in, "the replay");
    r.load(reader);
    reader.finish();
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).find("replay") != std::string::npos, "a rejection names the replay");
    return 0;
  }
  std::mt19937_64 rng(1);
  dqn::ReplayBatch b;
  if (r.size() > 0) {
    r.sample(8, 0.5, rng, b);
    check_batch(b);
    r.gather(b.index, b);
    check_batch(b);
  }
  std::vector<std::uint8_t> obs(r.obs_bytes(), 9);
  for (int e = 0; e < 2; ++e) {
    for (long j = std::max(0L, r.entries(e) - 32); j < r.entries(e); ++j) r.stack_of(e, j, obs.data());
  }
  const std::string saved = payload(r);
  dqn::FrameReplay again(shape());
  std::istringstream in(saved);
  util::BinaryReader reader(in, "the replay");
  again.load(reader);  // what a buffer saves loads (a rejection would escape here and abort)
  FUZZ_REQUIRE(payload(again) == saved, "a loaded buffer saves and loads to the same bytes");
  // And it goes on: a step on each env (an episode started where none is open).
  for (int e = 0; e < 2; ++e) {
    try {
      r.start_episode(e, obs.data());
    } catch (const std::logic_error&) {  // an episode is open: step it
    }
    r.add_step(e, 1, 0.5f, false, false, obs.data());
  }
  if (r.size() > 0) {
    r.sample(8, 0.5, rng, b);
    check_batch(b);
  }
  return 0;
}
