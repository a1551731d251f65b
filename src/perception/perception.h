#pragma once
// Perception: the entry point the navigation monitors use. Each tick it turns the robot's own
// SensorData (never ground truth) into the vision results, the spatial map and the thread.
// A camera frame may arrive some time after it was taken (a real camera's read-out, or the
// simulator's --camera-latency): what it saw is moved from the odometry pose of that moment to the
// current one before it joins the map.
#include <array>
#include <optional>
#include <vector>

#include "perception/spatial_map.h"
#include "perception/thread.h"
#include "perception/vision.h"
#include "robot/robot_spec.h"
#include "robot/sensor_data.h"

namespace mbl {

struct PerceptionConfig {
  VisionConfig vision;
  MapConfig map;               ///< robot_radius_mm is taken from the RobotSpec
  int thread_spacing_mm = 50;  ///< mm between thread points
  /// Consecutive lost PSD readings ("nothing in range") before the map believes them: a
  /// triangulation sensor loses echoes at grazing angles, and one lost echo must not clear a
  /// wall it saw a reading ago. 1: every reading counts.
  int psd_lost_to_clear = 2;
};

class Perception {
 public:
  explicit Perception(const RobotSpec& spec, PerceptionConfig config = {});

  /// One tick: vision on a new camera frame (if any), then map and thread updates, with the
  /// robot at `pose` (its believed pose: the odometry, or the odometry corrected against a map).
  void Update(const SensorData& data, const Pose2& pose);
  void Update(const SensorData& data) { Update(data, data.odometry); }

  const RobotSpec& Spec() const { return spec_; }
  const SpatialMap& Map() const { return map_; }
  const Thread& Trail() const { return thread_; }
  /// Vision of the last frame; nullopt for a robot without a camera.
  const std::optional<Vision>& Camera() const { return vision_; }
  /// The goal as seen in the last camera frame, robot frame of now (visible = false without one).
  const GoalObservation& Goal() const { return goal_; }
  /// The pose of the last update.
  const Pose2& Odometry() const { return odometry_; }

 private:
  RobotSpec spec_;
  std::optional<Vision> vision_;
  SpatialMap map_;
  Thread thread_;
  std::vector<PsdRay> psd_;
  std::vector<PsdRay> psd_used_;  // this tick's readings the map takes
  std::vector<double> psd_time_;  // per PSD: the time of the last reading counted
  std::vector<int> psd_lost_;     // per PSD: lost readings in a row
  PerceptionConfig config_;
  GoalObservation goal_;
  Pose2 odometry_;
  // The odometry of recent updates (ring), to find where the robot was when a frame was taken.
  struct Past {
    double time = -1;
    Pose2 odometry;
  };
  std::array<Past, 32> past_{};
  size_t past_next_ = 0;
  std::vector<FloorRay> rays_;  // the last frame's rays in the robot frame of now
  Pose2 OdometryAt(double time) const;
};

}  // namespace mbl
