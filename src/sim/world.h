#pragma once
// WorldModel: the static description of a scene (walls, objects, goals, the robot and where it
// starts). Loaders (maz, wld, sim, micromouse) fill it; physics and rendering read it.
// Dynamic state (poses, time, RNG) lives elsewhere (see physics).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "robot/geometry.h"
#include "robot/robot_spec.h"
#include "sim/noise.h"

namespace mbl {

using Rgb = std::array<uint8_t, 3>;

/// The largest |x| or |y| of anything in a scene, m. Box2D works in floats: at 10 km a float
/// still resolves a millimetre; far beyond, positions and contacts lose all precision.
inline constexpr double kMaxCoordinate = 1e4;

struct Wall {
  Vec2 a;                   ///< m
  Vec2 b;                   ///< m
  double thickness = 0.01;  ///< m
  double height = 0.1;      ///< m
  Rgb colour{200, 200, 200};
};

enum class ObjectKind {
  kCan,   ///< the red goal can: a light cylinder
  kBox,   ///< a pushable square box
  kPost,  ///< a coloured post: a fixed cylinder (a landmark or a target; MBL's `post` line)
};
/// Cylinders (cans, posts) and squares (boxes) are all the shapes there are.
inline bool IsRound(ObjectKind kind) { return kind != ObjectKind::kBox; }
/// "can" | "box" | "post" (scene JSON, the console).
inline const char* ObjectKindName(ObjectKind kind) {
  return kind == ObjectKind::kCan ? "can" : kind == ObjectKind::kBox ? "box" : "post";
}

struct WorldObject {
  ObjectKind kind = ObjectKind::kBox;
  Pose2 pose;             ///< m, rad
  double radius = 0.033;  ///< m (cans: cylinder radius; boxes: half side)
  double height = 0.12;   ///< m
  double mass = 0.1;      ///< kg
  double friction = 0.5;  ///< ground friction coefficient
  Rgb colour{220, 20, 20};
  std::string model;  ///< the model named in the scene file
};

/// A warning about input that was accepted but not fully understood.
struct LoadWarning {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;
};

/// The box a robot is to push (A2, the `.sim` line `box x y phi [side]`) has this colour; no other
/// object may (a second box would make "the box" ambiguous).
inline constexpr Rgb kPushBoxColour{40, 70, 200};
/// The post that marks a target zone (the `.sim` line `target x y [radius]`).
inline constexpr Rgb kTargetColour{30, 170, 60};

/// Where the box is to be pushed: a disc on the floor, marked by a green post at its centre (a
/// floor patch would put the sharp floor edges the vision reads as walls into the image).
struct TargetZone {
  Vec2 centre;          ///< m
  double radius = 0.3;  ///< m: the box is inside when its centre is this near the centre
};

struct WorldModel {
  std::string name;
  std::vector<Wall> walls;
  std::vector<WorldObject> objects;
  std::vector<Vec2> goals;           ///< m; red cans also appear here
  std::optional<TargetZone> target;  ///< where the push box is to go (A2); nullopt: none
  RobotSpec robot;
  Pose2 start;        ///< m, rad
  double width = 0;   ///< m, declared or derived extent (0 = unknown)
  double height = 0;  ///< m
  Rgb floor_colour{90, 90, 90};
  std::vector<LoadWarning> warnings;
  std::vector<std::string> files;  ///< every file read to build this world
  /// The realistic figures of this robot or scene (a noise file: sim/noise.h); nullopt: the
  /// built-in ones.
  std::optional<NoiseModel> noise;
};

/// The push box: a box of kPushBoxColour.
inline bool IsPushBox(const WorldObject& o) { return o.kind == ObjectKind::kBox && o.colour == kPushBoxColour; }
/// The index in `world.objects` of the push box (a loaded scene has at most one), or -1 when
/// there is none.
int PushBoxIndex(const WorldModel& world);

}  // namespace mbl
