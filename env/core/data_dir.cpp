#include "env/core/data_dir.h"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace kerb::env {
namespace {

struct Kind {
  const char* env_var;
  const char* source;   // under the source tree
  const char* shared;   // under share/kerb
};

Kind kind_of(DataKind k) {
  switch (k) {
    case DataKind::kModels: return {"KERB_MODEL_DIR", "env/mujoco/models", "models"};
    case DataKind::kRecipes: return {"KERB_RECIPE_DIR", "ppo/recipes", "recipes"};
    case DataKind::kStudies: return {"KERB_STUDY_DIR", "studies", "studies"};
  }
  return {"", "", ""};
}

}  // namespace

std::vector<std::string> data_dir_candidates(DataKind kind) {
  const Kind k = kind_of(kind);
  std::vector<std::string> c;
  if (const char* e = std::getenv(k.env_var); e && *e) return {e};
  c.push_back(std::string(KERB_SOURCE_ROOT) + "/" + k.source);
  c.push_back(std::string(KERB_INSTALL_DATA_ROOT) + "/" + k.shared);
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) c.push_back((exe.parent_path().parent_path() / "share/kerb" / k.shared).string());
  return c;
}

std::string data_dir(DataKind kind) {
  const auto c = data_dir_candidates(kind);
  std::error_code ec;
  for (const auto& d : c)
    if (fs::is_directory(d, ec)) return d;
  return c.front();
}

}  // namespace kerb::env
