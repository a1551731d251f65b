// Images as ROS 2 sensor_msgs/msg/Image in CDR: the bytes ROS 2 writes, read back exactly, and
// a message that is not one (truncated, lengths past its end) is refused, never read past.
#include "record/ros2_image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/core.hpp>

#include "record/mcap.h"
#include "record/recorder.h"

namespace mbl::record {
namespace {

TEST(Ros2Image, TheCdrLayoutIsRos2s) {
  std::string cdr;
  Ros2ImageToCdr(12.25, "cam", 2, 1, "mono8", std::string("\x07\x09", 2), cdr);
  // Encapsulation CDR_LE; stamp 12 s 250000000 ns; frame_id "cam\0" (length 4); height 1,
  // width 2; "mono8\0" (length 6); is_bigendian 0 (a byte needs no alignment), one byte of
  // padding to align step 2; the data's length 2 and its bytes.
  const std::string expected(
      "\x00\x01\x00\x00"
      "\x0c\x00\x00\x00"
      "\x80\xb2\xe6\x0e"
      "\x04\x00\x00\x00"
      "cam\x00"
      "\x01\x00\x00\x00"
      "\x02\x00\x00\x00"
      "\x06\x00\x00\x00"
      "mono8\x00"
      "\x00"
      "\x00"
      "\x02\x00\x00\x00"
      "\x02\x00\x00\x00"
      "\x07\x09",
      50);
  EXPECT_EQ(cdr, expected);
}

TEST(Ros2Image, RoundTrips) {
  std::string pixels(160 * 120 * 3, '\0');
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<char>(i * 7);
  std::string cdr;
  Ros2ImageToCdr(3.999999999, "camera", 160, 120, "rgb8", pixels, cdr);
  const auto image = Ros2ImageFromCdr(cdr);
  ASSERT_TRUE(image);
  EXPECT_NEAR(image->time, 3.999999999, 1e-9);
  EXPECT_EQ(image->frame_id, "camera");
  EXPECT_EQ(image->width, 160);
  EXPECT_EQ(image->height, 120);
  EXPECT_EQ(image->encoding, "rgb8");
  EXPECT_EQ(image->step, 480u);
  EXPECT_EQ(image->pixels, pixels);
}

TEST(Ros2Image, WhatIsNotAnImageIsRefused) {
  std::string cdr;
  Ros2ImageToCdr(1, "camera", 4, 2, "rgb8", std::string(24, 'x'), cdr);
  for (size_t n = 0; n < cdr.size(); ++n) EXPECT_FALSE(Ros2ImageFromCdr(cdr.substr(0, n))) << n;
  EXPECT_FALSE(Ros2ImageFromCdr("{\"timestamp\":1}"));  // an old recording's JSON
  std::string huge = cdr;
  huge[huge.size() - 24 - 4 + 3] = '\x7f';  // the data length's top byte: past the end
  EXPECT_FALSE(Ros2ImageFromCdr(huge));
  std::string big_endian = cdr;
  big_endian[1] = '\x00';
  EXPECT_FALSE(Ros2ImageFromCdr(big_endian));
}

TEST(Ros2Image, RecordingsCarryImagesAsRos2ImagesInCdr) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-ros2-image.mcap";
  {
    Recorder recorder(path);
    Frame frame;
    frame.camera = FrameCamera{0, 0, 0, 0, 160, 120};
    cv::Mat camera(120, 160, CV_8UC3, cv::Scalar(10, 20, 30)), edges(120, 160, CV_8UC1, cv::Scalar(255));
    recorder.Write(frame, &camera, &edges);
    recorder.Close();
  }
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  for (std::string_view topic : {kCameraTopic, kEdgesTopic}) {
    const mcap::Channel* channel = reader.FindChannel(topic);
    ASSERT_NE(channel, nullptr);
    EXPECT_EQ(channel->message_encoding, "cdr");
  }
  int images = 0;
  reader.AllMessages([&](const mcap::Message& m) {
    const auto image = Ros2ImageFromCdr(m.data);
    if (m.channel_id == reader.FindChannel(kCameraTopic)->id) {
      ++images;
      EXPECT_TRUE(image && image->encoding == "rgb8" && image->pixels.substr(0, 3) == "\x0a\x14\x1e");
    }
    return true;
  });
  EXPECT_EQ(images, 1);
  unlink(path.c_str());
}

}  // namespace
}  // namespace mbl::record
