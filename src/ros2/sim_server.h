#pragma once
// SimServer: MBL's simulator as a ROS 2 robot (`mbl serve --ros2`). Every control tick it
// publishes what a real robot would (odom, the PSDs' ranges, camera images when one arrives,
// joint_states) under the profile's topic names, the simulated time on `clock` (ROS 2 nodes with
// use_sim_time follow it) and the true pose on `ground_truth/odom`; it drives with the newest
// cmd_vel and pan command. Paced at `speed` times real time.
#include <cstdint>
#include <iosfwd>
#include <limits>

#include "ros2/dds.h"
#include "ros2/profile.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

namespace mbl::ros2 {

struct ServeOptions {
  double speed = 1;                                           ///< simulated seconds per wall second
  double duration = std::numeric_limits<double>::infinity();  ///< s, simulated; then it ends
};

struct ServeStats {
  uint64_t ticks = 0;
  double sim_time = 0;            ///< s
  double wall_time = 0;           ///< s
  double cpu_time = 0;            ///< s of this process's CPU (all threads)
  double publish_cpu = 0;         ///< s of CPU spent composing and writing messages (this thread)
  uint64_t commands = 0;          ///< cmd_vel messages taken
  uint64_t rejected = 0;          ///< commands dropped (not a number)
  uint64_t late_ticks = 0;        ///< ticks that began behind the wall clock by more than one period
  uint64_t command_timeouts = 0;  ///< times the robot was stopped for want of cmd_vel
};

class SimServer {
 public:
  /// The robot's geometry is the world's; `profile` names the topics. Throws std::runtime_error
  /// when DDS cannot start.
  SimServer(const WorldModel& world, const SimRobotOptions& robot, const Ros2Profile& profile, const DdsOptions& dds,
            std::ostream& log);
  ~SimServer();

  /// Serves until RequestStop() (Ctrl-C) or the duration.
  ServeStats Run(const ServeOptions& options);

 private:
  struct Streams;
  void Publish(const SensorData& data);
  void TakeCommands(double now);

  const WorldModel& world_;
  Ros2Profile profile_;
  std::ostream& log_;
  SimRobot robot_;
  std::unique_ptr<Streams> s_;
  Command command_;
  double last_command_time_ = -1;  // s, simulated, when the newest cmd_vel was taken
  bool stopped_for_timeout_ = true;
  bool conflict_ = false;
  std::vector<double> psd_sent_;  // time of each PSD's last published reading
  ServeStats stats_;
};

}  // namespace mbl::ros2
