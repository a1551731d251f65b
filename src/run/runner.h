#pragma once
// Runner: the one tick loop. Every command that drives a robot (run, eval, plan, replay, console,
// learn --sim, drive) builds a Runner over the Robot interface and a goal-module (a planner of
// them is one too) and lets it tick:
//
//   sense -> goal-module tick -> act -> observers get the tick's Frame -> pace -> sense ...
//
// The Runner owns nothing but the loop. Observers (recorder, trace, path, console, statistics)
// receive a complete Frame and nothing else, so they work for any robot and any goal-module;
// with no observer no frame is filled. Ground truth, where the robot has it, only scores.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "record/frame.h"
#include "robot/sensor_data.h"
#include "run/goal_module.h"
#include "run/pacer.h"

namespace mbl {

/// Called after every tick with its frame (valid during the call only).
using FrameObserver = std::function<void(const record::Frame&)>;

struct RunSummary {
  ModuleStatus status = ModuleStatus::kRunning;
  FailReason reason = FailReason::kNone;
  std::string reason_text;     ///< GoalModule::ReasonText
  double sim_time = 0;         ///< s, of the last tick
  double wall_time = 0;        ///< s, spent in Run()
  uint64_t ticks = 0;          ///< control ticks run
  double path_length = 0;      ///< m, true path (0 without ground truth)
  int64_t collisions = 0;      ///< from ground truth (0 without)
  double odometry_error = -1;  ///< m from the odometry's position to the true one at the end (-1: no truth)
  double belief_error = -1;    ///< m, the same for the module's believed pose
};

class Runner {
 public:
  /// Senses the first packet. `speed`: simulated seconds per wall second (+infinity: flat out).
  Runner(Robot& robot, GoalModule& module, double speed = std::numeric_limits<double>::infinity());

  void AddObserver(FrameObserver observer) { observers_.push_back(std::move(observer)); }

  /// One tick. Returns false once the goal-module has finished (and from then on).
  bool Step();
  /// Ticks until the goal-module finishes.
  RunSummary Run();
  RunSummary Summary() const;

  /// The packet the next tick acts on.
  const SensorData& Data() const { return data_; }
  bool Finished() const { return finished_; }
  /// The robot's ground truth as of the last sense (nullopt on a robot without it).
  const std::optional<GroundTruth>& Truth() const { return truth_; }
  uint64_t Ticks() const { return ticks_; }
  /// Restarts pacing from now (after a pause the console does not race to catch up).
  void ResetPacing() { pacer_ = Pacer(pacer_.Speed()); }

 private:
  void Capture(const Command& command);

  Robot& robot_;
  GoalModule& module_;
  Pacer pacer_;
  std::vector<FrameObserver> observers_;
  SensorData data_;
  record::Frame frame_;
  uint64_t ticks_ = 0;
  bool finished_ = false;
  double path_length_ = 0;
  double wall_time_ = 0;
  std::optional<GroundTruth> truth_;
  std::optional<RobotFault> fault_;  // the robot's, which ended the run
};

}  // namespace mbl
