#include "ppo/checkpoint.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "util/binary_io.h"
#include "util/file_io.h"

namespace kerb::ppo {
namespace {

const std::string kMagic = "KERBCKP1";

void put_counters(util::BinaryWriter& w, const RunCounters& c) {
  w.pod(c.update), w.pod(c.global_step), w.pod(c.episodes), w.pod(c.next_eval), w.pod(c.next_ckpt);
  w.pod(c.elapsed_s), w.pod(c.last_eval), w.pod(c.last_eval_step);
}

// The counters, checked against the config: a run can only be between its first and last update,
// and a corrupted count must not send the resumed run into years of updates or evaluations.
void get_counters(util::BinaryReader& r, RunCounters& c, const PpoConfig& cfg) {
  for (long* v : {&c.update, &c.global_step, &c.episodes, &c.next_eval, &c.next_ckpt}) r.get(*v, "counters");
  r.get(c.elapsed_s, "counters"), r.get(c.last_eval, "counters"), r.get(c.last_eval_step, "counters");
  const long batch = static_cast<long>(cfg.num_envs) * cfg.rollout_steps;
  const long updates = (cfg.total_steps + batch - 1) / batch;
  if (c.update < 0 || c.update > updates || c.global_step != c.update * batch || c.episodes < 0 || c.next_eval < 0 ||
      c.next_ckpt < 0 || c.last_eval_step < -1 || c.last_eval_step > c.global_step || !std::isfinite(c.elapsed_s) ||
      c.elapsed_s < 0)
    r.fail("corrupted (its counters are impossible for this config)");
}

// A checkpoint from an older Kerb lacks the config keys added since; they take their defaults, as
// they do when its config.yaml is read, so only a real difference stops the resume.
void expect_same_config(const std::string& stored_yaml, const PpoConfig& cfg, const std::string& path) {
  std::string was = stored_yaml;
  try {
    PpoConfig stored = defaults_for(cfg.env, cfg.continuous);
    apply_yaml_text(stored, was, path);
    was = to_yaml(stored);
  } catch (const std::exception&) {  // not a config we can read: compared as stored, and named below
  }
  const std::string now = to_yaml(cfg);
  if (was == now) return;
  std::stringstream a(was), b(now);
  std::string la, lb;
  while (std::getline(a, la) && std::getline(b, lb))
    if (la != lb) throw std::runtime_error("it was made with '" + la + "' but the config now says '" + lb + "'");
  throw std::runtime_error("its config differs from the current one");
}

}  // namespace

void save_checkpoint(const std::string& dir, const RunState& s) {
  std::ostringstream out(std::ios::binary);
  util::BinaryWriter w(out);
  w.bytes(kMagic.data(), kMagic.size());
  w.str(to_yaml(s.cfg));
  put_counters(w, s.counters);
  w.str(s.rng.save());
  s.collector.save_reward_scaling(out);
  w.pod(static_cast<std::uint64_t>(s.recent_returns.size()));
  for (double d : s.recent_returns) w.pod(d);
  s.collector.save_normaliser(out);
  s.model.save(out);
  s.opt.save_state(out);
  s.collector.save_envs(out);
  util::write_file_atomic(dir + "/checkpoint.bin", out.str());

  // What ppo-eval and results/ use: the weights, and the normaliser a policy on normalised inputs needs.
  std::ostringstream weights(std::ios::binary);
  s.model.save_weights(weights);
  s.collector.save_normaliser(weights);
  util::write_file_atomic(dir + "/model.bin", weights.str());
}

void load_checkpoint(const std::string& dir, const RunState& s) {
  const std::string path = dir + "/checkpoint.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("--resume: no checkpoint.bin in '" + dir + "'");
  try {
    util::BinaryReader r(in, "the file");
    r.expect_magic(kMagic, "not a Kerb checkpoint");
    expect_same_config(r.str("config", 1u << 24), s.cfg, path);
    get_counters(r, s.counters, s.cfg);
    s.rng.load(r.str("sampling state", 1u << 16));
    s.collector.load_reward_scaling(in);
    const auto n = r.pod<std::uint64_t>("recent returns");
    if (n > 1000) r.fail("corrupted (recent returns)");
    s.recent_returns.clear();
    for (std::uint64_t i = 0; i < n; ++i) s.recent_returns.push_back(r.pod<double>("recent returns"));
    s.collector.load_normaliser(in);
    s.model.load(in);
    s.opt.load_state(in);
    s.collector.load_envs(in);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what() + "; the run cannot resume from it");
  }
}

}  // namespace kerb::ppo
