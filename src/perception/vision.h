#pragma once
// Vision: one camera frame in, the floor/obstacle boundary per image column and the red goal out
// (dissertation 2.4.1/2.4.3: "the distance to an obstacle is a function of the height of its base
// in the image"). The images of each step (raw, edges, goal mask) stay available for display.
// All buffers are allocated for the first frame and reused afterwards.
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <vector>

#include "perception/blur.h"
#include "perception/canny.h"
#include "robot/camera_model.h"
#include "robot/geometry.h"
#include "robot/robot_spec.h"
#include "robot/sensor_data.h"

namespace mbl {

/// Left / ahead / right of the robot's heading.
enum class Side { kLeft, kAhead, kRight };
const char* SideName(Side side);
/// Which side a bearing (rad, anticlockwise from the heading) is on.
Side SideOf(double bearing, double ahead_half_width);

struct GoalThresholds {
  int hue_low_max = 10;      ///< OpenCV hue (0..180): red is [0, hue_low_max] ...
  int hue_high_min = 170;    ///< ... or [hue_high_min, 180) (red wraps around hue 0)
  int saturation_min = 120;  ///< 0..255
  int value_min = 60;        ///< 0..255
  int min_pixels = 4;        ///< px, smaller blobs are noise (the goal is the largest blob)
};

struct VisionConfig {
  double canny_low = 24;  ///< Canny hysteresis thresholds (gradient units)
  double canny_high =
      48;  ///< (a wall facing the camera can be only 18 grey levels off the floor: a Sobel step of 72, about 60 after the blur)
  double awareness = 2.0;  ///< m, the floor beyond this is not searched
  /// px, standard deviation of a Gaussian blur before the edges (0: none; at most 1.2): a real
  /// camera's pixel noise would otherwise make edges all over the floor (docs/noise.md)
  double edge_blur = 0.7;
  double ahead_half_width = DegToRad(10);  ///< rad, "ahead" is within this of the heading
  GoalThresholds goal;
};

/// What one image column says about the floor: where the floor ends in that column's direction.
struct FloorRay {
  Vec2 end;               ///< m, robot frame: the obstacle's base, or the farthest floor searched
  bool obstacle = false;  ///< true: an obstacle's base; false: free floor up to `end`
  double near = 0;        ///< m from the robot centre to the nearest floor the column sees
};

/// The red goal as seen in one frame.
struct GoalObservation {
  bool visible = false;
  Side side = Side::kAhead;
  double bearing = 0;              ///< rad, robot frame, anticlockwise from the heading
  double width = 0;                ///< rad, apparent angular width
  int pixels = 0;                  ///< px, area of the largest red blob
  std::optional<double> distance;  ///< m, robot centre to the goal's base, when the base is in view
  double time = 0;                 ///< s, time of the frame it was seen in
};

class Vision {
 public:
  explicit Vision(const CameraSpec& spec, VisionConfig config = {});

  /// Processes one frame (its own pan and tilt are used); replaces Rays(), Goal() and the images.
  void Process(const CameraFrame& frame);

  /// One ray per image column (left to right); empty when no floor within awareness is visible.
  std::span<const FloorRay> Rays() const { return {rays_.data(), ray_count_}; }
  const GoalObservation& Goal() const { return goal_; }
  /// The camera geometry of the last frame.
  const CameraModel& Camera() const { return camera_; }
  const VisionConfig& Config() const { return config_; }

  const cv::Mat& Raw() const { return raw_; }             ///< CV_8UC3, RGB: the last frame
  const cv::Mat& Edges() const { return edges_; }         ///< CV_8UC1, 255 on edges (lower part)
  const cv::Mat& Value() const { return value_; }         ///< CV_8UC1, max(R, G, B): what edges run on
  const cv::Mat& GoalMask() const { return goal_mask_; }  ///< CV_8UC1, 255 on red
  /// First image row that was searched for edges in the last frame.
  int SearchTop() const { return search_top_; }

 private:
  void Allocate(int width, int height);
  void FindBoundary();
  void FindValueAndGoalRows();
  void FindGoal(double time);
  double RefineRow(int col, int row) const;

  CameraSpec spec_;
  VisionConfig config_;
  CameraModel camera_;
  cv::Mat raw_;  // a copy of the last frame: the frame's own buffer goes back to the robot
  cv::Mat hsv_, value_, smooth_, edges_, goal_mask_;
  std::optional<SmallGaussian> blur_;
  CannyEdges canny_;
  cv::Mat low_;                                      // min(R, G, B) (scratch)
  std::vector<uint8_t> goal_rows_;                   // per row: 1 = holds a goal candidate pixel
  cv::Mat blob_labels_, blob_stats_, blob_centres_;  // scratch: the goal mask's blobs
  std::vector<FloorRay> rays_;
  size_t ray_count_ = 0;
  int search_top_ = 0;
  GoalObservation goal_;
};

}  // namespace mbl
