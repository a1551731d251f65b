#pragma once
// The cautious trajectory driver: rotates on the spot to face a point, then drives towards it
// at a conservative speed. The learned drivers (src/learn) keep the same contract
// (robot/driving.h).
#include "nav/nav_config.h"
#include "robot/driving.h"

namespace mbl {

class CautiousDriver final : public Driver {
 public:
  explicit CautiousDriver(const NavConfig& config) : config_(config) {}
  Command Drive(const DriveInput& input, const RobotSpec& robot) override;

 private:
  NavConfig config_;
};

}  // namespace mbl
