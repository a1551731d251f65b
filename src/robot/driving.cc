#include "robot/driving.h"

#include <algorithm>
#include <cmath>

namespace mbl {

const char* GoalKindName(GoalKind kind) {
  switch (kind) {
    case GoalKind::kNone: return "none";
    case GoalKind::kHeading: return "heading";
    case GoalKind::kPoint: return "point";
  }
  return "none";
}

double TurnToward(double error, double max_turn) { return std::clamp(4.0 * error, -max_turn, max_turn); }

Command FaceThenGo(double error, double distance, double speed, double max_turn, double face_tolerance) {
  Command cmd;
  cmd.omega = TurnToward(error, max_turn);
  if (std::abs(error) <= face_tolerance) cmd.v = std::min(speed, 2.0 * distance) * std::cos(error);
  return cmd;
}

}  // namespace mbl
