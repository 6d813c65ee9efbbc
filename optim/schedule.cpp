#include "optim/schedule.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kerb::optim {

double Schedule::at(long u) const {
  if (total <= 0) throw std::invalid_argument("schedule.total must be > 0");
  const double frac = std::clamp(static_cast<double>(u) / static_cast<double>(total), 0.0, 1.0);
  switch (kind) {
    case ScheduleKind::kConstant: return base_lr;
    case ScheduleKind::kLinear: return base_lr * (1.0 - frac);
    case ScheduleKind::kCosine: return base_lr * 0.5 * (1.0 + std::cos(std::numbers::pi * frac));
  }
  return base_lr;
}

ScheduleKind parse_schedule(const std::string& name) {
  if (name == "constant") return ScheduleKind::kConstant;
  if (name == "linear") return ScheduleKind::kLinear;
  if (name == "cosine") return ScheduleKind::kCosine;
  throw std::invalid_argument("unknown lr schedule '" + name + "'; use constant, linear or cosine");
}

}  // namespace kerb::optim
