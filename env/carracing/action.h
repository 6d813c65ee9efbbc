#pragma once
// CarRacing's actions: continuous (steer in [-1,1], gas and brake in [0,1]) and the five discrete
// actions with their exact continuous equivalents.
#include <array>
#include <string>

namespace kerb::env {

struct Action {
  double steer = 0, gas = 0, brake = 0;
};

inline constexpr int kNumDiscreteActions = 5;

// 0 nothing, 1 right (+0.6), 2 left (-0.6), 3 gas 0.2, 4 brake 0.8. Throws std::invalid_argument
// for any other value.
Action discrete_to_continuous(int action);

// Throws std::invalid_argument naming the component when an action is NaN or infinite. Values out
// of range are passed through as Gymnasium does (gas is clipped by the car, brake >= 0.9 locks).
void check_action(const Action& a);

}  // namespace kerb::env
