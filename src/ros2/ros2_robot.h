#pragma once
// Ros2Robot: the Robot interface over DDS, speaking ROS 2 (docs/ros2.md). The controller runs
// here; the robot, a terminal on the network (dissertation 3.6.1), publishes odometry, ranges,
// camera images and joint states and takes cmd_vel and the pan command. A tick is one odometry
// message: Sense() waits for the next and hands over everything that arrived with it, in the
// robot's own time (its stamps, counted from the first odometry message). Whatever stops the
// run (a silent sensor stream, a second cmd_vel publisher, Ctrl-C, the end) stops the robot.
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/sensor_data.h"
#include "ros2/dds.h"
#include "ros2/profile.h"

namespace mbl::ros2 {

/// Asks every Ros2Robot of the process to stop (from a signal handler: only sets a flag).
void RequestStop();
/// True once a stop was asked for.
bool StopRequested();
/// Installs SIGINT and SIGTERM handlers that call RequestStop().
void StopOnSignals();

/// Wall-clock latency from a camera image's publication to the cmd_vel that followed it.
struct LatencyStats {
  size_t frames = 0;
  double median_ms = 0;
  double p95_ms = 0;
};

class Ros2Robot : public Robot {
 public:
  /// Joins the DDS domain and creates every reader and writer of the profile; throws
  /// std::runtime_error when DDS cannot. Progress and warnings go to `log`.
  Ros2Robot(const Ros2Profile& profile, const DdsOptions& dds, std::ostream& log);
  ~Ros2Robot() override;  // stops the robot

  /// Waits until every stream has delivered a valid message, saying which it waits for.
  /// InputError ("ros2") naming the silent topics after the profile's start timeout.
  void WaitForTopics();

  SensorData Sense() override;
  void Act(const Command& command) override;
  void Recycle(SensorData&& data) override;
  std::optional<GroundTruth> Truth() const override;
  std::optional<RobotFault> Fault() const override { return fault_; }

  /// Sends a zero twist and waits (briefly) until the robot has it.
  void Stop();
  const RobotSpec& Spec() const { return profile_.robot; }
  LatencyStats Latency() const;
  /// Messages dropped as invalid so far (wrong encoding or size, NaN, stamps going back).
  int64_t Rejected() const { return rejected_; }

 private:
  struct Streams;
  void Drain();
  void Reject(const std::string& topic, const std::string& why);
  void SetFault(const std::string& reason, const std::string& message);
  void CheckStreams();
  /// The topic PSD `i`'s reading comes from: its Range topic, or the scan.
  const std::string& PsdTopic(size_t i) const;

  Ros2Profile profile_;
  std::ostream& log_;
  std::unique_ptr<Streams> s_;
  std::optional<RobotFault> fault_;
  SensorData data_;  // what is known now, in robot time
  bool have_odom_ = false, new_odom_ = false;
  std::optional<double> t0_;         // the first stamp seen (s)
  std::optional<Vec2> odom_origin_;  // the first odometry position
  double odom_stamp_ = 0;            // s, of the latest odometry, robot time
  std::vector<double> psd_stamp_;
  double camera_stamp_ = -1, joint_stamp_ = -1;
  std::optional<CameraFrame> frame_;  // the newest image not yet handed over
  uint64_t frame_index_ = 0;
  std::optional<Pose2> truth_;
  std::optional<double> pan_sent_;
  double pan_sent_time_ = -1;
  int64_t pending_source_ns_ = 0;  // publication time of the newest image handed over, not yet answered
  std::vector<double> latency_ms_;
  int64_t rejected_ = 0;
  std::vector<std::string> warned_;  // each kind of rejection is reported once
  std::vector<Image> spare_images_;
};

}  // namespace mbl::ros2
