// Images as ROS 2 sensor_msgs/msg/Image in CDR: the bytes ROS 2 writes, read back exactly, and
// a message that is not one (truncated, lengths past its end) is refused, never read past.
#include "record/ros2_image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/core.hpp>

#include "core/jpeg.h"
#include "core/shared_pool.h"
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

TEST(Ros2Image, TheCompressedImageCdrLayoutIsRos2s) {
  std::string cdr;
  Ros2CompressedImageHeadToCdr(12.25, "cam", "jpeg", 3, cdr);
  cdr += "\xff\xd8\xff";
  // CDR_LE; stamp; frame_id "cam\0"; format "jpeg\0" (length 5) and 3 bytes of padding to align
  // the data's length; the length 3 and the bytes.
  const std::string expected(
      "\x00\x01\x00\x00"
      "\x0c\x00\x00\x00"
      "\x80\xb2\xe6\x0e"
      "\x04\x00\x00\x00"
      "cam\x00"
      "\x05\x00\x00\x00"
      "jpeg\x00"
      "\x00\x00\x00"
      "\x03\x00\x00\x00"
      "\xff\xd8\xff",
      39);
  EXPECT_EQ(cdr, expected);
  const auto image = Ros2CompressedImageFromCdr(cdr);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->time, 12.25);
  EXPECT_EQ(image->frame_id, "cam");
  EXPECT_EQ(image->format, "jpeg");
  EXPECT_EQ(image->data, "\xff\xd8\xff");
  for (size_t n = 0; n < cdr.size(); ++n) EXPECT_FALSE(Ros2CompressedImageFromCdr(cdr.substr(0, n))) << n;
  EXPECT_FALSE(Ros2CompressedImageFromCdr(cdr + "x"));  // bytes past the message
}

// The recorder's camera channel: on request a simulated frame's noise-free render on
// /camera/render, raw (the frame carries the draws that make it noisy), and a frame without a
// render as it is; JPEG CompressedImages or raw Images of the pixels as sensed on /camera on
// request. The edges stay raw (binary edges survive zstd, not JPEG).
void CheckRecordedImages(CameraFormat format, bool with_render) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-ros2-image.mcap";
  {
    RecorderOptions options;
    options.camera = format;
    Recorder recorder(path, options);
    Frame frame;
    frame.camera = FrameCamera{0, 0, 0, 0, 160, 120, CameraNoiseDraws{1.1f, 9, 0}, {}, {}, false};
    if (with_render) {
      auto render = std::make_shared<Image>();
      render->width = 160;
      render->height = 120;
      render->rgb.assign(160 * 120 * 3, 7);
      frame.camera_render = render;
    }
    cv::Mat camera(120, 160, CV_8UC3, cv::Scalar(10, 20, 30)), edges(120, 160, CV_8UC1, cv::Scalar(255));
    recorder.Write(frame, &camera, &edges);
    recorder.Close();
  }
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  const std::string_view topic = format == CameraFormat::kRender ? kCameraRenderTopic : kCameraTopic;
  EXPECT_EQ(reader.FindChannel(format == CameraFormat::kRender ? kCameraTopic : kCameraRenderTopic), nullptr);
  const auto schema_of = [&](std::string_view name) {
    const mcap::Channel* channel = reader.FindChannel(name);
    EXPECT_NE(channel, nullptr) << name;
    if (channel) {
      EXPECT_EQ(channel->message_encoding, "cdr");
    }
    return channel ? reader.Schemas().at(channel->schema_id) : mcap::Schema{};
  };
  const mcap::Schema camera_schema = schema_of(topic), edges_schema = schema_of(kEdgesTopic);
  EXPECT_EQ(camera_schema.encoding, "ros2msg");
  EXPECT_EQ(camera_schema.name, format == CameraFormat::kJpeg ? kRos2CompressedImageSchemaName : kRos2ImageSchemaName);
  EXPECT_EQ(edges_schema.name, kRos2ImageSchemaName);
  int images = 0;
  const mcap::Channel* camera_channel = reader.FindChannel(topic);
  const mcap::Channel* edges_channel = reader.FindChannel(kEdgesTopic);
  if (!camera_channel || !edges_channel) return;
  reader.AllMessages([&](const mcap::Message& m) {
    if (m.channel_id == camera_channel->id) {
      ++images;
      if (format == CameraFormat::kJpeg) {
        const auto image = Ros2CompressedImageFromCdr(m.data);
        EXPECT_TRUE(image && image->format == "jpeg");
        if (!image) return true;
        const JpegImage pixels = DecodeJpeg(image->data);
        EXPECT_EQ(pixels.width, 160);
        EXPECT_EQ(pixels.height, 120);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(static_cast<uint8_t>(pixels.pixels[c]), 10 * (c + 1), 2) << c;
      } else {
        const auto image = Ros2ImageFromCdr(m.data);
        const bool render = format == CameraFormat::kRender && with_render;
        EXPECT_TRUE(image && image->encoding == "rgb8" && image->pixels.size() == 160u * 120u * 3u);
        if (image) {
          EXPECT_EQ(image->pixels.substr(0, 3), render ? "\x07\x07\x07" : "\x0a\x14\x1e");
        }
      }
    } else if (m.channel_id == edges_channel->id) {
      const auto image = Ros2ImageFromCdr(m.data);
      EXPECT_TRUE(image && image->encoding == "mono8" && image->pixels.size() == 160u * 120u);
    } else if (m.channel_id == reader.FindChannel(kFrameTopic)->id) {
      // The draws are in the frame whatever keeps the pixels (a replay compares frames).
      EXPECT_NE(m.data.find("\"noise\":{\"gain\":1.1,\"offset\":9,\"smear\":0}"), std::string_view::npos) << m.data;
    }
    return true;
  });
  EXPECT_EQ(images, 1);
  unlink(path.c_str());
}

TEST(Ros2Image, RecordingsCarryTheRenderOnRequest) { CheckRecordedImages(CameraFormat::kRender, true); }

// By default a frame with its camera's true view is written without pixels (a reader renders it
// again), a frame without one (a real robot's) with its pixels and edges, as sensed.
TEST(Ros2Image, RecordingsCarryTheViewNotPixelsByDefault) {
  ASSERT_EQ(RecorderOptions{}.camera, CameraFormat::kView);
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-view.mcap";
  {
    Recorder recorder(path);
    cv::Mat camera(120, 160, CV_8UC3, cv::Scalar(10, 20, 30)), edges(120, 160, CV_8UC1, cv::Scalar(255));
    for (int i = 0; i < 2; ++i) {
      Frame frame;
      frame.time = i;
      frame.camera = FrameCamera{0, 0, 0, 0, 160, 120, {}, {}, {}, true};
      if (i == 0) frame.camera->view = CameraView{{1, 2}, 0.1, 0.5, -0.1};
      recorder.Write(frame, &camera, &edges);
    }
    recorder.Close();
  }
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  std::vector<uint64_t> camera_times, edge_times;
  reader.AllMessages([&](const mcap::Message& m) {
    if (m.channel_id == reader.FindChannel(kCameraTopic)->id) camera_times.push_back(m.log_time);
    if (m.channel_id == reader.FindChannel(kEdgesTopic)->id) edge_times.push_back(m.log_time);
    return true;
  });
  EXPECT_EQ(camera_times, std::vector<uint64_t>{1000000000u}) << "only the frame without a view";
  EXPECT_EQ(edge_times, std::vector<uint64_t>{1000000000u});
  unlink(path.c_str());
}
TEST(Ros2Image, RecordingsCarryAFrameWithoutARenderAsItIs) { CheckRecordedImages(CameraFormat::kRender, false); }
TEST(Ros2Image, RecordingsCarryTheCameraAsJpegOnRequest) { CheckRecordedImages(CameraFormat::kJpeg, true); }
TEST(Ros2Image, RecordingsCarryTheCameraRawOnRequest) { CheckRecordedImages(CameraFormat::kRaw, true); }

// The recorder holds a frame's render, not a copy, until its writer thread has written it, then
// lets it go; the producer takes its buffers from a pool they come back to (as SimRobot does).
// Each render written is the one its frame had, while the producer keeps refilling the buffers
// handed back (run under TSan).
TEST(Ros2Image, TheRecorderHoldsARenderUntilWrittenAndLetsItGo) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-renders.mcap";
  SharedPool<Image> pool(16);
  const int frames = 600;
  {
    RecorderOptions options;
    options.camera = CameraFormat::kRender;
    options.queue = 8;  // the producer waits for the writer now and then
    Recorder recorder(path, options);
    for (int i = 0; i < frames; ++i) {
      std::shared_ptr<Image> render = pool.Take();
      render->width = 16;
      render->height = 8;
      render->rgb.assign(16 * 8 * 3, static_cast<uint8_t>(i));
      Frame frame;
      frame.time = 0.1 * i;
      frame.camera = FrameCamera{frame.time, static_cast<uint64_t>(i), 0, 0, 16, 8, CameraNoiseDraws{}, {}, {}, false};
      frame.camera_render = std::move(render);
      recorder.Write(frame);
    }
    recorder.Close();
  }
  EXPECT_LE(pool.Made(), 12u) << "the queue holds 8 frames; written renders come back";
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  int seen = 0;
  reader.AllMessages(
      [&](const mcap::Message& m) {
        const auto image = Ros2ImageFromCdr(m.data);
        EXPECT_TRUE(image && image->pixels == std::string(16 * 8 * 3, static_cast<char>(seen))) << seen;
        ++seen;
        return true;
      },
      reader.FindChannel(kCameraRenderTopic)->id);
  EXPECT_EQ(seen, frames);
  unlink(path.c_str());
}

}  // namespace
}  // namespace mbl::record
