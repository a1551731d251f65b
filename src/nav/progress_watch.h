#pragma once
// ProgressWatch: the goal-module failure rules shared by every controller: stuck (no progress
// beyond a radius for stuck_time seconds of commanded motion) and timed out.
#include "nav/nav_config.h"
#include "robot/sensor_data.h"
#include "run/goal_module.h"

namespace mbl {

class ProgressWatch {
 public:
  explicit ProgressWatch(const NavConfig& config) : config_(config) {}
  /// After each tick's command; returns the failure reason, or kNone while all is well.
  FailReason Check(double time, const Pose2& odometry, const Command& command);

 private:
  NavConfig config_;
  bool started_ = false;
  double start_time_ = 0;
  double last_time_ = 0;
  Vec2 anchor_;
  double commanded_ = 0;  // s of commanded motion since leaving the last anchor
};

}  // namespace mbl
