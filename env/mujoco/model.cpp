#include "env/mujoco/model.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "env/core/data_dir.h"

namespace kerb::env {

namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory. A run
// directory should hold only what Kerb writes, so warnings (e.g. a simulation that goes unstable
// and is reset) go to stderr instead.
void warn_to_stderr(const char* msg) { std::fprintf(stderr, "mujoco warning: %s\n", msg); }

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = warn_to_stderr; });
}

}  // namespace

std::string model_dir() { return data_dir(DataKind::kModels); }

MujocoModel::MujocoModel(const std::string& path) : path_(path) {
  install_handlers();
  if (mj_version() / 10 != mjVERSION_HEADER / 10)
    throw std::runtime_error("MuJoCo library is version " + std::to_string(mj_version()) +
                             " but Kerb was built against " + std::to_string(mjVERSION_HEADER) +
                             "; install the libmujoco that matches libmujoco-dev");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("MuJoCo model " + path + ": no such file (set KERB_MODEL_DIR to the folder "
                             "holding hopper.xml, walker2d.xml, half_cheetah.xml and ant.xml)");
  char error[1000] = "";
  m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m_) throw std::runtime_error("MuJoCo model " + path + ": " + (error[0] ? error : "could not be loaded"));
  d_ = mj_makeData(m_);
  if (!d_) {
    mj_deleteModel(m_);
    throw std::runtime_error("MuJoCo model " + path + ": could not allocate its data");
  }
}

MujocoModel::~MujocoModel() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

int MujocoModel::body(const char* name) const {
  const int id = mj_name2id(m_, mjOBJ_BODY, name);
  if (id < 0) throw std::runtime_error("MuJoCo model " + path_ + " has no body named '" + name + "'");
  return id;
}

}  // namespace kerb::env
