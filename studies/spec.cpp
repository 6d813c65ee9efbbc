#include "studies/spec.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "dqn/config.h"
#include "env/core/data_dir.h"
#include "util/file_io.h"

namespace fs = std::filesystem;

namespace kerb::studies {
namespace {

// Keys the study itself sets on every run; a base or config that sets them is a mistake.
const std::vector<std::pair<std::string, std::string>> kStudyOwned = {
    {"seed", "seeds"}, {"total_steps", "budget"}, {"eval_every", "eval: {every}"},
    {"eval_episodes", "eval: {episodes}"}, {"threads", "threads"}};

[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& msg) {
  throw std::invalid_argument(where(path, node) + ": " + msg);
}

void check_keys(const YAML::Node& map, const std::string& path, const std::string& section,
                const std::vector<std::string>& allowed) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(path, kv.first, fmt::format("unknown key '{}' in {}; allowed: {}", key, section, list));
    }
  }
}

template <class T>
T as_number(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (!node.IsScalar()) fail(path, node, "'" + key + "' needs a number");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(path, node, fmt::format("'{}' needs a {}, got '{}'", key, std::is_integral_v<T> ? "whole number" : "number",
                                 node.as<std::string>()));
  }
}

// One run key (ppo-train's or dqn-train's) and its value text, checked against a probe config so a
// misspelt key or a bad value is reported at its line.
void check_run_key(const YAML::Node& at, const std::string& path, const std::string& section, const std::string& key,
                   const std::string& value) {
  for (const auto& [owned, instead] : kStudyOwned)
    if (key == owned) fail(path, at, fmt::format("'{}' is set by the study; use '{}' instead", key, instead));
  if (key == "recipe") {  // a named recipe's keys, applied before the other keys of the run
    try {
      ppo::recipe_path(value);
    } catch (const std::invalid_argument& e) {
      fail(path, at, fmt::format("in {}: {}", section, e.what()));
    }
    return;
  }
  if (key == "learner") {
    if (value != "ppo" && value != "dqn") fail(path, at, fmt::format("in {}: 'learner' is ppo or dqn, got '{}'", section, value));
    return;
  }
  // A key of either learner's; resolve_run checks it against the config's own learner.
  ppo::PpoConfig probe;
  try {
    ppo::set_key(probe, key, value);
  } catch (const std::invalid_argument& e) {
    dqn::DqnConfig dprobe;
    try {
      dqn::set_key(dprobe, key, value);
    } catch (const std::invalid_argument& e2) {
      // The message of the learner that knows the key; for a key neither knows, the one that has
      // a close match to suggest.
      const std::string ppo_msg = e.what(), dqn_msg = e2.what();
      const bool dqn_unknown = dqn_msg.rfind("unknown config key", 0) == 0;
      const bool ppo_unknown = ppo_msg.rfind("unknown config key", 0) == 0;
      const bool pick_dqn = !dqn_unknown || (ppo_unknown && dqn_msg.find("did you mean") != std::string::npos);
      fail(path, at, fmt::format("in {}: {}", section, pick_dqn ? dqn_msg : ppo_msg));
    }
  }
}

std::vector<std::pair<std::string, std::string>> run_keys(const YAML::Node& map, const std::string& path,
                                                          const std::string& section, bool allow_name) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!map.IsMap()) fail(path, map, section + " must be a mapping of ppo-train keys");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (allow_name && key == "name") continue;
    const std::string value = scalar_text(kv.second, path, key);
    check_run_key(kv.first, path, section, key, value);
    out.emplace_back(key, value);
  }
  return out;
}

// One sweep axis: key -> list of value texts.
using Axis = std::pair<std::string, std::vector<std::string>>;
std::vector<Axis> axes(const YAML::Node& map, const std::string& path, const std::string& section) {
  if (!map.IsMap() || map.size() == 0) fail(path, map, section + " must be a non-empty mapping of key: [values]");
  std::vector<Axis> out;
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      fail(path, kv.second, fmt::format("{}: '{}' needs a non-empty list of values", section, key));
    Axis axis{key, {}};
    for (const auto& v : kv.second) {
      axis.second.push_back(scalar_text(v, path, key));
      check_run_key(v, path, section, key, axis.second.back());
    }
    out.push_back(std::move(axis));
  }
  return out;
}

std::string safe_name(std::string s) {
  for (auto& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '=' || c == '+' ||
          c == ','))
      c = '_';
  return s;
}

void parse_slurm(const YAML::Node& sl, const std::string& path, SlurmOptions& o) {
  if (!sl.IsMap()) fail(path, sl, "'slurm' must be a mapping {partition: ..., time: ..., ...}");
  check_keys(sl, path, "slurm",
             {"partition", "time", "cpus_per_task", "mem", "account", "qos", "sbatch_args", "signal_s", "max_attempts"});
  auto text = [&](const char* key, std::string& out) {
    if (!sl[key]) return;
    if (!sl[key].IsScalar()) fail(path, sl[key], fmt::format("'slurm.{}' needs a value", key));
    out = sl[key].as<std::string>();
    if (out.empty() || out.find_first_of(" \t\n'\"") != std::string::npos)
      fail(path, sl[key], fmt::format("'slurm.{}' must be one word, got '{}'", key, out));
  };
  text("partition", o.partition), text("time", o.time), text("mem", o.mem), text("account", o.account);
  text("qos", o.qos);
  if (!o.time.empty() && o.time.find_first_not_of("0123456789:-") != std::string::npos)
    fail(path, sl["time"], "'slurm.time' is a Slurm time limit such as 90, 04:00:00 or 2-00:00:00, got '" + o.time + "'");
  if (!o.mem.empty() && o.mem.find_first_not_of("0123456789KMGTkmgt") != std::string::npos)
    fail(path, sl["mem"], "'slurm.mem' is a size such as 4G or 4000M, got '" + o.mem + "'");
  if (sl["cpus_per_task"]) {
    o.cpus_per_task = as_number<int>(sl["cpus_per_task"], path, "slurm.cpus_per_task");
    if (o.cpus_per_task < 1 || o.cpus_per_task > 256) fail(path, sl["cpus_per_task"], "'slurm.cpus_per_task' must be in [1, 256]");
  }
  if (sl["signal_s"]) {
    o.signal_s = as_number<int>(sl["signal_s"], path, "slurm.signal_s");
    if (o.signal_s < 10 || o.signal_s > 65535) fail(path, sl["signal_s"], "'slurm.signal_s' must be in [10, 65535] seconds");
  }
  if (sl["max_attempts"]) {
    o.max_attempts = as_number<int>(sl["max_attempts"], path, "slurm.max_attempts");
    if (o.max_attempts < 1 || o.max_attempts > 100) fail(path, sl["max_attempts"], "'slurm.max_attempts' must be in [1, 100]");
  }
  if (const auto a = sl["sbatch_args"]) {
    if (!a.IsSequence()) fail(path, a, "'slurm.sbatch_args' must be a list, e.g. [--constraint=avx512]");
    for (const auto& v : a) {
      const std::string arg = v.as<std::string>();
      if (arg.rfind("-", 0) != 0) fail(path, v, "'slurm.sbatch_args' entries are sbatch options such as --gres=gpu:1, got '" + arg + "'");
      for (const char* owned : {"--array", "--job-name", "-J", "--output", "-o", "--wrap", "--comment", "--signal", "--requeue"})
        if (arg == owned || arg.rfind(std::string(owned) + "=", 0) == 0)
          fail(path, v, fmt::format("'slurm.sbatch_args' cannot set {}: the study sets it", owned));
      o.sbatch_args.push_back(arg);
    }
  }
}

}  // namespace

std::string where(const std::string& path, const YAML::Node& node) {
  if (!node.IsDefined()) return path;  // an absent key has no line
  const auto m = node.Mark();
  return m.line >= 0 ? fmt::format("{}:{}", path, m.line + 1) : path;
}

std::string scalar_text(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (node.IsScalar()) return node.as<std::string>();
  if (node.IsSequence()) {  // lists such as mlp_hidden: [64, 64]
    std::string v;
    for (const auto& item : node) {
      if (!item.IsScalar()) fail(path, item, "'" + key + "' needs a list of plain values");
      v += (v.empty() ? "" : ",") + item.as<std::string>();
    }
    return v;
  }
  fail(path, node, "'" + key + "' needs a value");
}

std::string resolve_study_path(const std::string& arg) {
  if (fs::is_regular_file(arg)) return arg;
  std::vector<std::string> tried{arg};
  if (arg.find('/') == std::string::npos) {
    for (const std::string& root : {std::string("studies"), env::data_dir(env::DataKind::kStudies)})
      for (const char* suffix : {"", ".yaml", ".yml"}) {
        const std::string p = root + "/" + arg + suffix;
        if (fs::is_regular_file(p)) return p;
        tried.push_back(p);
      }
  }
  std::string list;
  for (const auto& t : tried) list += "\n  " + t;
  throw std::invalid_argument("no study file '" + arg + "'; looked for:" + list);
}

StudySpec load_study(const std::string& name_or_path) {
  const std::string path = resolve_study_path(name_or_path);
  return parse_study(util::read_file(path), path);
}

namespace {

// The configs: explicit ones (each on top of base), or one unnamed config, crossed with the grid's
// and the zip's rows; names are unique.
std::vector<StudyConfig> parse_configs(const YAML::Node& root, const std::string& path) {
  std::vector<std::pair<std::string, std::string>> base;
  if (root["base"]) base = run_keys(root["base"], path, "base", false);

  // Explicit configs, or one unnamed config.
  std::vector<StudyConfig> configs;
  if (const auto list = root["configs"]) {
    if (!list.IsSequence() || list.size() == 0) fail(path, list, "'configs' must be a non-empty list of mappings");
    for (const auto& item : list) {
      StudyConfig c;
      c.overrides = base;
      const auto keys = run_keys(item, path, "a config", true);
      c.overrides.insert(c.overrides.end(), keys.begin(), keys.end());
      if (item["name"]) {
        c.name = item["name"].as<std::string>();
      } else {
        for (const auto& [k, v] : keys) c.name += (c.name.empty() ? "" : ",") + k + "=" + v;
        if (c.name.empty()) c.name = "base";
      }
      if (safe_name(c.name) != c.name)
        fail(path, item, "config name '" + c.name + "' must be a plain file name (letters, digits, . - _ = + ,)");
      configs.push_back(std::move(c));
    }
  } else {
    configs.push_back({"base", base});
  }
  auto cross = [&](const std::vector<std::vector<std::pair<std::string, std::string>>>& rows) {
    std::vector<StudyConfig> out;
    for (const auto& c : configs)
      for (const auto& row : rows) {
        StudyConfig n = c;
        std::string suffix;
        for (const auto& [k, v] : row) {
          n.overrides.emplace_back(k, v);
          suffix += (suffix.empty() ? "" : ",") + k + "=" + v;
        }
        n.name = safe_name(c.name == "base" && !root["configs"] ? suffix : c.name + "," + suffix);
        out.push_back(std::move(n));
      }
    configs = std::move(out);
  };
  if (const auto g = root["grid"]) {
    std::vector<std::vector<std::pair<std::string, std::string>>> rows{{}};
    for (const auto& [key, values] : axes(g, path, "grid")) {
      std::vector<std::vector<std::pair<std::string, std::string>>> next;
      for (const auto& r : rows)
        for (const auto& v : values) {
          auto n = r;
          n.emplace_back(key, v);
          next.push_back(std::move(n));
        }
      rows = std::move(next);
    }
    cross(rows);
  }
  if (const auto z = root["zip"]) {
    const auto zaxes = axes(z, path, "zip");
    const std::size_t len = zaxes[0].second.size();
    for (const auto& [key, values] : zaxes)
      if (values.size() != len)
        fail(path, z[key], fmt::format("zip: '{}' has {} values but '{}' has {}; zipped lists pair up one to one", key,
                                       values.size(), zaxes[0].first, len));
    std::vector<std::vector<std::pair<std::string, std::string>>> rows(len);
    for (std::size_t i = 0; i < len; ++i)
      for (const auto& [key, values] : zaxes) rows[i].emplace_back(key, values[i]);
    cross(rows);
  }
  std::set<std::string> names;
  for (const auto& c : configs)
    if (!names.insert(c.name).second)
      fail(path, root["configs"] ? root["configs"] : root, "two configs are both named '" + c.name + "'; give them distinct names");
  return configs;
}

// Seeds, budget, evaluation schedule, workers, threads and the output directory.
void parse_schedule(const YAML::Node& root, const std::string& path, StudySpec& s) {
  const auto seeds = root["seeds"];
  if (!seeds) throw std::invalid_argument(path + ": 'seeds' is required: a count (seeds: 5) or a list (seeds: [1, 2])");
  if (seeds.IsSequence()) {
    if (seeds.size() == 0) fail(path, seeds, "'seeds' is an empty list");
    for (const auto& v : seeds) s.seeds.push_back(as_number<std::uint64_t>(v, path, "seeds"));
    std::set<std::uint64_t> uniq(s.seeds.begin(), s.seeds.end());
    if (uniq.size() != s.seeds.size()) fail(path, seeds, "'seeds' lists a seed twice");
  } else {
    const long n = as_number<long>(seeds, path, "seeds");
    if (n < 1 || n > 1000) fail(path, seeds, "'seeds' must be a count in [1, 1000] or a list");
    for (long i = 1; i <= n; ++i) s.seeds.push_back(std::uint64_t(i));
  }
  if (!root["budget"]) throw std::invalid_argument(path + ": 'budget' (agent steps per run) is required");
  s.budget = as_number<long>(root["budget"], path, "budget");
  if (s.budget < 1) fail(path, root["budget"], "'budget' must be >= 1 agent step");
  if (const auto e = root["eval"]) {
    if (!e.IsMap()) fail(path, e, "'eval' must be a mapping {every: N, episodes: K}");
    check_keys(e, path, "eval", {"every", "episodes"});
    if (e["every"]) s.eval_every = as_number<long>(e["every"], path, "eval.every");
    if (e["episodes"]) s.eval_episodes = as_number<int>(e["episodes"], path, "eval.episodes");
    if (e["every"] && (s.eval_every < 1 || s.eval_every > s.budget))
      fail(path, e["every"], "'eval.every' must be in [1, budget]");
    if (e["episodes"] && s.eval_episodes < 1) fail(path, e["episodes"], "'eval.episodes' must be >= 1");
  }
  if (root["workers"]) {
    s.workers = as_number<int>(root["workers"], path, "workers");
    if (s.workers < 1 || s.workers > 64) fail(path, root["workers"], "'workers' must be in [1, 64]");
  }
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  s.threads = std::max(1, cores / s.workers);
  if (root["threads"]) {
    s.threads = as_number<int>(root["threads"], path, "threads");
    if (s.threads < 1 || s.threads > 64) fail(path, root["threads"], "'threads' must be in [1, 64]");
  }
  s.out = root["out"] ? root["out"].as<std::string>() : "results/" + s.name;
  if (s.out.empty()) fail(path, root["out"], "'out' is empty");

}

// How the runs are judged: the collapse rule, the bootstrap, the binned training curves and the
// baseline config the others are compared with.
void parse_analysis(const YAML::Node& root, const std::string& path, StudySpec& s) {
  if (const auto c = root["collapse"]) {
    if (!c.IsMap()) fail(path, c, "'collapse' must be a mapping");
    check_keys(c, path, "collapse", {"smooth", "final_window", "threshold", "delta", "floor", "cvar_alpha"});
    auto& r = s.collapse;
    if (c["smooth"]) r.smooth = as_number<int>(c["smooth"], path, "collapse.smooth");
    if (c["final_window"]) r.final_window = as_number<int>(c["final_window"], path, "collapse.final_window");
    if (c["threshold"]) r.threshold = as_number<double>(c["threshold"], path, "collapse.threshold");
    if (c["delta"]) r.delta = as_number<double>(c["delta"], path, "collapse.delta");
    if (c["floor"]) r.floor = as_number<double>(c["floor"], path, "collapse.floor");
    if (c["cvar_alpha"]) r.cvar_alpha = as_number<double>(c["cvar_alpha"], path, "collapse.cvar_alpha");
    try {
      validate(r);
    } catch (const std::invalid_argument& e) {
      fail(path, c, e.what());
    }
  } else {
    throw std::invalid_argument(path + ": 'collapse' is required: at least {threshold: R} (the return a run must reach)");
  }
  if (const auto b = root["bootstrap"]) {
    if (!b.IsMap()) fail(path, b, "'bootstrap' must be a mapping");
    check_keys(b, path, "bootstrap", {"reps", "confidence", "seed"});
    if (b["reps"]) s.bootstrap.reps = as_number<int>(b["reps"], path, "bootstrap.reps");
    if (b["confidence"]) s.bootstrap.confidence = as_number<double>(b["confidence"], path, "bootstrap.confidence");
    if (b["seed"]) s.bootstrap.seed = as_number<std::uint64_t>(b["seed"], path, "bootstrap.seed");
    if (s.bootstrap.reps < 100 || s.bootstrap.reps > 1'000'000) fail(path, b, "'bootstrap.reps' must be in [100, 1e6]");
    if (!(s.bootstrap.confidence > 0.5 && s.bootstrap.confidence < 1))
      fail(path, b, "'bootstrap.confidence' must be in (0.5, 1)");
  }
  if (root["train_bin"]) {
    s.train_bin = as_number<long>(root["train_bin"], path, "train_bin");
    if (s.train_bin < 0 || s.train_bin > s.budget)
      fail(path, root["train_bin"], "'train_bin' must be in [0, budget] agent steps (0: no binned curves)");
  }
  s.baseline = s.configs.front().name;
  if (root["baseline"]) {
    s.baseline = root["baseline"].as<std::string>();
    if (std::none_of(s.configs.begin(), s.configs.end(), [&](const StudyConfig& c) { return c.name == s.baseline; })) fail(path, root["baseline"], "'baseline' names no config: '" + s.baseline + "'");
  }

}

// Where the runs execute: here, or as Slurm jobs.
void parse_backend(const YAML::Node& root, const std::string& path, StudySpec& s) {
  if (root["backend"]) {
    s.backend = root["backend"].as<std::string>();
    if (s.backend != "local" && s.backend != "slurm") fail(path, root["backend"], "'backend' must be local or slurm");
  }
  if (const auto sl = root["slurm"]) parse_slurm(sl, path, s.slurm);
}

}  // namespace

std::string wrong_type_message(const std::string& path, int line, const std::string& what) {
  return fmt::format("{}:{}: {}: a value here has the wrong type (a mapping or a list where a plain value belongs, "
                     "or a word where a number or true/false does)", path, line, what);
}

namespace {

StudySpec parse_study_node(const std::string& text, const std::string& path, const std::vector<std::string>& extra_keys) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("{}:{}: malformed YAML: {}", path, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw std::invalid_argument(path + ": a study file is a YAML mapping (name:, base:, configs:, ...)");
  std::vector<std::string> allowed = {"name", "description", "base", "configs", "grid", "zip", "seeds", "budget",
                                      "eval", "workers", "threads", "out", "collapse", "bootstrap", "baseline",
                                      "train_bin", "backend", "slurm"};
  allowed.insert(allowed.end(), extra_keys.begin(), extra_keys.end());
  check_keys(root, path, "the study file", allowed);

  StudySpec s;
  s.path = path;
  s.text = text;
  s.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  if (s.name.empty() || safe_name(s.name) != s.name || s.name.find(',') != std::string::npos)
    fail(path, root["name"], "'name' must be a plain file name (letters, digits, . - _): set `name:` when the "
                             "file's name is not one");
  if (root["description"]) s.description = root["description"].as<std::string>();
  s.configs = parse_configs(root, path);
  parse_schedule(root, path, s);
  parse_analysis(root, path, s);
  parse_backend(root, path, s);
  expand_runs(s);
  return s;
}

}  // namespace

// yaml-cpp's conversions throw their own exceptions on a node of the wrong kind; they become the
// file's own error, with the line.
StudySpec parse_study(const std::string& text, const std::string& path, const std::vector<std::string>& extra_keys) {
  try {
    return parse_study_node(text, path, extra_keys);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(wrong_type_message(path, e.mark.line + 1, e.msg));
  }
}

void expand_runs(StudySpec& s) {
  s.runs.clear();
  for (const auto& c : s.configs)
    for (const auto seed : s.seeds) s.runs.push_back(resolve_run(s, c, seed));
}

StudySpec select_runs(const StudySpec& spec, const std::vector<std::string>& names) {
  std::set<std::string> wanted;
  for (const auto& name : names) {
    const auto before = wanted.size();
    for (const auto& run : spec.runs)
      if (run.id == name || run.config == name) wanted.insert(run.id);
    if (wanted.size() == before) {
      std::string configs;
      for (const auto& c : spec.configs) configs += (configs.empty() ? "" : ", ") + c.name;
      throw std::invalid_argument(fmt::format("--only: '{}' is neither a config nor a run of study {}; its configs are "
                                              "{}, and a run is named CONFIG-sSEED (seeds {}..{})",
                                              name, spec.name, configs, spec.seeds.front(), spec.seeds.back()));
    }
  }
  StudySpec out = spec;
  out.runs.clear();
  for (const auto& run : spec.runs)
    if (wanted.count(run.id)) out.runs.push_back(run);
  out.selection = true;
  return out;
}

std::string describe_runs(const StudySpec& spec) {
  const std::size_t all = spec.configs.size() * spec.seeds.size();
  if (spec.selection) return fmt::format("{} of its {} runs (--only)", spec.runs.size(), all);
  return fmt::format("{} configs x {} seeds = {} runs", spec.configs.size(), spec.seeds.size(), spec.runs.size());
}

const std::vector<std::pair<std::string, std::string>>& study_owned_keys() { return kStudyOwned; }

namespace {

std::string learner_of(const StudyConfig& config) {
  std::string learner = "ppo";
  for (const auto& [k, v] : config.overrides)
    if (k == "learner") learner = v;
  return learner;
}

dqn::DqnConfig resolve_dqn_config(const StudySpec& spec, const StudyConfig& config, std::uint64_t seed) {
  dqn::DqnConfig cfg;
  try {
    for (const auto& [k, v] : config.overrides) {
      if (k == "learner") continue;
      if (k == "recipe") throw std::invalid_argument("'recipe' names a PPO recipe; dqn-train has none");
      dqn::set_key(cfg, k, v);
    }
    cfg.seed = seed;
    cfg.total_steps = spec.budget;
    if (spec.eval_every > 0) cfg.eval_every = spec.eval_every;
    if (spec.eval_episodes > 0) cfg.eval_episodes = spec.eval_episodes;
    cfg.threads = spec.threads;
    dqn::validate(cfg);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: config '{}' (learner dqn): {}", spec.path, config.name, e.what()));
  }
  return cfg;
}

}  // namespace

StudyRun resolve_run(const StudySpec& spec, const StudyConfig& config, std::uint64_t seed) {
  StudyRun run;
  run.id = config.name + "-s" + std::to_string(seed), run.config = config.name, run.seed = seed;
  run.learner = learner_of(config);
  if (run.learner == "dqn") {
    run.config_yaml = dqn::to_yaml(resolve_dqn_config(spec, config, seed));
  } else {
    run.cfg = resolve_run_config(spec, config, seed);
    run.config_yaml = ppo::to_yaml(run.cfg);
  }
  return run;
}

ppo::PpoConfig resolve_run_config(const StudySpec& spec, const StudyConfig& config, std::uint64_t seed) {
  // The task decides the defaults, so find env and continuous first.
  std::string env = "carracing";
  bool continuous = true;
  for (const auto& [k, v] : config.overrides) {
    if (k != "env" && k != "continuous") continue;
    ppo::PpoConfig probe;
    ppo::set_key(probe, k, v);
    if (k == "env") env = probe.env;
    if (k == "continuous") continuous = probe.continuous;
  }
  ppo::PpoConfig cfg = ppo::defaults_for(env, continuous);
  for (const auto& [k, v] : config.overrides)
    if (k == "recipe") ppo::apply_yaml_file(cfg, ppo::recipe_path(v));
  try {
    for (const auto& [k, v] : config.overrides)
      if (k != "recipe" && k != "learner") ppo::set_key(cfg, k, v);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: config '{}': {}", spec.path, config.name, e.what()));
  }
  cfg.seed = seed;
  cfg.total_steps = spec.budget;
  if (spec.eval_every > 0) cfg.eval_every = spec.eval_every;
  if (spec.eval_episodes > 0) cfg.eval_episodes = spec.eval_episodes;
  cfg.threads = spec.threads;
  try {
    ppo::validate(cfg);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: config '{}': {}", spec.path, config.name, e.what()));
  }
  return cfg;
}

}  // namespace kerb::studies
