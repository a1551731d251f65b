// ROS 2's conventions in MBL's DDS layer: topic names, time stamps, quaternions, the loopback
// default, and a message through DDS with the type name ROS 2 gives it.
#include "ros2/dds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace mbl::ros2 {
namespace {

TEST(Dds, TopicNamesFollowRos2) {
  EXPECT_EQ(TopicName("", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(TopicName("robot1", "cmd_vel"), "rt/robot1/cmd_vel");
  EXPECT_EQ(TopicName("/robot1/", "camera/image_raw"), "rt/robot1/camera/image_raw");
  EXPECT_EQ(TopicName("robot1", "/clock"), "rt/clock");  // absolute: no namespace
}

TEST(Dds, StampsRoundTripToTheNanosecond) {
  for (double t : {0.0, 0.02, 1.5, 1234567.891234567, 1.9999999999}) {
    const auto stamp = ToStamp(t);
    EXPECT_LT(stamp.nanosec, 1000000000u) << t;
    EXPECT_NEAR(FromStamp(stamp), t, 1e-9) << t;
  }
}

TEST(Dds, YawSurvivesTheQuaternion) {
  for (double yaw : {0.0, 0.5, -2.0, 3.1}) EXPECT_NEAR(YawOf(YawQuaternion(yaw)), yaw, 1e-12);
}

TEST(Dds, LoopbackUnlessAnInterfaceOrCycloneConfigIsGiven) {
  unsetenv("CYCLONEDDS_URI");
  DdsOptions o;
  EXPECT_NE(DdsConfig(o).find("address=\"127.0.0.1\""), std::string::npos);
  EXPECT_NE(DdsConfig(o).find("<MaxSampleSize>16777216B</MaxSampleSize>"), std::string::npos);
  o.interface = "eth0";
  EXPECT_NE(DdsConfig(o).find("name=\"eth0\""), std::string::npos);
  setenv("CYCLONEDDS_URI", "file:///etc/cyclone.xml", 1);
  EXPECT_NE(DdsConfig(o).find("eth0"), std::string::npos);  // an explicit interface wins
  o.interface.clear();
  EXPECT_EQ(DdsConfig(o), "");  // Cyclone's own configuration, unchanged
  unsetenv("CYCLONEDDS_URI");
}

TEST(Dds, RefusesADomainOutOfRangeAndAnInterfaceThatIsNoName) {
  DdsOptions o;
  o.domain = 233;
  EXPECT_THROW(Participant{o}, std::runtime_error);
  o.domain = 0;
  o.interface = "eth0\"/><Evil";
  EXPECT_THROW(Participant{o}, std::runtime_error);
}

TEST(Dds, AMessageCrossesWithRos2sTypeName) {
  DdsOptions o;
  o.domain = 158;
  Participant a(o), b(o);
  Writer<msg::Twist> w(a, TopicName("", "cmd_vel"), geometry_msgs_msg_dds__Twist__desc, Qos::kReliable);
  Reader<msg::Twist> r(b, TopicName("", "cmd_vel"), geometry_msgs_msg_dds__Twist__desc, Qos::kReliable);
  EXPECT_STREQ(geometry_msgs_msg_dds__Twist__desc.m_typename, "geometry_msgs::msg::dds_::Twist_");
  EXPECT_STREQ(sensor_msgs_msg_dds__Image__desc.m_typename, "sensor_msgs::msg::dds_::Image_");
  for (int i = 0; i < 200 && w.Matched() == 0; ++i) dds_sleepfor(DDS_MSECS(10));
  ASSERT_EQ(w.Matched(), 1);
  msg::Twist t{};
  t.linear.x = 0.25;
  t.angular.z = -1;
  w.Write(t);
  double got = 0;
  for (int i = 0; i < 200 && got == 0; ++i) {
    r.Take([&](const msg::Twist& m, const dds_sample_info_t&) { got = m.linear.x + m.angular.z; });
    dds_sleepfor(DDS_MSECS(5));
  }
  EXPECT_DOUBLE_EQ(got, -0.75);
}

}  // namespace
}  // namespace mbl::ros2
