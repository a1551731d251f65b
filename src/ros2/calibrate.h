#pragma once
// Calibration (dissertation 3.6.1, "calibrating the simulator's dynamics against the real
// robot"): `mbl calibrate --robot ros2` drives a short, safe sequence of steps and fits, from the
// odometry and camera stamps that come back, the figures the simulator's motion model has: the
// acceleration and turn-acceleration limits, the motors' first-order lag, the wheels' deadband,
// the odometry's scale (against the front PSD, when a wall is ahead) and the camera's latency.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "robot/sensor_data.h"
#include "ros2/profile.h"

namespace mbl::ros2 {

struct CalibrateOptions {
  double area = 0.5;           ///< m: the robot stays within this distance of where it started
  double min_distance = 0.15;  ///< m: any PSD nearer than this ends the sequence (robot stopped)
  double speed = 0.3;          ///< m/s of the straight steps
  double turn = 2.0;           ///< rad/s of the turning steps
};

/// One tick of a step: the command sent and what came back.
struct CalibrationSample {
  double time = 0;  ///< s, robot time of the odometry
  Command command;  ///< sent after this tick's data
  Pose2 odometry;
  std::vector<PsdReading> psd;
};

/// The first-order-lag, deadband and rate-limit model of sim/physics.cc, driven by `samples`'
/// commands: the displacement (m, or rad for `turning`) it predicts over each tick interval.
std::vector<double> ModelSteps(const std::vector<CalibrationSample>& samples, bool turning, double accel, double lag,
                               double deadband = 0, double half_base = 0.045);

/// Fits the acceleration limit (m/s^2, or rad/s^2 when `turning`), the lag (s) and, turning, a
/// gain (what the odometry makes of a commanded turn: the wheel base as it truly is) to a step
/// response by least squares over a grid; rms is the error per tick.
struct StepFit {
  double accel = 0, lag = 0, gain = 1, rms = 0;
};
StepFit FitStep(const std::vector<CalibrationSample>& samples, bool turning);

/// Drives the sequence on `robot` (sensed and commanded through the Robot interface) and fits.
/// Throws InputError ("calibrate") when a PSD or the area ends it early, or the robot faults.
Calibration Calibrate(Robot& robot, const RobotSpec& spec, const CalibrateOptions& options, std::ostream& log);

/// `profile_text` with its calibration replaced by `c` (and its robot file named so that the
/// result works from anywhere): what `mbl calibrate -o` writes.
std::string WithCalibration(const std::string& profile_text, const Ros2Profile& profile, const Calibration& c);

}  // namespace mbl::ros2
