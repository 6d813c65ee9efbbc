#include "ppo/faults.h"

#include <stdexcept>

namespace kerb::ppo {

UpdateHooks fault_hooks(const std::string& fault) {
  UpdateHooks h;
  if (fault == "none") return h;
  if (fault == "flip_advantage") {
    h.after_gae = [](std::vector<float>& adv) {
      for (float& a : adv) a = -a;
    };
  } else if (fault == "no_truncation_bootstrap") {
    h.before_gae = [](Rollout& ro) {
      for (std::size_t k = 0; k < ro.truncated.size(); ++k)
        if (ro.truncated[k]) ro.terminated[k] = 1, ro.truncated[k] = 0;
    };
  } else {
    throw std::invalid_argument("fault must be none, flip_advantage or no_truncation_bootstrap, got '" + fault + "'");
  }
  return h;
}

}  // namespace kerb::ppo
