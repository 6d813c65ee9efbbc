#pragma once
// Learning-rate schedules over a run of `total` updates: constant, linear to 0 (PPO's annealing:
// update u of total gets lr * (1 - u / total)), and cosine to 0.
#include <string>

namespace kerb::optim {

enum class ScheduleKind { kConstant, kLinear, kCosine };

struct Schedule {
  ScheduleKind kind = ScheduleKind::kConstant;
  double base_lr = 3e-4;
  long total = 1;

  // lr for update u in [0, total); u >= total gives the final value.
  double at(long u) const;
};

// "constant", "linear", "cosine"; anything else throws std::invalid_argument listing them.
ScheduleKind parse_schedule(const std::string& name);

}  // namespace kerb::optim
