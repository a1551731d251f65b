#pragma once
// SensorData and Command: the packets that cross the robot interface (what would cross a wire
// to a real robot). Plain data, each reading with its own timestamp.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/geometry.h"

namespace mbl {

/// An 8-bit RGB image, row-major, row 0 at the top.
struct Image {
  int width = 0;             ///< px
  int height = 0;            ///< px
  std::vector<uint8_t> rgb;  ///< width * height * 3 bytes
  friend bool operator==(const Image&, const Image&) = default;
};

struct PsdReading {
  double time = 0;      ///< s, simulated time of the measurement
  double distance = 0;  ///< m; +infinity when nothing is within range
  friend bool operator==(const PsdReading&, const PsdReading&) = default;
};

/// One frame's draws of the simulated camera noise (sim/noise.h applies them): exposure gain,
/// where its window into the table of Gaussian levels starts, px of motion blur.
struct CameraNoiseDraws {
  float gain = 1;
  uint32_t offset = 0;
  float smear = 0;
  friend bool operator==(const CameraNoiseDraws&, const CameraNoiseDraws&) = default;
};

/// Where a camera was in the world and where it looked (ground truth, known only in simulation).
struct CameraView {
  Vec2 position;      ///< m, world frame
  double height = 0;  ///< m above the floor
  double yaw = 0;     ///< rad, world heading of the optical axis (robot heading + pan)
  double tilt = 0;    ///< rad, negative looks down
  friend bool operator==(const CameraView&, const CameraView&) = default;
};

struct CameraFrame {
  double time = 0;     ///< s, simulated time the frame was taken
  uint64_t index = 0;  ///< frame counter since start
  double pan = 0;      ///< rad, actual servo pan angle when taken
  double tilt = 0;     ///< rad
  Image image;
  /// A simulated frame under camera noise: the renderer's noise-free image and the draws that
  /// made `image` of it. A recording keeps these instead of the noisy pixels (exact, and a
  /// fraction of the cost to compress). Unset from real robots and without noise; how the frame
  /// was made, not what was sensed, so not part of equality.
  std::shared_ptr<const Image> render;
  std::optional<CameraNoiseDraws> noise;
  /// A simulated frame's true view and the scene's objects' true poses when it was taken: with
  /// the scene they make `render` again, so a recording keeps these few numbers instead of pixels.
  std::optional<CameraView> view;
  std::vector<Pose2> objects;
  friend bool operator==(const CameraFrame& a, const CameraFrame& b) {
    return a.time == b.time && a.index == b.index && a.pan == b.pan && a.tilt == b.tilt && a.image == b.image;
  }
};

struct SensorData {
  double time = 0;                    ///< s, simulated time of this packet
  std::vector<PsdReading> psd;        ///< in RobotSpec::psds order
  std::optional<CameraFrame> camera;  ///< set only when a new frame arrived since the last sense
  double camera_pan = 0;              ///< rad, current pan servo angle
  Pose2 odometry;                     ///< m, rad: integrated wheel-encoder pose (the robot's belief)
  int64_t ticks_left = 0;             ///< encoder ticks since start
  int64_t ticks_right = 0;            ///< encoder ticks since start
  friend bool operator==(const SensorData&, const SensorData&) = default;
};

/// A motion and camera command.
struct Command {
  double v = 0;                      ///< m/s forward speed
  double omega = 0;                  ///< rad/s, anticlockwise positive
  std::optional<double> camera_pan;  ///< rad, target pan angle (unchanged when unset)
  friend bool operator==(const Command&, const Command&) = default;
};

/// What only a simulator (or a motion-capture system) knows: for scoring and display, never
/// for control.
struct GroundTruth {
  Pose2 pose;                  ///< m, rad, world frame
  int64_t collisions = 0;      ///< contacts begun with walls and objects since start
  std::vector<Pose2> objects;  ///< m, rad, world frame: every object of the scene, in its order
};

/// Why a robot cannot go on (a sensor stream stopped, a second publisher of its commands, an
/// interrupt): the run ends with its goal-module failed for `reason`.
struct RobotFault {
  std::string reason;   ///< as run results name it, e.g. "sensor_timeout"
  std::string message;  ///< what happened, for people
};

/// The robot interface: the controller only ever senses and acts through this.
class Robot {
 public:
  virtual ~Robot() = default;
  /// Advances to the next control tick (simulated robots) and returns the sensed data.
  virtual SensorData Sense() = 0;
  /// Applies a command until the next one.
  virtual void Act(const Command& command) = 0;
  /// Hands back a packet the caller is done with, so that its buffers (the camera image) can be
  /// reused for later ones rather than allocated and zeroed anew.
  virtual void Recycle(SensorData&& /*data*/) {}
  /// Ground truth where there is any (a simulator); nullopt on a robot without it.
  virtual std::optional<GroundTruth> Truth() const { return std::nullopt; }
  /// Set once the robot cannot go on (a simulator never faults); the runner then stops.
  virtual std::optional<RobotFault> Fault() const { return std::nullopt; }
};

}  // namespace mbl
