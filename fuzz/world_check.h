#pragma once
// What every successfully loaded world must allow (a violation aborts the fuzzer): the loader's
// output is finite, within the scene limits and JSON-writable, and the world simulates with
// perception — the classes of input that parsed and then crashed `mbl run` (huge angles in
// Box2D, tens of thousands of walls, stacked objects, PSD directions that overflowed the map's
// bins, names that broke the JSON writers).
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>

#include "core/error.h"
#include "core/file.h"
#include "perception/perception.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

namespace mbl::fuzz {

inline void Require(bool ok) {
  if (!ok) std::abort();
}

inline bool Finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
inline bool InRange(Vec2 p) { return std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate; }
inline bool Direction(double a) { return std::isfinite(a) && std::fabs(a) <= kPi + 1e-12; }

// ReadInputFile refuses invalid UTF-8 before any parser sees it: so does the fuzzer.
inline bool AsRead(std::string_view text) { return !FindInvalidUtf8(text); }

// Every string of the world goes into `mbl scene --json`, recordings and the console.
inline void RequireJson(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
  } catch (const nlohmann::json::exception&) {
    std::abort();
  }
}

inline void CheckRobot(const RobotSpec& r) {
  Require(r.diameter > 0 && r.max_speed > 0 && r.max_turn > 0 && r.mass > 0);
  Require(r.wheel.diameter > 0 && r.wheel.base > 0 && r.wheel.ticks_per_rev > 0);
  if (r.camera) Require(r.camera->width > 0 && r.camera->height > 0 && r.camera->pan_min <= r.camera->pan_max);
  for (const PsdSpec& psd : r.psds) Require(Direction(psd.angle));
  RequireJson(r.name);
}

inline void CheckWorld(const WorldModel& w) {
  for (const Wall& wall : w.walls) {
    Require(Finite(wall.a) && Finite(wall.b) && wall.thickness >= 0 && wall.height >= 0);
  }
  for (const WorldObject& o : w.objects) {
    Require(Finite(o.pose.Position()) && std::isfinite(o.pose.theta));
    RequireJson(o.model);
  }
  for (const Vec2& g : w.goals) Require(Finite(g));
  Require(Finite(w.start.Position()) && std::isfinite(w.start.theta));
  Require(std::isfinite(w.width) && std::isfinite(w.height));
  for (const LoadWarning& warning : w.warnings) {
    Require(!warning.message.empty());
    RequireJson(warning.message);
  }
  RequireJson(w.name);
}

// What LoadScene does after parsing, then a few ticks of driving with perception: the robot
// file's own, or the S4Y as `mbl run` gives scenes without one.
inline void CheckSimulates(WorldModel w) {
  try {
    FinishScene(w, "fuzz");
  } catch (const InputError&) {
    return;  // past the scene limits: refused with the file named
  }
  CheckWorld(w);
  Require(w.walls.size() <= kMaxWalls && w.objects.size() <= kMaxObjects);
  for (const Wall& wall : w.walls) Require(InRange(wall.a) && InRange(wall.b));
  for (const WorldObject& o : w.objects) Require(InRange(o.pose.Position()) && Direction(o.pose.theta));
  Require(InRange(w.start.Position()) && Direction(w.start.theta));
  if (w.robot.source.empty()) w.robot = *BuiltinRobot("S4Y");
  SimRobotOptions options;
  options.render_camera = false;  // rendering is tested elsewhere; the fuzzer wants speed
  SimRobot robot(w, options);
  Perception perception(w.robot);
  for (int tick = 0; tick < 3; ++tick) {
    perception.Update(robot.Sense());
    robot.Act(Command{w.robot.max_speed, w.robot.max_turn, {}});
  }
  const Pose2 p = robot.TruePose();
  Require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta));
}

}  // namespace mbl::fuzz
