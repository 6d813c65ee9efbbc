#pragma once
// manifest.json of a study directory: which study file made it (path and hash), the commit and
// library versions, and every run's status. Only `study run` writes it, atomically, after every
// change; the files of each run's directory stay the truth (a run is finished when its
// result.json exists), so a manifest lost or stale after a kill is rebuilt from the disk.
#include <cstdint>
#include <map>
#include <string>

namespace kerb::studies {

enum class RunStatus { kPending, kRunning, kDone, kDiverged, kFailed };
std::string to_string(RunStatus s);
RunStatus parse_run_status(const std::string& s);  // throws on an unknown word
bool finished(RunStatus s);                        // done or diverged: has a curve to report

struct RunRecord {
  std::string config;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::kPending;
  int exit_code = 0, attempts = 0;
  std::string config_hash, started, ended, message;
  double wall_s = 0;  // over the attempts since the last fresh start (a resume adds; a fresh start resets)
};

struct Manifest {
  std::string study, study_file, study_hash, commit, versions_json, created, updated;
  bool dirty = false;
  std::map<std::string, RunRecord> runs;  // by run id
};

std::string hash_text(const std::string& text);  // fnv1a-64 as 16 hex digits
std::string now_utc();                           // 2026-12-13T19:40:33Z
// Missing file: an empty manifest. A corrupt one is an error naming the file and the fix.
Manifest load_manifest(const std::string& path);
void save_manifest(const std::string& path, const Manifest& m);

}  // namespace kerb::studies
