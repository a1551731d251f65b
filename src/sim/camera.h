#pragma once
// CameraRenderer: the simulated camera's RGB image, geometrically exact for flat floors, vertical
// walls, boxes and cans seen by a tilted pinhole camera.
//
// The pinhole model is robot/camera_model.h's CameraModel (the one vision inverts): principal
// point at the image centre, f = (width/2) / tan(hfov/2) px, row 0 at the top, pixel (col, row)
// centred at (col + 0.5, row + 0.5); camera x forward, y left, z up; tilt about the camera's y
// axis (negative looks down), pan about the vertical through the camera.
//
// How: a tilted camera's pixel column does not look along one azimuth, so rays are cast per
// azimuth bin instead — bins one pixel wide in the untilted image plane (s = f tan(azimuth);
// exactly one bin per column at tilt 0). Each bin's ray collects the obstacles it crosses (entry
// and exit faces as vertical planes, height, colour). Every pixel then takes its bin's hits and
// decides exactly, from its own ray, whether it meets the floor before the first obstacle, that
// obstacle's face, its top (when the camera is above it), or passes over to the next one. The
// only approximation is that silhouette edges (a wall corner, a can's side) fall on bin
// boundaries, i.e. within half a pixel, and a can's curved face is its tangent plane across one
// bin. Requires |tilt| + vfov/2 < 90 degrees.
//
// Colours: the floor colour, walls and objects in their colours shaded by the direction their
// face looks (so corners and wall/floor edges show), object and wall tops brightest, a dark sky.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "robot/robot_spec.h"
#include "robot/sensor_data.h"
#include "sim/raycast.h"

namespace mbl {

/// The view of `camera` on a robot at `robot` (world pose) with the servos at `pan`, `tilt`.
CameraView ViewFromRobot(const CameraSpec& camera, Pose2 robot, double pan, double tilt);

inline constexpr Rgb kSkyColour{28, 30, 40};

class CameraRenderer {
 public:
  /// Image size and field of view from the spec (width, height, hfov).
  explicit CameraRenderer(const CameraSpec& spec);

  /// Renders the scene: `caster` holds the walls, `objects` the movable objects at their current
  /// poses. `out` is resized to width x height.
  void Render(const RayCaster& caster, std::span<const WorldObject> objects, const CameraView& view, Rgb floor,
              Image& out);

  /// Uneven light across the walls: ceiling lights on a square grid `spacing` m apart light a
  /// face point at (x, y) by 1 - amplitude (sin²(pi x / spacing) + sin²(pi y / spacing)) / 2, so
  /// faces and floor are brightest under a light and 1 - amplitude as bright midway. 0: even
  /// light.
  void SetLighting(double amplitude, double spacing);

 private:
  struct Run {  // rows [r0, r1) of one column that fall into one azimuth bin
    uint16_t r0, r1, bin;
  };
  struct Face {         // one obstacle crossed by a bin's ray, in the camera's horizontal frame
    double mx, my, d;   // entry plane: {q : (mx, my) . q = d}, d >= 0 m
    double ox, oy, od;  // exit plane, likewise
    double height;      // m
    Rgb face, top;
  };
  static constexpr int kHits = 6;

  void Prepare(double tilt);
  uint32_t LightAt(double x, double y) const;  // the lighting at a world point, 256 = 1

  int width_, height_;
  double f_, cx_, cy_;
  double tilt_ = 0;
  double light_amplitude_ = 0;
  bool prepared_ = false;
  double cos_tilt_ = 1, sin_tilt_ = 0;
  double s_lo_ = 0;  // untilted image coordinate of bin 0's left edge
  int bins_ = 0;
  double max_slope_ = 0;          // steepest pixel ray's rise per metre
  std::vector<double> b_;         // per row: cy - (row + 0.5)
  std::vector<Vec2> bin_rays_;    // per bin: unit ray in the camera's horizontal frame
  std::vector<int> column_runs_;  // per column: first run (CSR, width + 1 entries)
  std::vector<Run> runs_;
  std::vector<Face> faces_;                         // bins_ * kHits
  std::vector<uint8_t> face_count_;                 // per bin
  std::vector<double> floor_along_, floor_across_;  // per row: its floor point per m of camera height
  static constexpr size_t kLightTable = 1024;
  std::vector<uint32_t> light_table_;  // 128 (1 - amplitude sin²(pi i / n)), over one spacing
  double light_per_m_ = 0;
  std::vector<uint8_t> same_as_previous_;  // per bin: crosses the same flat faces as bin - 1
  std::array<RayHit, kMaxRayHits> previous_;
};

}  // namespace mbl
