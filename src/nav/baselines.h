#pragma once
// Honest baseline controllers to compare the behaviour tables against (`--controller`):
// - wall-follower: keeps the right-hand wall at a set distance with the PSDs;
// - random-walk: drives straight until blocked, then turns by a random angle.
// Both head for the red goal when they see it and succeed by the same perception-based
// criterion as the navigation goal-module; both fail by the same stuck / time-out rules.
#include <memory>
#include <string>

#include "core/rng.h"
#include "nav/nav_config.h"
#include "robot/robot_spec.h"
#include "run/goal_module.h"

namespace mbl {

/// "wall-follower" or "random-walk"; nullptr for another name.
std::unique_ptr<GoalModule> MakeBaseline(const std::string& name, const RobotSpec& robot, const NavConfig& config,
                                         Rng& rng);

}  // namespace mbl
