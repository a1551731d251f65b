#pragma once
// A tiny ray-cast renderer for perception tests and benchmarks: vertical wall segments and
// cylinders on a flat floor, in the robot frame, drawn through the shared CameraModel (4x4
// supersampled, so edges are anti-aliased like a real camera's). Not the simulator's renderer.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "robot/camera_model.h"
#include "robot/sensor_data.h"

namespace mbl::test {

using Colour = std::array<double, 3>;

struct SynthWall {
  Vec2 a, b;            ///< m, robot frame
  double height = 0.3;  ///< m
  Colour colour{200, 200, 200};
};

struct SynthCan {
  Vec2 centre;            ///< m, robot frame
  double radius = 0.033;  ///< m
  double height = 0.12;   ///< m
  Colour colour{220, 20, 20};
};

struct SynthScene {
  std::vector<SynthWall> walls;
  std::vector<SynthCan> cans;
  Colour floor{90, 90, 90};
  Colour sky{40, 40, 60};
};

inline Colour Shade(const SynthScene& scene, Vec3 o, Vec3 d) {
  double best = INFINITY;
  Colour colour = d.z < 0 ? scene.floor : scene.sky;
  if (d.z < 0) best = -o.z / d.z;
  for (const SynthWall& w : scene.walls) {
    // Solve o + t d = a + s (b - a) in the plane.
    const Vec2 e = w.b - w.a, od{o.x - w.a.x, o.y - w.a.y};
    const double den = d.x * (-e.y) - d.y * (-e.x);
    if (std::abs(den) < 1e-12) continue;
    const double t = (od.x * (-e.y) - od.y * (-e.x)) / -den;
    const double s = (d.x * od.y - d.y * od.x) / -den;
    if (t <= 0 || t >= best || s < 0 || s > 1) continue;
    const double z = o.z + t * d.z;
    if (z < 0 || z > w.height) continue;
    best = t;
    colour = w.colour;
  }
  for (const SynthCan& c : scene.cans) {
    const double px = o.x - c.centre.x, py = o.y - c.centre.y;
    const double qa = d.x * d.x + d.y * d.y, qb = 2 * (px * d.x + py * d.y),
                 qc = px * px + py * py - c.radius * c.radius;
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0 || qa < 1e-12) continue;
    const double t = (-qb - std::sqrt(disc)) / (2 * qa);
    if (t <= 0 || t >= best) continue;
    const double z = o.z + t * d.z;
    if (z < 0 || z > c.height) continue;
    best = t;
    colour = c.colour;
  }
  return colour;
}

inline CameraFrame Render(const SynthScene& scene, const CameraSpec& spec, double pan, double tilt) {
  const CameraModel cam(spec, pan, tilt);
  CameraFrame frame;
  frame.pan = pan;
  frame.tilt = tilt;
  frame.image.width = spec.width;
  frame.image.height = spec.height;
  frame.image.rgb.resize(static_cast<size_t>(spec.width * spec.height * 3));
  const Vec3 o = cam.Origin();
  for (int row = 0; row < spec.height; ++row) {
    for (int col = 0; col < spec.width; ++col) {
      Colour sum{0, 0, 0};
      for (double du : {0.125, 0.375, 0.625, 0.875}) {
        for (double dv : {0.125, 0.375, 0.625, 0.875}) {
          const Colour c = Shade(scene, o, cam.Ray(col + du, row + dv));
          for (size_t k = 0; k < 3; ++k) sum[k] += c[k] / 16;
        }
      }
      for (size_t k = 0; k < 3; ++k) {
        frame.image.rgb[static_cast<size_t>((row * spec.width + col) * 3) + k] =
            static_cast<uint8_t>(std::lround(std::clamp(sum[k], 0.0, 255.0)));
      }
    }
  }
  return frame;
}

/// A PSD reading of the scene's walls (robot frame), +infinity beyond max_range.
inline double CastPsd(const SynthScene& scene, const PsdSpec& psd) {
  const Vec3 o = psd.position;
  const Vec3 d{std::cos(psd.angle), std::sin(psd.angle), 0};
  double best = INFINITY;
  for (const SynthWall& w : scene.walls) {
    const Vec2 e = w.b - w.a, od{o.x - w.a.x, o.y - w.a.y};
    const double den = d.x * (-e.y) - d.y * (-e.x);
    if (std::abs(den) < 1e-12) continue;
    const double t = (od.x * (-e.y) - od.y * (-e.x)) / -den;
    const double s = (d.x * od.y - d.y * od.x) / -den;
    if (t > 0 && s >= 0 && s <= 1) best = std::min(best, t);
  }
  return best <= psd.max_range ? best : INFINITY;
}

/// The S4Y-like robot used in tests: camera 45 mm ahead, 72 mm up, 160x120, 60 degree fov,
/// tilt -5 degrees; PSDs front, left and right.
inline RobotSpec TestRobot() {
  RobotSpec spec;
  spec.diameter = 0.186;
  CameraSpec cam;
  spec.camera = cam;
  spec.psds = {{"PSD_FRONT", 1, {0.06, 0.02, 0.03}, 0, 0.05, 2.0},
               {"PSD_LEFT", 2, {0.056, 0.045, 0.03}, DegToRad(90), 0.05, 2.0},
               {"PSD_RIGHT", 3, {0.056, -0.045, 0.03}, DegToRad(-90), 0.05, 2.0}};
  return spec;
}

/// The scene as seen from a robot at `pose` (scene given in the world frame).
inline SynthScene InRobotFrame(const SynthScene& world, const Pose2& pose) {
  SynthScene out = world;
  for (SynthWall& w : out.walls) w.a = pose.ToLocal(w.a), w.b = pose.ToLocal(w.b);
  for (SynthCan& c : out.cans) c.centre = pose.ToLocal(c.centre);
  return out;
}

/// SensorData for the robot at `odometry` seeing `scene` (given in the robot frame).
inline SensorData Sense(const SynthScene& scene, const RobotSpec& spec, const Pose2& odometry, double pan = 0) {
  SensorData data;
  data.odometry = odometry;
  data.camera_pan = pan;
  if (spec.camera) data.camera = Render(scene, *spec.camera, pan, spec.camera->tilt);
  for (const PsdSpec& p : spec.psds) data.psd.push_back({0, CastPsd(scene, p)});
  return data;
}

}  // namespace mbl::test
