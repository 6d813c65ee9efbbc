#pragma once
// A MuJoCo model and its data, owned together: loaded from an MJCF file with an error that names the
// path and carries MuJoCo's own message, freed on destruction. Also where Kerb's model files are.
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace kerb::env {

// The folder holding Kerb's model files (env/core/data_dir.h: $KERB_MODEL_DIR, the source tree, share/kerb/models).
std::string model_dir();

class MujocoModel {
 public:
  // Throws std::runtime_error naming the path: a missing file, a parse or compile error (with
  // MuJoCo's message), or a MuJoCo library other than the 2.2 this code is written against.
  explicit MujocoModel(const std::string& path);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  mjModel* model() const { return m_; }
  mjData* data() const { return d_; }
  const std::string& path() const { return path_; }
  int body(const char* name) const;  // throws if the model has no such body

 private:
  std::string path_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

}  // namespace kerb::env
