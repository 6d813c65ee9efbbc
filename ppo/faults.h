#pragma once
// Deliberate breakages of PPO, for the collapse tests that check the harness flags a broken learner
// (config key `fault`): "flip_advantage" makes the policy climb away from good actions;
// "no_truncation_bootstrap" treats a time limit as a terminal state. "none" changes nothing.
#include <string>

#include "ppo/update.h"

namespace kerb::ppo {

UpdateHooks fault_hooks(const std::string& fault);

}  // namespace kerb::ppo
