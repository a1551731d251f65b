#pragma once
// What the push application (A2) sees in a camera frame: the blue box and the green post that
// marks the target, found by colour as the navigation finds its red can, and placed on the floor
// through the camera model. Written only against MBL's public SDK (<mbl/...>), as any user's
// extension would be.
#include <mbl/robot.h>

#include <optional>

namespace mbl::push {

/// Where a coloured thing stands, from one camera frame; robot frame (x ahead, y left), m.
struct Sighting {
  Vec2 at;             ///< its centre on the floor
  double bearing = 0;  ///< rad of the pixels' centre column, anticlockwise from ahead
  int pixels = 0;      ///< how many pixels of its colour
  bool close = false;  ///< it reaches the image's bottom row: too near to see where it stands
  double face = 0;     ///< rad: the visible face's direction against the line of sight (0 = square on)
};

/// The box: a square of side `side` (m) in blue. Its centre lies half a side beyond the face the
/// camera sees, whose foot (the lowest blue pixel of each column) stands on the floor. When the
/// box is too near for its foot to show (`close`), it is taken to touch the robot's front.
std::optional<Sighting> SeeBox(const CameraFrame& frame, const RobotSpec& robot, double side);

/// The target's post: a green cylinder of `height` and `diameter` (m). Its distance comes from
/// where its top shows (above the walls, and above the box being pushed towards it, which hides
/// its foot), or, near enough for the top to leave the image, from its width.
std::optional<Sighting> SeeTarget(const CameraFrame& frame, const RobotSpec& robot, double height, double diameter);

}  // namespace mbl::push
