#pragma once
// GoalModule: one behaviour table pursuing one goal. Every tick it senses, decides and commands,
// and reports running / succeeded / failed (with a reason) to whoever runs it: the Runner, or a
// planner that sequences modules (and is a goal-module itself).
#include <cstdint>
#include <optional>
#include <string>

#include "record/frame.h"
#include "robot/sensor_data.h"
#include "run/world_memory.h"

namespace mbl {

class RuleTable;

enum class ModuleStatus : uint8_t { kRunning, kSucceeded, kFailed };
enum class FailReason : uint8_t {
  kNone,
  kStuck,     ///< no progress for a configurable time while commanding motion
  kTimedOut,  ///< the module's time limit passed
  kAborted,   ///< stopped from outside
  kOther,     ///< the module's own reason: GoalModule::ReasonText says which (e.g. "box_lost")
};
const char* StatusName(ModuleStatus status);
const char* ReasonName(FailReason reason);

class GoalModule {
 public:
  virtual ~GoalModule() = default;
  virtual const std::string& Name() const = 0;
  /// One control tick: the command to send for this sensor packet.
  virtual Command Tick(const SensorData& data) = 0;
  virtual ModuleStatus Status() const = 0;
  virtual FailReason Reason() const = 0;
  /// The reason as the planner, recordings and `--json` name it: ReasonName(Reason()) unless the
  /// module has reasons of its own (kOther: e.g. "post_lost"; lower case, words joined by '_').
  virtual std::string ReasonText() const { return ReasonName(Reason()); }
  virtual void Abort() = 0;
  /// Ticks so far on which a rule other than "-" (continue) was chosen.
  virtual int64_t Decisions() const { return 0; }
  /// The pose the module believes the robot is at after the last tick (its odometry corrected
  /// against its map), when it keeps one.
  virtual std::optional<Pose2> Belief() const { return std::nullopt; }
  /// Writes what the last tick perceived and decided into its frame: spatial map, monitor
  /// values, decision, interim goal, edge image. Called only when someone observes the run, so
  /// an unobserved run pays nothing for it. The default writes nothing.
  virtual void Describe(record::Frame& /*frame*/) const {}
  /// Live control (the operator console's rule edits): takes a new table, validated against the
  /// module's vocabulary, from the next tick on. Returns false when the module cannot (default).
  virtual bool SetTable(const RuleTable& /*table*/) { return false; }
  /// Adds what it knows of the world to `memory` for the modules after it (a plan calls it when
  /// the module ends; `--map-out` at the end of a run). Modules read the memory they start with
  /// from ModuleContext::memory.
  virtual void Remember(WorldMemory& /*memory*/) const {}
};

}  // namespace mbl
