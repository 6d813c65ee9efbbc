// The replay memory: n-step returns cut at episode ends (terminated: no bootstrap; truncated:
// bootstrap from the final observation), stacks rebuilt from single frames equal to the stacks the
// pipeline produced (episode starts and ring wrap included), and what is sampleable when.
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "dqn/replay.h"
#include "env/carracing/carracing_agent_env.h"
#include "util/file_io.h"

using namespace kerb::dqn;

namespace {

// A stack of one-byte frames, oldest first, as FrameStack makes them.
struct Stacker {
  int n;
  std::vector<std::uint8_t> s;
  std::vector<std::uint8_t> reset(std::uint8_t f) { return s.assign(n, f), s; }
  std::vector<std::uint8_t> push(std::uint8_t f) {
    s.erase(s.begin());
    s.push_back(f);
    return s;
  }
};

ReplayConfig tiny(int n_step, long capacity = 100) {
  ReplayConfig c;
  c.num_envs = 1, c.capacity = capacity, c.stack = 2, c.frame_bytes = 1, c.n_step = n_step, c.gamma = 0.5;
  c.prioritized = false;
  return c;
}

// Loads a replay section given without its checksum, as checkpoint.bin holds it: the checksum
// appended, read back through the checkpoint's reader.
void load_section(FrameReplay& rp, const std::string& payload) {
  std::ostringstream file;
  kerb::util::BinaryWriter w(file);
  w.bytes(payload.data(), payload.size());
  w.finish("replay");
  std::istringstream in(file.str());
  kerb::util::BinaryReader r(in, "the replay");
  rp.load(r);
  r.finish();
}

}  // namespace

TEST(FrameReplay, NStepReturnsStopAtTerminationAndBootstrapFromTheFinalObservationOnTruncation) {
  FrameReplay rp(tiny(3));
  Stacker st{2, {}};
  // Episode 1: frames 10, 11, 12, 13; rewards 1, 2, 4; terminated on the third step.
  rp.start_episode(0, st.reset(10).data());
  rp.add_step(0, 0, 1, false, false, st.push(11).data());
  rp.add_step(0, 1, 2, false, false, st.push(12).data());
  rp.add_step(0, 2, 4, true, false, st.push(13).data());
  // Episode 2: frames 20..25; rewards 1, 1, 1, 1, 8; truncated on the fifth step.
  rp.start_episode(0, st.reset(20).data());
  for (int k = 1; k <= 5; ++k) rp.add_step(0, 3, k == 5 ? 8.f : 1.f, false, k == 5, st.push(20 + k).data());
  // Entries: 0-2 steps of episode 1, 3 its final obs, 4-8 steps of episode 2, 9 its final obs.
  EXPECT_EQ(rp.size(), 8u);
  std::vector<std::uint64_t> idx;
  for (long e : {0, 1, 2, 4, 5, 6, 7, 8}) idx.push_back(rp.index_of(0, e));
  ReplayBatch b;
  rp.gather(idx, b);
  struct Want {
    float ret, discount;
    std::uint8_t obs0, obs1, next0, next1;
  };
  const Want want[] = {
      {1 + 0.5f * 2 + 0.25f * 4, 0, 10, 10, 0, 0},  // three steps, the last terminates: no bootstrap
      {2 + 0.5f * 4, 0, 10, 11, 0, 0},
      {4, 0, 11, 12, 0, 0},
      {1 + 0.5f + 0.25f, 0.125f, 20, 20, 22, 23},   // full three steps: bootstrap from entry 7
      {1 + 0.5f + 0.25f, 0.125f, 20, 21, 23, 24},
      {1 + 0.5f + 0.25f * 8, 0.125f, 21, 22, 24, 25},  // truncated at its third step: the final obs
      {1 + 0.5f * 8, 0.25f, 22, 23, 24, 25},
      {8, 0.5f, 23, 24, 24, 25},
  };
  for (std::size_t i = 0; i < idx.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_FLOAT_EQ(b.ret[i], want[i].ret);
    EXPECT_FLOAT_EQ(b.discount[i], want[i].discount);
    EXPECT_EQ(b.obs[2 * i], want[i].obs0);
    EXPECT_EQ(b.obs[2 * i + 1], want[i].obs1);
    EXPECT_EQ(b.next_obs[2 * i], want[i].next0);
    EXPECT_EQ(b.next_obs[2 * i + 1], want[i].next1);
  }
  EXPECT_EQ(b.action[0], 0);
  EXPECT_EQ(b.action[2], 2);
  EXPECT_EQ(b.action[5], 3);
  // Final observations are not transitions.
  EXPECT_THROW(rp.gather(std::vector<std::uint64_t>{rp.index_of(0, 3)}, b), std::out_of_range);
}

TEST(FrameReplay, ATransitionIsSampleableOnceItsNStepsAreStored) {
  FrameReplay rp(tiny(3));
  Stacker st{2, {}};
  rp.start_episode(0, st.reset(1).data());
  rp.add_step(0, 0, 1, false, false, st.push(2).data());
  rp.add_step(0, 0, 1, false, false, st.push(3).data());
  EXPECT_EQ(rp.size(), 0u);
  rp.add_step(0, 0, 1, false, false, st.push(4).data());
  EXPECT_EQ(rp.size(), 1u);
  EXPECT_GT(rp.priority(rp.index_of(0, 0)), 0);
  EXPECT_EQ(rp.priority(rp.index_of(0, 1)), 0);
  EXPECT_THROW(rp.add_step(0, 0, NAN, false, false, st.push(5).data()), std::invalid_argument);
  EXPECT_THROW(rp.start_episode(0, st.reset(9).data()), std::logic_error);  // in the middle of one
}

TEST(FrameReplay, RingWrapRetiresTransitionsWhoseStacksWereOverwritten) {
  const long cap = 12;
  FrameReplay rp(tiny(1, cap));
  Stacker st{2, {}};
  rp.start_episode(0, st.reset(0).data());
  for (int k = 1; k <= 40; ++k) rp.add_step(0, 0, 1, false, false, st.push(static_cast<std::uint8_t>(k)).data());
  // Entries 29..40 are in the ring; 29 lost its older frame (28) and 40 awaits its next step.
  EXPECT_EQ(rp.size(), static_cast<std::size_t>(cap - 2));
  std::vector<std::uint8_t> s(2);
  for (long e = 30; e < 40; ++e) {
    rp.stack_of(0, e, s.data());
    EXPECT_EQ(s[0], e - 1);
    EXPECT_EQ(s[1], e);
  }
  EXPECT_THROW(rp.stack_of(0, 28, s.data()), std::out_of_range);
}

// With a stack of 4, the first push past the ring's end overwrites entry 0, which the stacks of
// entries 1, 2 and 3 repeat: all three must stop being sampleable, not only entry 3.
TEST(FrameReplay, TheFirstRingWrapRetiresEveryStackThatHeldTheOverwrittenFrame) {
  const long cap = 12;
  ReplayConfig c = tiny(1, cap);
  c.stack = 4;
  for (int pushes = 1; pushes <= 6; ++pushes) {
    FrameReplay rp(c);
    Stacker st{4, {}};
    rp.start_episode(0, st.reset(0).data());
    for (int k = 1; k < cap + pushes; ++k) rp.add_step(0, 0, 1, false, false, st.push(static_cast<std::uint8_t>(k)).data());
    std::vector<std::uint8_t> s(4);
    const long head = rp.entries(0);
    for (long e = head - cap; e < head - 1; ++e) {
      if (rp.priority(rp.index_of(0, e)) == 0) continue;
      rp.stack_of(0, e, s.data());
      for (int r = 0; r < 4; ++r) EXPECT_EQ(s[r], std::max(0L, e - 3 + r)) << "entry " << e << " after " << pushes;
    }
    EXPECT_EQ(rp.size(), static_cast<std::size_t>(cap - 4)) << pushes;  // 3 broken stacks, and the newest awaits its step
  }
}

// A checkpoint's buffer (checksum intact) whose sampleable transition would read an entry the ring
// does not hold is refused on loading, not thrown from a later sample.
TEST(FrameReplay, ALoadedTransitionThatReadsAnUnstoredEntryIsCorrupted) {
  ReplayConfig c = tiny(2, 12);
  FrameReplay rp(c);
  Stacker st{2, {}};
  rp.start_episode(0, st.reset(0).data());
  for (int k = 1; k <= 5; ++k) rp.add_step(0, 0, 1, false, false, st.push(static_cast<std::uint8_t>(k)).data());
  std::ostringstream out;
  kerb::util::BinaryWriter w(out);
  rp.save(w);
  std::string bytes = out.str();
  // The stream's head (after the 4 shape fields) goes back by two: entries 4 and 5 vanish, and the
  // sampleable entries 2 and 3 bootstrap from them.
  long head;
  std::memcpy(&head, bytes.data() + 4 * sizeof(long), sizeof head);
  ASSERT_EQ(head, 6);
  head = 4;
  std::memcpy(bytes.data() + 4 * sizeof(long), &head, sizeof head);
  auto load = [&](const std::string& b) {
    FrameReplay again(c);
    load_section(again, b);
  };
  EXPECT_NO_THROW(load(out.str()));
  try {
    load(bytes);
    FAIL() << "loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupted (a replay slot)"), std::string::npos) << e.what();
  }
}

TEST(FrameReplay, ImportanceWeightsAndPrioritiesFollowTdErrors) {
  ReplayConfig c = tiny(1);
  c.prioritized = true;
  c.alpha = 1.0;
  c.eps = 0;
  FrameReplay rp(c);
  Stacker st{2, {}};
  rp.start_episode(0, st.reset(0).data());
  for (int k = 1; k <= 4; ++k) rp.add_step(0, 0, 0, false, false, st.push(static_cast<std::uint8_t>(k)).data());
  std::vector<std::uint64_t> idx = {rp.index_of(0, 0), rp.index_of(0, 1), rp.index_of(0, 2), rp.index_of(0, 3)};
  const std::vector<float> td = {1, 1, 2, 4};
  rp.update_priorities(idx, td);
  EXPECT_DOUBLE_EQ(rp.priority(idx[3]), 4.0);
  // P(i) = p_i / 8; sampled often, entry 3 comes half the time and has the smallest weight.
  std::mt19937_64 rng(1);
  ReplayBatch b;
  std::map<std::uint64_t, int> seen;
  std::map<std::uint64_t, float> weight;
  for (int k = 0; k < 4000; ++k) {
    rp.sample(1, 1.0, rng, b);
    ++seen[b.index[0]];
  }
  EXPECT_NEAR(seen[idx[3]] / 4000.0, 0.5, 0.04);
  EXPECT_NEAR(seen[idx[0]] / 4000.0, 0.125, 0.03);
  rp.sample(4, 1.0, rng, b);  // stratified: one from each quarter of the total (1 | 1 | 2 | 4 over [0, 8))
  for (std::size_t i = 0; i < 4; ++i) weight[b.index[i]] = b.weight[i];
  // w = (N P)^-1 / max: entries 0 and 1 (P = 1/8) get 1, entry 3 (P = 1/2) gets 1/4.
  ASSERT_TRUE(weight.count(idx[3]));
  EXPECT_FLOAT_EQ(weight[idx[3]], 0.25f);
}

// The real pipeline: every stack the replay rebuilds equals the observation CarRacing gave, over
// several episodes (short ones, ended by the no-progress aid) and two envs sharing the memory.
TEST(FrameReplay, RebuiltStacksEqualTheStacksThePipelineProduced) {
  kerb::env::PipelineConfig p;
  p.car.continuous = false;
  kerb::env::TrainingAids aids;
  aids.no_progress_steps = 15;
  const int envs = 2, steps = 90;
  std::vector<std::unique_ptr<kerb::env::CarRacingEnv>> env;
  for (int e = 0; e < envs; ++e) env.push_back(std::make_unique<kerb::env::CarRacingEnv>(p, aids));
  const std::size_t ob = env[0]->spec().obs_bytes();
  ReplayConfig c;
  c.num_envs = envs, c.capacity = 2 * 70, c.stack = 4, c.frame_bytes = ob / 4, c.n_step = 3;  // 70 per env: wraps
  FrameReplay rp(c);
  std::vector<std::map<long, std::vector<std::uint8_t>>> seen(envs);  // entry -> the observation
  std::vector<std::uint8_t> obs(ob);
  std::mt19937 rng(5);
  int episodes_ended = 0;
  for (int e = 0; e < envs; ++e) {
    env[e]->reset(100 + e, obs.data());
    seen[e][rp.entries(e)] = obs;
    rp.start_episode(e, obs.data());
  }
  for (int t = 0; t < steps; ++t) {
    for (int e = 0; e < envs; ++e) {
      const float a = static_cast<float>(rng() % 5);
      const kerb::env::EnvStep r = env[e]->step(&a, obs.data());
      seen[e][rp.entries(e)] = obs;
      rp.add_step(e, static_cast<int>(a), static_cast<float>(r.reward), r.terminated, r.truncated, obs.data());
      if (r.terminated || r.truncated) {
        ++episodes_ended;
        env[e]->reset(std::nullopt, obs.data());
        seen[e][rp.entries(e)] = obs;
        rp.start_episode(e, obs.data());
      }
    }
  }
  EXPECT_GE(episodes_ended, 4);
  std::vector<std::uint8_t> rebuilt(ob);
  int checked = 0;
  for (int e = 0; e < envs; ++e)
    for (const auto& [entry, o] : seen[e]) {
      if (entry < rp.entries(e) - 70 + 3) continue;  // gone, or its stack reaches a gone frame
      rp.stack_of(e, entry, rebuilt.data());
      ASSERT_EQ(std::memcmp(rebuilt.data(), o.data(), ob), 0) << "env " << e << " entry " << entry;
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

TEST(FrameReplay, SaveAndLoadKeepEverySample) {
  ReplayConfig c = tiny(2, 50);
  c.prioritized = true;
  FrameReplay a(c), b(c);
  Stacker st{2, {}};
  a.start_episode(0, st.reset(0).data());
  for (int k = 1; k <= 70; ++k) {
    a.add_step(0, k % 5, 0.1f * k, false, k % 17 == 0, st.push(static_cast<std::uint8_t>(k)).data());
    if (k % 17 == 0) a.start_episode(0, st.reset(static_cast<std::uint8_t>(100 + k)).data());
  }
  std::stringstream s;
  kerb::util::BinaryWriter w(s);
  a.save(w);
  w.finish("replay");
  kerb::util::BinaryReader r(s, "replay");
  b.load(r);
  r.finish();
  std::mt19937_64 ra(9), rb(9);
  ReplayBatch x, y;
  a.sample(16, 0.5, ra, x);
  b.sample(16, 0.5, rb, y);
  EXPECT_EQ(x.index, y.index);
  EXPECT_EQ(x.obs, y.obs);
  EXPECT_EQ(x.next_obs, y.next_obs);
  EXPECT_EQ(x.ret, y.ret);
  EXPECT_EQ(x.weight, y.weight);
  ReplayConfig other = c;
  other.capacity = 60;
  FrameReplay d(other);
  std::stringstream s2(s.str());
  kerb::util::BinaryReader r2(s2, "replay");
  EXPECT_THROW(d.load(r2), std::runtime_error);
}

// What the replay fuzz target found (tests/data/fuzz/replay_*.bin, its inputs: the section without
// its checksum, on the target's shape): each loaded "successfully" and then failed in a later
// sample or push; each must be refused on loading.
TEST(FrameReplay, TheFuzzersCorruptedBuffersAreRefusedOnLoading) {
  ReplayConfig c;
  c.num_envs = 2, c.capacity = 64, c.stack = 4, c.frame_bytes = 16, c.n_step = 3;
  for (const char* name : {"replay_bootstrap_not_stored.bin", "replay_stream_inconsistent_with_ring.bin",
                           "replay_rewards_overflow_return.bin"}) {
    const std::string payload = kerb::util::read_file(std::string(KERB_FUZZ_REGRESSIONS_DIR) + "/" + name);
    FrameReplay rp(c);
    try {
      load_section(rp, payload);
      ADD_FAILURE() << name << " loaded";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("corrupted"), std::string::npos) << name << ": " << e.what();
    }
  }
}
