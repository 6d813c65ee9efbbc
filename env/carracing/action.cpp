#include "env/carracing/action.h"

#include <cmath>
#include <stdexcept>

namespace kerb::env {

Action discrete_to_continuous(int action) {
  switch (action) {
    case 0: return {0.0, 0.0, 0.0};
    case 1: return {+0.6, 0.0, 0.0};
    case 2: return {-0.6, 0.0, 0.0};
    case 3: return {0.0, 0.2, 0.0};
    case 4: return {0.0, 0.0, 0.8};
    default:
      throw std::invalid_argument("discrete action " + std::to_string(action) +
                                  " is out of range; CarRacing's discrete actions are 0..4 "
                                  "(nothing, right, left, gas, brake)");
  }
}

void check_action(const Action& a) {
  const std::array<std::pair<const char*, double>, 3> parts = {{{"steer", a.steer}, {"gas", a.gas}, {"brake", a.brake}}};
  for (const auto& [name, v] : parts)
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("action.") + name + " is " + (std::isnan(v) ? "NaN" : "infinite") +
                                  "; CarRacing needs finite actions (steer in [-1,1], gas and brake in [0,1]) — "
                                  "check the policy output for NaN before stepping");
}

}  // namespace kerb::env
