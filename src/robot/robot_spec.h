#pragma once
// RobotSpec: the static description of a robot, read from an EyeSim `.robi` file
// (millimetres and degrees in the file, SI units here).
#include <optional>
#include <string>
#include <vector>

#include "robot/geometry.h"

namespace mbl {

/// One PSD (infrared position-sensitive distance) sensor.
struct PsdSpec {
  std::string name;         ///< e.g. "PSD_FRONT"
  int id = 0;               ///< EyeSim hdt id (0 when the file gives none)
  Vec3 position;            ///< m, relative to the robot centre (x forward, y left, z up)
  double angle = 0;         ///< rad, direction in the x-y plane, anticlockwise from forward
  double min_range = 0.05;  ///< m
  double max_range = 2.0;   ///< m
};

/// The camera, optionally on pan (SERVO1) and tilt (SERVO2) servos.
struct CameraSpec {
  Vec3 position{0.045, 0, 0.072};    ///< m, relative to the robot centre
  double pan = 0;                    ///< rad, default pan angle (anticlockwise positive)
  double tilt = DegToRad(-5);        ///< rad, negative looks down
  bool pan_servo = false;            ///< true when the pan angle is servo-controlled
  bool tilt_servo = false;           ///< true when the tilt angle is servo-controlled
  double pan_min = DegToRad(-90);    ///< rad
  double pan_max = DegToRad(90);     ///< rad
  double tilt_min = DegToRad(-90);   ///< rad
  double tilt_max = DegToRad(90);    ///< rad
  double pan_speed = DegToRad(180);  ///< rad/s, servo slew rate
  int width = 160;                   ///< px
  int height = 120;                  ///< px
  double hfov = DegToRad(60);        ///< rad, horizontal field of view
  double frame_rate = 10;            ///< Hz
};

/// Wheels and encoders of a differential drive.
struct WheelSpec {
  double diameter = 0.054;           ///< m
  double max_rate = DegToRad(3600);  ///< rad/s, wheel rotational velocity limit
  int ticks_per_rev = 1100;          ///< encoder ticks per wheel revolution
  double base = 0.090;               ///< m, distance between the wheels
};

struct RobotSpec {
  std::string name = "robot";
  double diameter = 0.186;                 ///< m, the robot is modelled as a disc
  double max_speed = 0.6;                  ///< m/s
  double max_turn = DegToRad(300);         ///< rad/s
  double max_accel = 1.5;                  ///< m/s^2 (not in .robi; configurable)
  double max_turn_accel = DegToRad(1200);  ///< rad/s^2 (not in .robi; configurable)
  double mass = 1.0;                       ///< kg
  std::vector<PsdSpec> psds;
  std::optional<CameraSpec> camera;
  WheelSpec wheel;
  std::string drive = "DIFFERENTIAL_DRIVE";
  std::string source;  ///< file it was read from ("" for built-in)
};

}  // namespace mbl
