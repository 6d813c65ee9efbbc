#pragma once
// DQN's replay memory for stacked-frame observations: each env's stream is kept as one single frame
// per observation (the newest of its stack) and stacks are rebuilt on sampling, going back to the
// episode's first frame and repeating it there, as the pipeline's FrameStack fills a new episode's
// stack. One transition costs one frame (84x84 = 7,056 bytes), 16 bytes of action, reward, flags
// and position, and 16-32 bytes of sum tree; each episode adds one frame for its final
// observation. 1M transitions: 7.09 GB; 200K: 1.42 GB.
//
// Transitions are sampled proportionally to priority (Schaul et al. 2016), or uniformly when not
// prioritized (every priority 1), with n-step returns: the rewards of up to n steps, cut at the
// episode's end; a terminated episode has no bootstrap, a truncated one bootstraps from its final
// observation. A transition becomes sampleable once its n steps (or its episode's end) are stored,
// and stops being sampleable when a frame its stack needs is overwritten.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "dqn/sum_tree.h"
#include "util/binary_io.h"

namespace kerb::dqn {

struct ReplayConfig {
  int num_envs = 1;
  long capacity = 100'000;  // transitions over all envs (each env keeps capacity / num_envs)
  int stack = 4;
  std::size_t frame_bytes = 84 * 84;
  int n_step = 3;
  double gamma = 0.99;
  bool prioritized = true;
  double alpha = 0.6;
  double eps = 1e-6;
};

// A sampled batch; observations are rows of stack * frame_bytes bytes, oldest frame first.
struct ReplayBatch {
  std::vector<std::uint64_t> index;  // for update_priorities
  std::vector<std::uint8_t> obs, next_obs;
  std::vector<int> action;
  std::vector<float> ret;       // sum of gamma^k r_{t+k} over the m <= n steps taken
  std::vector<float> discount;  // gamma^m, or 0 when the episode terminated within them
  std::vector<float> weight;    // importance weights (N P(i))^-beta / max over the batch; 1 when uniform
};

class FrameReplay {
 public:
  explicit FrameReplay(const ReplayConfig& cfg);

  // The first observation of env e's episode (stack frames, newest last).
  void start_episode(int e, const std::uint8_t* obs);
  // The step env e took from its current observation, and the observation it led to (the final one
  // when the episode ended: then start_episode must come before env e's next step).
  void add_step(int e, int action, float reward, bool terminated, bool truncated, const std::uint8_t* next_obs);

  std::size_t size() const { return tree_.nonzero(); }  // sampleable transitions
  std::size_t capacity() const { return tree_.size(); }
  const ReplayConfig& config() const { return cfg_; }
  std::size_t obs_bytes() const { return cfg_.frame_bytes * static_cast<std::size_t>(cfg_.stack); }

  // Stratified proportional sampling: one transition from each of `batch` equal slices of the total
  // priority. Needs size() > 0.
  void sample(int batch, double beta, std::mt19937_64& rng, ReplayBatch& out) const;
  // The transitions at these indices, as sample() returns them (weights 1).
  void gather(std::span<const std::uint64_t> index, ReplayBatch& out) const;
  // The index of env e's logical entry (what start_episode/add_step numbered 0, 1, ...).
  std::uint64_t index_of(int e, long entry) const { return slot_index(e, entry); }
  // New priorities (|TD error| + eps)^alpha of sampled transitions; later ones start at the largest
  // priority seen so far. Ignored when not prioritized.
  void update_priorities(std::span<const std::uint64_t> index, std::span<const float> td_error);
  double priority(std::uint64_t index) const { return tree_.get(index); }

  // The observation stack of env e's logical entry.
  void stack_of(int e, long entry, std::uint8_t* out) const;
  long entries(int e) const { return envs_[e].head; }

  void save(util::BinaryWriter& w) const;
  void load(util::BinaryReader& r);  // throws through the reader on another shape or bad contents

 private:
  struct Slot {
    long entry = -1;  // the logical entry the slot holds
    float reward = 0;
    std::uint8_t action = 0, flags = 0;
    std::uint8_t pad[2] = {0, 0};  // saved as bytes: no indeterminate padding
  };
  struct EnvStream {
    long head = 0;           // entries written
    long episode_first = 0;  // the current episode's first entry
    bool open = false;       // its newest entry awaits a step
  };
  enum : std::uint8_t { kTerminated = 1, kTruncated = 2, kEpisodeStart = 4, kFinal = 8 };

  std::size_t slot_index(int e, long entry) const {
    return static_cast<std::size_t>(e) * per_env_ + static_cast<std::size_t>(entry % static_cast<long>(per_env_));
  }
  long push(int e, const std::uint8_t* obs, std::uint8_t flags);
  bool stored(int e, long entry) const;  // within env e's ring (load() checks the ring's contents first)
  bool stack_readable(int e, long entry) const;
  bool sample_readable(int e, long entry) const;
  void make_ready(int e, long entry);
  void resize(std::size_t batch, ReplayBatch& out) const;
  void assemble(std::uint64_t index, std::size_t row, ReplayBatch& out) const;

  ReplayConfig cfg_;
  std::size_t per_env_;
  std::vector<std::uint8_t> frames_;
  std::vector<Slot> slots_;
  std::vector<EnvStream> envs_;
  SumTree tree_;
  double max_priority_ = 1.0;
};

}  // namespace kerb::dqn
