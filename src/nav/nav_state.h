#pragma once
// The navigation goal-module's own memory: the interim goal the actions set and the drivers
// pursue, and the short history the monitors read. Everything is in the believed frame (the
// odometry corrected by the Localizer; "odometry" below): the robot never knows its true pose.
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "nav/explore_map.h"
#include "robot/driving.h"
#include "robot/geometry.h"

namespace mbl {

/// The interim goal the actions set and the drivers pursue; `action` is a NavAction.
using InterimGoal = DriveGoal;

/// A ring of recent (time, heading) samples for the heading-change monitors.
class HeadingHistory {
 public:
  static constexpr int kSize = 256;
  void Add(double time, double heading) {
    head_ = (head_ + 1) % kSize;
    samples_[head_] = {time, heading};
    size_ = std::min(size_ + 1, kSize);
  }
  /// Heading change (rad, anticlockwise positive, unwrapped) over the last `window` seconds.
  double Change(double now, double window) const {
    if (size_ == 0) return 0;
    double change = 0;
    for (int i = 0; i + 1 < size_; ++i) {
      const Sample& newer = samples_[(head_ - i + kSize) % kSize];
      const Sample& older = samples_[(head_ - i - 1 + kSize) % kSize];
      if (now - older.time > window) break;
      change += WrapAngle(newer.heading - older.heading);
    }
    return change;
  }
  void Clear() { size_ = 0; }

 private:
  struct Sample {
    double time = 0;
    double heading = 0;
  };
  std::array<Sample, kSize> samples_{};
  int head_ = 0;
  int size_ = 0;
};

/// Where the robot has spent its time: seconds per 0.25 m cell of the odometry frame, on a fixed
/// 40 m x 40 m grid centred on the start (time outside it is not counted). The explorer's memory
/// of "been there": areas of interest that lead back to visited places are worth less.
class VisitMap {
 public:
  static constexpr int kCells = 160;
  static constexpr double kCell = 0.25;  ///< m

  void Add(Vec2 p, double seconds) {
    if (const int i = Index(p); i >= 0) seconds_[static_cast<size_t>(i)] += static_cast<float>(seconds);
  }
  /// Seconds spent in the 3 x 3 cells around `p` (0 outside the grid).
  double Around(Vec2 p) const {
    const int cx = Cell(p.x), cy = Cell(p.y);
    double sum = 0;
    for (int y = cy - 1; y <= cy + 1; ++y) {
      for (int x = cx - 1; x <= cx + 1; ++x) {
        if (x >= 0 && y >= 0 && x < kCells && y < kCells) sum += seconds_[static_cast<size_t>(y * kCells + x)];
      }
    }
    return sum;
  }

 private:
  static int Cell(double v) { return static_cast<int>(std::floor(v / kCell)) + kCells / 2; }
  static int Index(Vec2 p) {
    const int x = Cell(p.x), y = Cell(p.y);
    return x >= 0 && y >= 0 && x < kCells && y < kCells ? y * kCells + x : -1;
  }
  std::array<float, kCells * kCells> seconds_{};
};

/// A ring of recent positions (one every 0.25 s) for LINGERING: has the robot left a small circle?
class PositionHistory {
 public:
  static constexpr int kSize = 128;  // 32 s at 0.25 s
  void Add(double time, Vec2 p) {
    if (size_ > 0 && time - samples_[head_].time < 0.25) return;
    head_ = (head_ + 1) % kSize;
    samples_[head_] = {time, p};
    size_ = std::min(size_ + 1, kSize);
  }
  /// Whether every sample of the last `window` seconds lies within `radius` of `p`, and the
  /// history reaches back that far.
  bool StayedWithin(double now, double window, Vec2 p, double radius) const {
    for (int i = 0; i < size_; ++i) {
      const Sample& s = samples_[(head_ - i + kSize) % kSize];
      if (Norm(s.position - p) > radius) return false;
      if (now - s.time >= window) return true;
    }
    return false;
  }

 private:
  struct Sample {
    double time = 0;
    Vec2 position;
  };
  std::array<Sample, kSize> samples_{};
  int head_ = 0;
  int size_ = 0;
};

struct NavState {
  double time = 0;            ///< s, of the current tick
  Pose2 odometry;             ///< the robot's belief of its pose
  InterimGoal goal;           ///< the current motion goal
  bool cancelled = false;     ///< the last point goal was cancelled (no longer accessible)
  int previous_goal = -1;     ///< action (NavAction) of the previous motion goal (-1 = none yet)
  int previous_rotation = 0;  ///< +1 / -1: the previous movement goal turned left / right
  double camera_target = 0;   ///< rad, commanded pan
  double camera_command_time = -std::numeric_limits<double>::infinity();   ///< s
  double suspend_until = -std::numeric_limits<double>::infinity();         ///< s
  double motion_decision_time = -std::numeric_limits<double>::infinity();  ///< s, last motion goal set
  double motion_end_time = 0;     ///< s, when the last motion goal ended (reached, cancelled, stopped)
  double camera_settle_time = 0;  ///< s, when the commanded pan was (or will be) reached
  double last_frame_time = -std::numeric_limits<double>::infinity();  ///< s, newest processed frame (taken)
  double frame_latency = 0;                                           ///< s from taking the newest frame to its arrival
  double goal_seen_time = -std::numeric_limits<double>::infinity();   ///< s, goal last visible
  double goal_seen_bearing = 0;   ///< rad, odometry frame, where the goal was last seen
  double goal_seen_distance = 0;  ///< m, 0 when its base was not in view
  bool no_effect = false;         ///< the previous tick's chosen action could do nothing
  int goal_close_frames = 0;      ///< camera frames in a row that saw the goal within reach
  bool end_goal_reached = false;  ///< the goal-module's goal is reached (from perception / odometry)
  HeadingHistory headings;
  double heading_change = 0;  ///< rad, headings.Change over the config's heading_window (three monitors ask)
  PositionHistory positions;
  VisitMap visits;
  ExploreMap explore;  ///< the long memory of the maze (MX, FRONTIER_*)

  bool Pursuing() const { return goal.kind != GoalKind::kNone; }
  bool Suspended() const { return time < suspend_until; }
};

}  // namespace mbl
