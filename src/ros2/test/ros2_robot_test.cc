// Ros2Robot against a synthetic robot on the C API (fake_robot.h), in one process: what it
// senses, what it commands, and how it stops on bad or missing input. Each test has its own
// DDS domain, so tests running in parallel do not hear each other.
#include "ros2/ros2_robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "ros2/test/fake_robot.h"

namespace mbl::ros2 {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Ros2Profile TestProfile() {
  Ros2Profile p = LoadRos2Profile(kDefaultProfile);
  p.start_timeout = 2;
  p.odom_timeout = 0.3;
  return p;
}

DdsOptions Domain(uint32_t id) {
  DdsOptions o;
  o.domain = id;
  return o;
}

/// Publishes ticks of 20 ms (an image every fifth) until the robot has them all, from t = 1000 s.
struct Ticker {
  test::FakeRobot& fake;
  double t = 1000;
  int n = 0;
  void Tick() {
    fake.Publish(t, n % 5 == 0);
    t += 0.02;
    ++n;
  }
};

TEST(Ros2Robot, SensesWhatTheRobotPublishesInItsOwnTime) {
  test::FakeRobot fake(150);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(150), log);
  fake.x = 1;
  fake.y = 2;
  fake.yaw = 0.5;
  fake.ranges[1] = std::numeric_limits<float>::infinity();   // nothing within range
  fake.ranges[2] = -std::numeric_limits<float>::infinity();  // too near to measure
  fake.pan = 0.25;
  fake.encoding = "bgr8";
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  ticker.Tick();
  SensorData d = robot.Sense();
  // Time counts from the first stamp seen, in the robot's clock.
  EXPECT_NEAR(d.time, 0.02, 1e-6);
  EXPECT_NEAR(d.odometry.x, 1, 1e-12);
  EXPECT_NEAR(d.odometry.y, 2, 1e-12);
  EXPECT_NEAR(d.odometry.theta, 0.5, 1e-12);
  ASSERT_EQ(d.psd.size(), 3u);
  EXPECT_NEAR(d.psd[0].distance, 0.5, 1e-6);
  EXPECT_EQ(d.psd[1].distance, kInf);
  EXPECT_NEAR(d.psd[2].distance, robot.Spec().psds[2].min_range, 1e-12);
  EXPECT_NEAR(d.camera_pan, 0.25, 1e-12);
  // The first tick's frame was handed over by now; the next comes with tick 5.
  for (int i = 0; i < 5 && !d.camera; ++i) {
    ticker.Tick();
    d = robot.Sense();
  }
  ASSERT_TRUE(d.camera);
  EXPECT_EQ(d.camera->image.width, 160);
  ASSERT_EQ(d.camera->image.rgb.size(), 160u * 120 * 3);
  EXPECT_EQ(d.camera->image.rgb[0], 90);  // bgr8's first channel is blue
  EXPECT_EQ(d.camera->image.rgb[2], 60);
  EXPECT_NEAR(d.camera->pan, 0.25, 1e-12);
  EXPECT_FALSE(robot.Fault());
  EXPECT_EQ(robot.Rejected(), 0);
}

TEST(Ros2Robot, CommandsGoOutClampedToTheRobotsLimits) {
  test::FakeRobot fake(151);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(151), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  ticker.Tick();
  robot.Sense();
  robot.Act({0.1, -0.4, 0.3});
  robot.Act({5, 50, 9});  // beyond every limit
  for (int i = 0; i < 100 && fake.Twists().size() < 2; ++i) dds_sleepfor(DDS_MSECS(10));
  ASSERT_GE(fake.twists.size(), 2u);
  EXPECT_DOUBLE_EQ(fake.twists[0].first, 0.1);
  EXPECT_DOUBLE_EQ(fake.twists[0].second, -0.4);
  EXPECT_DOUBLE_EQ(fake.twists[1].first, robot.Spec().max_speed);
  EXPECT_DOUBLE_EQ(fake.twists[1].second, robot.Spec().max_turn);
  ASSERT_GE(fake.pans.size(), 2u);
  EXPECT_DOUBLE_EQ(fake.pans[0], 0.3);
  EXPECT_DOUBLE_EQ(fake.pans[1], robot.Spec().camera->pan_max);
}

TEST(Ros2Robot, DropsImagesOfAnotherEncodingOrSizeThenStopsForWantOfThem) {
  test::FakeRobot fake(152);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(152), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  fake.encoding = "yuv422";
  for (int i = 0; i < 20; ++i) {
    ticker.Tick();
    robot.Sense();
  }
  fake.encoding = "rgb8";
  fake.width = 320;
  fake.height = 240;
  SensorData d;
  for (int i = 0; i < 80 && !robot.Fault(); ++i) {
    ticker.Tick();
    d = robot.Sense();
    EXPECT_FALSE(d.camera);
    robot.Act({0.2, 0, {}});
  }
  EXPECT_GT(robot.Rejected(), 0);
  EXPECT_NE(log.str().find("encoding 'yuv422' (expected rgb8, bgr8 or mono8)"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("320x240 image (the robot file says 160x120)"), std::string::npos) << log.str();
  // One second of robot time without a valid image: stopped, with the reason the run reports.
  ASSERT_TRUE(robot.Fault());
  EXPECT_EQ(robot.Fault()->reason, "sensor_timeout");
  EXPECT_NE(robot.Fault()->message.find("rt/camera/image_raw silent"), std::string::npos) << robot.Fault()->message;
  EXPECT_GE(ticker.t - 1000, 1.0) << log.str();
  for (int i = 0; i < 100 && (fake.Twists().empty() || fake.twists.back().first != 0); ++i) dds_sleepfor(DDS_MSECS(10));
  ASSERT_FALSE(fake.twists.empty());
  EXPECT_EQ(fake.twists.back(), std::make_pair(0.0, 0.0));  // the last word: stand still
  robot.Act({0.3, 0, {}});                                  // after a fault nothing more goes out
  dds_sleepfor(DDS_MSECS(50));
  EXPECT_EQ(fake.Twists().back(), std::make_pair(0.0, 0.0));
}

TEST(Ros2Robot, ImagesOfEverOtherSizesAreCountedButReportedOnlySoOften) {
  test::FakeRobot fake(161);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(161), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  for (uint32_t i = 0; i < 45; ++i) {  // (0.9 s: within the camera's timeout)
    fake.width = 10 + i;
    fake.height = 10;
    fake.Publish(ticker.t, true);
    ticker.t += 0.02;
    robot.Sense();
  }
  EXPECT_EQ(robot.Rejected(), 45);
  size_t lines = 0;
  for (size_t at = 0; (at = log.str().find('\n', at)) != std::string::npos; ++at) ++lines;
  EXPECT_EQ(lines, 33u) << log.str();  // 32 kinds, then one line saying no more are reported
}

TEST(Ros2Robot, NanRangesAreDroppedAndAFrozenRangeStreamStopsTheRobot) {
  test::FakeRobot fake(153);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(153), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  fake.ranges[0] = std::nanf("");
  ticker.Tick();
  const SensorData d = robot.Sense();
  EXPECT_NEAR(d.psd[0].distance, 0.5, 1e-6);  // the last good reading stands
  EXPECT_NE(log.str().find("rt/psd/front: a range that is not a number (NaN)"), std::string::npos) << log.str();
  fake.ranges[0] = 0.7f;
  fake.send_psd_left = false;
  int ticks = 0;
  while (!robot.Fault() && ticks < 100) {
    ticker.Tick();
    robot.Sense();
    ++ticks;
  }
  ASSERT_TRUE(robot.Fault());
  EXPECT_EQ(robot.Fault()->reason, "sensor_timeout");
  EXPECT_NE(robot.Fault()->message.find("rt/psd/left silent"), std::string::npos) << robot.Fault()->message;
  EXPECT_NEAR(ticks * 0.02, TestProfile().psd_timeout, 0.05);
}

TEST(Ros2Robot, ReadsAHumbleRobotsRangesWhenTheProfileSaysSo) {
  test::FakeRobot fake(159, true);
  std::ostringstream log;
  Ros2Profile profile = TestProfile();
  profile.range_without_variance = true;  // distro: humble
  Ros2Robot robot(profile, Domain(159), log);
  fake.ranges[0] = 0.42f;
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  ticker.Tick();
  EXPECT_NEAR(robot.Sense().psd[0].distance, 0.42, 1e-6);
}

TEST(Ros2Robot, AHumbleRobotUnderAJazzyProfileIsToldApart) {
  test::FakeRobot fake(160, true);
  std::ostringstream log;
  Ros2Profile profile = TestProfile();
  profile.start_timeout = 0.6;
  Ros2Robot robot(profile, Domain(160), log);
  for (int i = 0; i < 5; ++i) fake.Publish(1000 + 0.02 * i, true);
  try {
    robot.WaitForTopics();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no valid message on rt/psd/front, rt/psd/left, rt/psd/right"), std::string::npos) << what;
    EXPECT_NE(what.find("have a publisher whose messages do not read as this profile's sensor_msgs/Range"),
              std::string::npos)
        << what;
  }
}

TEST(Ros2Robot, StopsWhenTheOdometryStops) {
  test::FakeRobot fake(154);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(154), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  fake.send_odom = false;
  ticker.Tick();
  robot.Sense();  // waits 0.3 s of wall time for a tick that does not come
  ASSERT_TRUE(robot.Fault());
  EXPECT_EQ(robot.Fault()->reason, "sensor_timeout");
  EXPECT_NE(robot.Fault()->message.find("rt/odom silent for 0.3 s"), std::string::npos) << robot.Fault()->message;
}

TEST(Ros2Robot, ASecondCmdVelPublisherStopsTheRobot) {
  test::FakeRobot fake(155);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(155), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  ticker.Tick();
  robot.Sense();
  robot.Act({0.2, 0, {}});
  // Someone else's teleop node: a writer on cmd_vel in another participant.
  const dds_entity_t topic =
      dds_create_topic(fake.Participant(), &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  const dds_entity_t other = dds_create_writer(fake.Participant(), topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(other, 0);
  for (int i = 0; i < 50 && !robot.Fault(); ++i) {
    ticker.Tick();
    robot.Sense();
    robot.Act({0.2, 0, {}});
  }
  ASSERT_TRUE(robot.Fault());
  EXPECT_EQ(robot.Fault()->reason, "cmd_vel_conflict");
  EXPECT_NE(log.str().find("another node publishes rt/cmd_vel too"), std::string::npos) << log.str();
  for (int i = 0; i < 100 && fake.Twists().back().first != 0; ++i) dds_sleepfor(DDS_MSECS(10));
  EXPECT_EQ(fake.twists.back(), std::make_pair(0.0, 0.0));
}

TEST(Ros2Robot, SaysWhichTopicsAreSilentAtStart) {
  test::FakeRobot fake(156);
  fake.send_image = false;
  std::ostringstream log;
  Ros2Profile profile = TestProfile();
  profile.start_timeout = 0.6;
  Ros2Robot robot(profile, Domain(156), log);
  fake.send_psd_left = false;
  fake.Publish(1000, true);
  try {
    robot.WaitForTopics();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no valid message on rt/psd/left, rt/camera/image_raw within 0.6 s (DDS domain 156)"),
              std::string::npos)
        << what;
  }
}

TEST(Ros2Robot, AStopRequestEndsTheRunAndStopsTheRobot) {
  test::FakeRobot fake(157);
  std::ostringstream log;
  Ros2Robot robot(TestProfile(), Domain(157), log);
  Ticker ticker{fake};
  ticker.Tick();
  robot.WaitForTopics();
  ticker.Tick();
  robot.Sense();
  robot.Act({0.2, 0, {}});
  StopOnSignals();  // (clears an earlier request)
  std::raise(SIGINT);
  robot.Sense();
  ASSERT_TRUE(robot.Fault());
  EXPECT_EQ(robot.Fault()->reason, "aborted");
  StopOnSignals();  // clears the request for the tests after this one
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  for (int i = 0; i < 100 && fake.Twists().back().first != 0; ++i) dds_sleepfor(DDS_MSECS(10));
  EXPECT_EQ(fake.twists.back(), std::make_pair(0.0, 0.0));
}

}  // namespace
}  // namespace mbl::ros2
