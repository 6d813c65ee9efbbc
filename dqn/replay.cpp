#include "dqn/replay.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace kerb::dqn {

FrameReplay::FrameReplay(const ReplayConfig& cfg)
    : cfg_(cfg),
      per_env_(static_cast<std::size_t>(cfg.capacity / std::max(1, cfg.num_envs))),
      tree_(std::max<std::size_t>(1, per_env_ * static_cast<std::size_t>(std::max(1, cfg.num_envs)))) {
  if (cfg.num_envs < 1 || cfg.stack < 1 || cfg.frame_bytes == 0 || cfg.n_step < 1)
    throw std::invalid_argument("replay: num_envs, stack, frame size and n_step must be positive");
  if (per_env_ <= static_cast<std::size_t>(cfg.n_step + cfg.stack + 1))
    throw std::invalid_argument("replay: capacity " + std::to_string(cfg.capacity) + " leaves each of " +
                                std::to_string(cfg.num_envs) + " envs too few transitions for n_step and the stack");
  frames_.assign(tree_.size() * cfg.frame_bytes, 0);
  slots_.assign(tree_.size(), Slot{});
  envs_.assign(static_cast<std::size_t>(cfg.num_envs), EnvStream{});
}

long FrameReplay::push(int e, const std::uint8_t* obs, std::uint8_t flags) {
  EnvStream& s = envs_[e];
  const long j = s.head++;
  const long cap = static_cast<long>(per_env_);
  // The slot's old entry goes, and with it every entry whose stack may reach back to it: the
  // stack - 1 after it (after the first wrap most lost theirs at earlier pushes already).
  const std::size_t k = slot_index(e, j);
  if (j >= cap)
    for (long b = j - cap; b < j - cap + cfg_.stack; ++b)
      if (const std::size_t kb = slot_index(e, b); tree_.get(kb) > 0) tree_.set(kb, 0);
  std::memcpy(frames_.data() + k * cfg_.frame_bytes, obs + (cfg_.stack - 1) * cfg_.frame_bytes, cfg_.frame_bytes);
  slots_[k] = Slot{j, 0.f, 0, flags};
  return j;
}

void FrameReplay::make_ready(int e, long entry) {
  const std::size_t k = slot_index(e, entry);
  if (tree_.get(k) == 0) tree_.set(k, cfg_.prioritized ? max_priority_ : 1.0);
}

void FrameReplay::start_episode(int e, const std::uint8_t* obs) {
  if (e < 0 || e >= cfg_.num_envs) throw std::invalid_argument("replay: no env " + std::to_string(e));
  EnvStream& s = envs_[e];
  if (s.open) throw std::logic_error("replay: env " + std::to_string(e) + " started an episode in the middle of one");
  s.episode_first = push(e, obs, kEpisodeStart);
  s.open = true;
}

void FrameReplay::add_step(int e, int action, float reward, bool terminated, bool truncated,
                           const std::uint8_t* next_obs) {
  if (e < 0 || e >= cfg_.num_envs) throw std::invalid_argument("replay: no env " + std::to_string(e));
  EnvStream& s = envs_[e];
  if (!s.open) throw std::logic_error("replay: env " + std::to_string(e) + " stepped before start_episode");
  if (action < 0 || action > 255) throw std::invalid_argument("replay: action " + std::to_string(action) + " out of range");
  if (!std::isfinite(reward)) throw std::invalid_argument("replay: reward is not finite");
  Slot& cur = slots_[slot_index(e, s.head - 1)];
  cur.action = static_cast<std::uint8_t>(action);
  cur.reward = reward;
  cur.flags |= (terminated ? kTerminated : 0) | (truncated ? kTruncated : 0);
  const bool done = terminated || truncated;
  const long j = push(e, next_obs, done ? kFinal : 0);
  const long n = cfg_.n_step;
  if (!done) {
    if (j - n >= s.episode_first) make_ready(e, j - n);
  } else {
    for (long k = std::max(s.episode_first, j - n); k < j; ++k) make_ready(e, k);
  }
  s.open = !done;
}

void FrameReplay::stack_of(int e, long entry, std::uint8_t* out) const {
  const EnvStream& s = envs_.at(static_cast<std::size_t>(e));
  if (entry < 0 || entry >= s.head || entry < s.head - static_cast<long>(per_env_))
    throw std::out_of_range("replay: env " + std::to_string(e) + " holds no entry " + std::to_string(entry));
  long cur = entry;
  for (int r = cfg_.stack - 1; r >= 0; --r) {
    const std::size_t k = slot_index(e, cur);
    std::memcpy(out + static_cast<std::size_t>(r) * cfg_.frame_bytes, frames_.data() + k * cfg_.frame_bytes,
                cfg_.frame_bytes);
    if (!(slots_[k].flags & kEpisodeStart)) --cur;
  }
}

void FrameReplay::assemble(std::uint64_t index, std::size_t row, ReplayBatch& out) const {
  const Slot& first = slots_[index];
  const int e = static_cast<int>(index / per_env_);
  const long t = first.entry;
  const std::size_t ob = obs_bytes();
  stack_of(e, t, out.obs.data() + row * ob);
  double g = 0, disc = 1;
  long boot = -1;
  for (int m = 0; m < cfg_.n_step; ++m) {
    const Slot& s = slots_[slot_index(e, t + m)];
    g += disc * s.reward;
    disc *= cfg_.gamma;
    if (s.flags & kTerminated) {
      disc = 0;
      break;
    }
    if ((s.flags & kTruncated) || m == cfg_.n_step - 1) {
      boot = t + m + 1;
      break;
    }
  }
  out.action[row] = first.action;
  out.ret[row] = static_cast<float>(g);
  out.discount[row] = static_cast<float>(disc);
  if (boot >= 0)
    stack_of(e, boot, out.next_obs.data() + row * ob);
  else
    std::memset(out.next_obs.data() + row * ob, 0, ob);
}

void FrameReplay::resize(std::size_t b, ReplayBatch& out) const {
  out.index.resize(b), out.action.resize(b), out.ret.resize(b), out.discount.resize(b), out.weight.resize(b);
  out.obs.resize(b * obs_bytes()), out.next_obs.resize(b * obs_bytes());
}

void FrameReplay::gather(std::span<const std::uint64_t> index, ReplayBatch& out) const {
  resize(index.size(), out);
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] >= tree_.size() || tree_.get(index[i]) == 0)
      throw std::out_of_range("replay: transition " + std::to_string(index[i]) + " is not sampleable");
    out.index[i] = index[i];
    out.weight[i] = 1.f;
    assemble(index[i], i, out);
  }
}

void FrameReplay::sample(int batch, double beta, std::mt19937_64& rng, ReplayBatch& out) const {
  if (size() == 0) throw std::logic_error("replay: sampling before any transition is complete");
  const std::size_t b = static_cast<std::size_t>(batch);
  resize(b, out);
  const double total = tree_.total(), slice = total / static_cast<double>(b);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double max_w = 0;
  for (std::size_t i = 0; i < b; ++i) {
    const std::size_t k = tree_.find((static_cast<double>(i) + u01(rng)) * slice);
    out.index[i] = k;
    const double p = tree_.get(k) / total;
    out.weight[i] = static_cast<float>(std::pow(static_cast<double>(size()) * p, -beta));
    max_w = std::max(max_w, static_cast<double>(out.weight[i]));
    assemble(k, i, out);
  }
  for (float& w : out.weight) w = static_cast<float>(w / max_w);
}

void FrameReplay::update_priorities(std::span<const std::uint64_t> index, std::span<const float> td_error) {
  if (index.size() != td_error.size()) throw std::invalid_argument("replay: one TD error per index");
  if (!cfg_.prioritized) return;
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] >= tree_.size() || tree_.get(index[i]) == 0) continue;  // overwritten since it was sampled
    const double err = std::isfinite(td_error[i]) ? std::abs(static_cast<double>(td_error[i])) : 0.0;
    const double p = std::pow(err + cfg_.eps, cfg_.alpha);
    tree_.set(index[i], p);
    max_priority_ = std::max(max_priority_, p);
  }
}

void FrameReplay::save(util::BinaryWriter& w) const {
  for (long v : {static_cast<long>(cfg_.num_envs), static_cast<long>(per_env_), static_cast<long>(cfg_.stack),
                 static_cast<long>(cfg_.frame_bytes)})
    w.pod(v);
  for (const EnvStream& s : envs_) w.pod(s.head), w.pod(s.episode_first), w.pod(static_cast<std::uint8_t>(s.open));
  w.bytes(slots_.data(), slots_.size() * sizeof(Slot));
  w.bytes(frames_.data(), frames_.size());
  tree_.save(w);
  w.pod(max_priority_);
}

void FrameReplay::load(util::BinaryReader& r) {
  for (long want : {static_cast<long>(cfg_.num_envs), static_cast<long>(per_env_), static_cast<long>(cfg_.stack),
                    static_cast<long>(cfg_.frame_bytes)})
    if (r.pod<long>("replay shape") != want) r.fail("for another replay shape (envs, capacity, stack or frame size)");
  for (EnvStream& s : envs_) {
    r.get(s.head, "replay streams"), r.get(s.episode_first, "replay streams");
    s.open = r.pod<std::uint8_t>("replay streams") != 0;
    if (s.head < 0 || s.episode_first < 0 || s.episode_first >= std::max(1L, s.head) || (s.head == 0 && s.open))
      r.fail("corrupted (replay streams)");
  }
  r.bytes(slots_.data(), slots_.size() * sizeof(Slot), "replay transitions");
  // Each env's ring holds exactly its last per_env entries (unwritten slots none) with rewards a
  // return can sum; its open episode began with a start and has not had its final observation, and
  // a closed one has.
  const long per = static_cast<long>(per_env_);
  for (int e = 0; e < cfg_.num_envs; ++e) {
    const EnvStream& s = envs_[e];
    for (long j = std::max(0L, s.head - per); j < s.head; ++j) {
      const Slot& slot = slots_[slot_index(e, j)];
      // (A reward so large that n of them overflow a float's return is no env's.)
      if (slot.entry != j || !(std::abs(slot.reward) <= std::numeric_limits<float>::max() / cfg_.n_step))
        r.fail("corrupted (a replay slot)");
    }
    for (long o = s.head; o < per; ++o)
      if (slots_[slot_index(e, o)].entry != -1) r.fail("corrupted (a replay slot)");
    if (s.head == 0) continue;
    const bool final = slots_[slot_index(e, s.head - 1)].flags & kFinal;
    if (s.open == final || (stored(e, s.episode_first) && !(slots_[slot_index(e, s.episode_first)].flags & kEpisodeStart)))
      r.fail("corrupted (replay streams)");
  }
  r.bytes(frames_.data(), frames_.size(), "replay frames");
  tree_.load(r);
  r.get(max_priority_, "replay priorities");
  if (!(max_priority_ > 0) || !std::isfinite(max_priority_)) r.fail("corrupted (replay priorities)");
  // A sampleable slot must hold an entry (the ring's check above makes it its own) whose whole
  // stack is still stored, as push() keeps it, and everything its sample reads (the stack, the n
  // steps, the bootstrap's stack) must be stored.
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (tree_.get(k) == 0) continue;
    const int e = static_cast<int>(k / per_env_);
    const long entry = slots_[k].entry;
    if (entry < 0 || entry - (cfg_.stack - 1) < envs_[e].head - per || !sample_readable(e, entry))
      r.fail("corrupted (a replay slot)");
  }
}

// Env e's ring holds this entry (load() checks first that every slot holds the entry its position says).
bool FrameReplay::stored(int e, long entry) const {
  const EnvStream& s = envs_[e];
  return entry >= 0 && entry < s.head && entry >= s.head - static_cast<long>(per_env_);
}

bool FrameReplay::stack_readable(int e, long entry) const {
  long cur = entry;
  for (int r = cfg_.stack - 1; r >= 0; --r) {
    if (!stored(e, cur)) return false;
    if (!(slots_[slot_index(e, cur)].flags & kEpisodeStart)) --cur;
  }
  return true;
}

// What assemble() reads for entry t, checked without reading anything that is not stored.
bool FrameReplay::sample_readable(int e, long t) const {
  if (!stack_readable(e, t)) return false;
  for (int m = 0; m < cfg_.n_step; ++m) {
    if (!stored(e, t + m)) return false;
    const Slot& s = slots_[slot_index(e, t + m)];
    if (s.flags & kTerminated) return true;
    if ((s.flags & kTruncated) || m == cfg_.n_step - 1) return stack_readable(e, t + m + 1);
  }
  return true;
}

}  // namespace kerb::dqn
