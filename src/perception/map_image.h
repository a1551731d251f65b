#pragma once
// Drawing the spatial map in the dissertation's colours (2.4.1), for `mbl perceive` and the
// console: grey accessible area, yellow areas of interest, white camera and orange PSD boundary
// points, red arcs where more sensing is needed, the thread (light blue / tea), the camera's
// floor footprint (white outline) and the robot (white triangle). Robot heading points up.
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "perception/spatial_map.h"
#include "perception/thread.h"
#include "robot/camera_model.h"

namespace mbl {

struct MapImageOptions {
  int size = 640;               ///< px, the image is size x size
  double scale = 150;           ///< px per metre
  double robot_radius = 0.093;  ///< m
};

/// The camera's floor footprint within `awareness` (m): a closed outline, robot frame, m.
std::vector<Vec2> FloorFootprint(const CameraModel& camera, double awareness);

/// Draws the map (BGR, CV_8UC3). `odometry` places the thread (odometry frame) around the robot.
cv::Mat DrawMap(const SpatialMap& map, const Thread& thread, const Pose2& odometry, std::span<const Vec2> footprint,
                const MapImageOptions& options = {});

}  // namespace mbl
