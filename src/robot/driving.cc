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

double TurnInPlace(double error, double max_turn) {
  constexpr double kMinTurn = 1.0, kSettled = DegToRad(1);
  const double omega = TurnToward(error, max_turn);
  if (std::abs(error) <= kSettled || std::abs(omega) >= kMinTurn) return omega;
  return std::copysign(std::min(kMinTurn, max_turn), error);
}

Command FaceThenGo(double error, double distance, double speed, double max_turn, double face_tolerance) {
  Command cmd;
  if (std::abs(error) > face_tolerance) {
    cmd.omega = TurnInPlace(error, max_turn);
    return cmd;
  }
  cmd.omega = TurnToward(error, max_turn);
  cmd.v = std::min(speed, 2.0 * distance) * std::cos(error);
  return cmd;
}

}  // namespace mbl
