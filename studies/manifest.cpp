#include "studies/manifest.h"

#include <ctime>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "util/file_io.h"
#include "util/checksum.h"

namespace kerb::studies {

std::string to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kPending: return "pending";
    case RunStatus::kRunning: return "running";
    case RunStatus::kDone: return "done";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kFailed: return "failed";
  }
  return "?";
}

RunStatus parse_run_status(const std::string& s) {
  for (auto v : {RunStatus::kPending, RunStatus::kRunning, RunStatus::kDone, RunStatus::kDiverged, RunStatus::kFailed})
    if (to_string(v) == s) return v;
  throw std::invalid_argument("unknown run status '" + s + "'");
}

bool finished(RunStatus s) { return s == RunStatus::kDone || s == RunStatus::kDiverged; }

std::string hash_text(const std::string& text) { return fmt::format("{:016x}", util::fnv1a(text.data(), text.size())); }

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

Manifest load_manifest(const std::string& path) {
  Manifest m;
  if (!std::filesystem::exists(path)) return m;
  try {
    const auto j = nlohmann::json::parse(util::read_file(path));
    m.study = j.at("study");
    m.study_file = j.at("study_file");
    m.study_hash = j.at("study_hash");
    m.commit = j.value("commit", "unknown");
    m.dirty = j.value("dirty", false);
    m.versions_json = j.contains("versions") ? j["versions"].dump() : "{}";
    m.created = j.value("created", "");
    m.updated = j.value("updated", "");
    for (const auto& [id, r] : j.at("runs").items()) {
      RunRecord rec;
      rec.config = r.at("config");
      rec.seed = r.at("seed");
      rec.status = parse_run_status(r.at("status"));
      rec.exit_code = r.value("exit_code", 0);
      rec.attempts = r.value("attempts", 0);
      rec.config_hash = r.value("config_hash", "");
      rec.started = r.value("started", "");
      rec.ended = r.value("ended", "");
      rec.message = r.value("message", "");
      rec.wall_s = r.value("wall_s", 0.0);
      m.runs[id] = rec;
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("'{}' is not a readable study manifest ({}); move it aside and rerun "
                                         "`study run`: it is rebuilt from the run directories",
                                         path, e.what()));
  }
  return m;
}

void save_manifest(const std::string& path, const Manifest& m) {
  nlohmann::ordered_json j;
  j["study"] = m.study;
  j["study_file"] = m.study_file;
  j["study_hash"] = m.study_hash;
  j["commit"] = m.commit;
  j["dirty"] = m.dirty;
  j["versions"] = nlohmann::ordered_json::parse(m.versions_json.empty() ? "{}" : m.versions_json);
  j["created"] = m.created;
  j["updated"] = m.updated;
  auto& runs = j["runs"];
  runs = nlohmann::ordered_json::object();
  for (const auto& [id, r] : m.runs) {
    runs[id] = {{"config", r.config},           {"seed", r.seed},       {"status", to_string(r.status)},
                {"exit_code", r.exit_code},     {"attempts", r.attempts}, {"config_hash", r.config_hash},
                {"started", r.started},         {"ended", r.ended},     {"wall_s", r.wall_s},
                {"message", r.message}};
  }
  util::write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace kerb::studies
