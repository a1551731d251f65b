#pragma once
// Simulation: the changing state of one run over a static WorldModel (as MuJoCo's mjData over
// mjModel) — the Box2D world, simulated time, the run's seeded random generator and the
// collision counters. It advances only by fixed steps and never reads the clock, so the same
// model, commands and seed give bit-identical runs.
//
// Physics (Box2D 2.4.1, zero gravity, seen from above):
// - walls are static rectangles (sim/raycast.h's WallRect, the same the sensors see);
// - the robot is a dynamic disc of its diameter and mass. A differential drive: the commanded
//   (v, omega) is clipped to the speed, turn and wheel-rate limits, a motor set-point follows it
//   within the acceleration limits, and each step the wheels push the body towards the set-point
//   (forward) and towards no sideways slip, with at most the traction force grip * m * g. In free
//   space the body follows the set-point exactly; against a wall or a heavy box the contact wins.
// - cans and boxes are dynamic bodies held by ground friction (a b2FrictionJoint to the floor, its
//   force and torque limits coupled each step on an ellipse of mu * m * g and mu * m * g * 2r/3,
//   so that an off-centre push turns a box as real pushing does) so a pushed object slides and stops.
// - wheel encoders count the wheels' actual rolling: each step the body's motion is split into
//   left and right wheel travel (no-slip wheels), optionally with seeded noise, then quantised into
//   ticks. What the robot believes (odometry) is built from these ticks by SimRobot.
// - a collision is counted when the robot starts touching the walls after touching no wall, or
//   starts touching an object it was not touching (Box2D begin-contact events).
// Box2D runs in decimetres internally (its fixed 5 mm slop is 0.5 mm here, so small cans behave).
// Speed: while the robot is clear of everything and every object rests, the steps that cannot
// bring it into contact (bounded by its clearance and top speed) skip Box2D and integrate the
// free disc directly — the same motion Box2D computes without contacts, without its per-step
// overhead. Which steps do so depends only on the state, so runs stay deterministic.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>

#include <span>
#include <vector>
#include "core/rng.h"
#include "sim/noise.h"

#include "sim/raycast.h"
#include "sim/world.h"

namespace mbl {

struct PhysicsOptions {
  double step = 0.005;          ///< s, the fixed physics step
  WheelNoise wheels;            ///< encoder noise, calibration errors, slip, motor lag and deadband
  double wheel_grip = 1.0;      ///< traction coefficient: drive force at most grip * mass * g
  double body_friction = 0.3;   ///< Coulomb friction between touching bodies (robot, objects, walls)
  int velocity_iterations = 8;  ///< Box2D solver iterations
  int position_iterations = 3;  ///< Box2D solver iterations
};

struct CollisionCounts {
  int64_t walls = 0;    ///< times the robot started touching the walls
  int64_t objects = 0;  ///< times the robot started touching an object
  int64_t Total() const { return walls + objects; }
};

class Simulation {
 public:
  /// The world at t = 0 with the robot at `start` (default: model.start). Copies the model.
  /// `rng` is the run's one random generator (noise draws from it); it must outlive the
  /// simulation. The seed form owns a generator of its own (tests, open-loop driving).
  Simulation(const WorldModel& model, Rng& rng, const PhysicsOptions& options = {},
             std::optional<Pose2> start = std::nullopt);
  Simulation(const WorldModel& model, uint64_t seed, const PhysicsOptions& options = {},
             std::optional<Pose2> start = std::nullopt);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// The commanded forward speed (m/s) and turn rate (rad/s, anticlockwise); limits apply per step.
  void SetDrive(double v, double omega);
  /// Advances time by one fixed step.
  void Step();

  int64_t Steps() const { return steps_; }                                     ///< steps taken since t = 0
  double StepSize() const { return options_.step; }                            ///< s
  double Time() const { return static_cast<double>(steps_) * options_.step; }  ///< s

  Pose2 RobotPose() const;                            ///< ground truth (m, rad; theta unwrapped) — evaluation only
  double RobotSpeed() const;                          ///< m/s, actual forward speed
  double RobotTurnRate() const;                       ///< rad/s, actual turn rate
  double SetPointSpeed() const { return set_v_; }     ///< m/s, the motor set-point
  double SetPointTurnRate() const { return set_w_; }  ///< rad/s
  int64_t TicksLeft() const;                          ///< encoder ticks since t = 0
  int64_t TicksRight() const;                         ///< encoder ticks since t = 0
  const CollisionCounts& Collisions() const { return collisions_; }
  int64_t Box2dSteps() const { return box2d_steps_; }  ///< steps that ran Box2D (the rest flew free)

  /// The movable objects at their current poses (same order as the model's objects).
  std::span<const WorldObject> Objects() const { return objects_; }
  /// The walls' ray caster (objects are passed to it separately).
  const RayCaster& Caster() const { return caster_; }
  const WorldModel& Model() const { return model_; }
  /// The run's one random generator (sensor noise draws from it too).
  mbl::Rng& Random() { return *rng_; }

 private:
  Simulation(const WorldModel& model, std::unique_ptr<mbl::Rng> own, const PhysicsOptions& options,
             std::optional<Pose2> start, mbl::Rng* rng = nullptr);
  struct Box2d;
  int64_t FreeFlightSteps() const;  // steps the robot surely cannot touch anything in
  bool Touching() const;            // the robot touches a wall or an object now
  void SetGroundFriction();         // each object's floor friction for the coming step

  WorldModel model_;
  PhysicsOptions options_;
  RayCaster caster_;
  std::vector<WorldObject> objects_;
  std::unique_ptr<mbl::Rng> own_rng_;  // only when constructed from a seed
  mbl::Rng* rng_;
  std::unique_ptr<Box2d> b2_;
  int64_t steps_ = 0;
  double cmd_v_ = 0, cmd_w_ = 0;             // commanded
  double set_v_ = 0, set_w_ = 0;             // motor set-point
  double lag_v_ = 0, lag_w_ = 0;             // the commands after the motors' lag
  double rate_left_ = 0, rate_right_ = 0;    // m/s, each wheel's travel rate in the last step
  double wheel_left_ = 0, wheel_right_ = 0;  // rad, wheel rotation since t = 0
  CollisionCounts collisions_;
  // Free flight: the robot's state lives here while Box2D is not told (see above).
  int64_t free_steps_ = 0;
  int64_t box2d_steps_ = 0;
  bool free_ = false;
  Pose2 free_pose_;
  Vec2 free_velocity_;    // m/s
  double free_turn_ = 0;  // rad/s
};

}  // namespace mbl
