// Robot profiles: the shipped ones load and agree with their robot files; bad ones say where.
#include "ros2/profile.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "robot/robot_file.h"

namespace mbl::ros2 {
namespace {

std::string Error(const std::string& text) {
  try {
    ParseRos2Profile(text, "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Ros2Profile, TheShippedS4YProfileIsTheRobotFilesRobot) {
  const Ros2Profile p = LoadRos2Profile(kDefaultProfile);
  const RobotSpec robi = LoadRobi(MBL_SOURCE_DIR "/robots/s4y.robi");
  ASSERT_EQ(p.robot.psds.size(), robi.psds.size());
  EXPECT_EQ(p.psd_topics, (std::vector<std::string>{"psd/front", "psd/left", "psd/right"}));
  ASSERT_TRUE(p.robot.camera);
  EXPECT_TRUE(p.robot.camera->pan_servo);
  EXPECT_EQ(p.robot.camera->width, robi.camera->width);
  EXPECT_EQ(p.robot.max_speed, robi.max_speed);
  EXPECT_EQ(p.camera, "camera/image_raw");
  EXPECT_EQ(p.joint_states, "joint_states");
  EXPECT_EQ(p.ground_truth, "ground_truth/odom");
  EXPECT_DOUBLE_EQ(p.camera_timeout, 1.0);
  // The file on disk says the same as the built-in copy.
  const Ros2Profile disk = LoadRos2Profile(MBL_SOURCE_DIR "/robots/s4y-ros2.yaml");
  EXPECT_EQ(disk.psd_topics, p.psd_topics);
  EXPECT_EQ(disk.robot.psds.size(), p.robot.psds.size());
}

TEST(Ros2Profile, TheTurtleBotTakesItsRangesFromTheScanAndHasNoPanJoint) {
  const Ros2Profile p = LoadRos2Profile(MBL_SOURCE_DIR "/robots/turtlebot3-ros2.yaml");
  EXPECT_EQ(p.scan, "scan");
  EXPECT_TRUE(p.psd_topics.empty());
  EXPECT_EQ(p.robot.psds.size(), 3u);
  ASSERT_TRUE(p.robot.camera);
  EXPECT_FALSE(p.robot.camera->pan_servo);
  EXPECT_EQ(p.joint_states, "");  // nothing to wait for
  EXPECT_EQ(p.ground_truth, "");
  EXPECT_NEAR(p.robot.max_speed, 0.26, 1e-9);
}

TEST(Ros2Profile, BadProfilesSayWhereAndWhat) {
  const std::string robot = "robot: builtin:robots/s4y.robi\n";
  const std::string psds = "psds: {PSD_FRONT: f, PSD_LEFT: l, PSD_RIGHT: r}\n";
  EXPECT_EQ(Error(robot + psds + "topic: {}\n"),
            "p.yaml:3:1: unknown key 'topic' in 'profile' (expected calibration, distro, name, namespace, pan_joint, "
            "psds, robot, scan, timeouts, topics)");
  EXPECT_EQ(Error(robot + "psds: {PSD_FRONT: f, PSD_LEFT: l}\n"),
            "p.yaml:2:7: no topic for the robot's PSD_RIGHT (under 'psds:', or give 'scan:')");
  EXPECT_EQ(Error(robot + psds + "topics: {odom: 'odom topic'}\n"),
            "p.yaml:3:16: topic 'odom topic' for 'odom': only letters, digits, '_' and '/' are allowed");
  EXPECT_EQ(Error(robot + "psds: {PSD_FRONT: f, PSD_LEFT: l, PSD_RIGHT: r, PSD_BACK: b}\n"),
            "p.yaml:2:59: the robot has no PSD 'PSD_BACK' (its file: builtin:robots/s4y.robi)");
  EXPECT_EQ(Error(robot + psds + "timeouts: {camera: -1}\n"),
            "p.yaml:3:20: expected a number from 0.01 to 60 for 'camera'");
  EXPECT_EQ(Error(psds), "p.yaml:1:1: the profile needs 'robot:' (the robot's .robi file, relative to the profile)");
  EXPECT_EQ(Error("[1, 2]"),
            "p.yaml:1:1: expected a robot profile: a map with robot, namespace, topics, psds, timeouts");
  EXPECT_NE(Error("robot: nowhere.robi\n").find("p.yaml:1:8: robot file: "), std::string::npos);
  EXPECT_EQ(Error(robot + psds + "topics: {odom: }\n"), "p.yaml:3:16: 'odom' needs a topic");
}

TEST(Ros2Profile, TheDistributionSaysWhichRangeTheRobotSpeaks) {
  const std::string base = "robot: builtin:robots/s4y.robi\npsds: {PSD_FRONT: f, PSD_LEFT: l, PSD_RIGHT: r}\n";
  EXPECT_FALSE(ParseRos2Profile(base, "p.yaml").range_without_variance);
  EXPECT_TRUE(ParseRos2Profile(base + "distro: humble\n", "p.yaml").range_without_variance);
  EXPECT_FALSE(ParseRos2Profile(base + "distro: jazzy\n", "p.yaml").range_without_variance);
  EXPECT_EQ(Error(base + "distro: hardhat\n"),
            "p.yaml:3:9: unknown ROS 2 distribution 'hardhat' (expected humble, iron, jazzy, kilted or rolling)");
}

TEST(Ros2Profile, ACalibrationSetsTheRobotsLimits) {
  const Ros2Profile p = ParseRos2Profile(
      "robot: builtin:robots/s4y.robi\npsds: {PSD_FRONT: f, PSD_LEFT: l, PSD_RIGHT: r}\n"
      "calibration: {max_accel: 0.8, max_turn_accel_deg: 500, motor_lag: 0.08, deadband: 0.03, odometry_scale: 0.98}\n",
      "p.yaml");
  ASSERT_TRUE(p.calibration);
  EXPECT_DOUBLE_EQ(p.robot.max_accel, 0.8);
  EXPECT_DOUBLE_EQ(p.robot.max_turn_accel, DegToRad(500));
  EXPECT_DOUBLE_EQ(p.calibration->motor_lag, 0.08);
  EXPECT_DOUBLE_EQ(p.calibration->odometry_scale, 0.98);
  EXPECT_EQ(Error("robot: builtin:robots/s4y.robi\npsds: {PSD_FRONT: f, PSD_LEFT: l, PSD_RIGHT: r}\n"
                  "calibration: {odometry_scale: 3}\n"),
            "p.yaml:3:31: expected a number from 0.5 to 2 for 'odometry_scale'");
}

}  // namespace
}  // namespace mbl::ros2
