// A recording keeps a simulated camera's noise-free render and each frame's noise draws; the
// noise applied again (RecordedCameraNoise) gives the pixels the robot saw, bit for bit, with
// motion blur, camera latency and its background render included.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/record_run.h"
#include "app/run_scene.h"
#include "record/frame.h"
#include "record/mcap.h"
#include "record/recorder.h"
#include "record/ros2_image.h"
#include "sim/scene_loader.h"

namespace mbl::app {
namespace {

struct Sensed {
  std::vector<uint8_t> pixels;
  bool smeared = false;
};

// Runs 30 s recorded and returns what the robot saw, by frame log time.
std::map<uint64_t, Sensed> RunRecorded(const std::string& path, double camera_latency) {
  WorldModel world = mbl::LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt");
  RunOptions options;
  options.seed = 4;
  options.time_limit = 30;
  options.camera_latency = camera_latency;
  RunRecorder recorder(path, SceneArgs{}, world, options);
  std::map<uint64_t, Sensed> sensed;
  const FrameObserver keep = [&](const record::Frame& f) {
    if (!f.camera || f.camera_pixels.empty()) return;
    const record::PixelView& v = f.camera_pixels;
    Sensed& s = sensed[record::LogTime(f.time)];
    s.pixels.assign(v.data, v.data + static_cast<size_t>(v.width) * static_cast<size_t>(v.height) * 3);
    s.smeared = f.camera->noise && f.camera->noise->smear > 1.0f / 16;
  };
  RunScene(world, options, {recorder.Observer(), keep});
  recorder.Close();
  return sensed;
}

void ExpectTheRenderGivesWhatTheRobotSaw(double camera_latency) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-render.mcap";
  const std::map<uint64_t, Sensed> sensed = RunRecorded(path, camera_latency);
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  ASSERT_EQ(reader.FindChannel(record::kCameraTopic), nullptr);
  const mcap::Channel* renders = reader.FindChannel(record::kCameraRenderTopic);
  const mcap::Channel* frames = reader.FindChannel(record::kFrameTopic);
  ASSERT_TRUE(renders && frames);
  const std::optional<CameraNoiseModel> noise = RecordedCameraNoise(reader);
  ASSERT_TRUE(noise.has_value()) << "the realistic default has camera noise";

  std::map<uint64_t, CameraNoiseDraws> draws;
  record::Frame frame;
  reader.AllMessages(
      [&](const mcap::Message& m) {
        record::FrameFromJson(m.data, "", frame);
        if (frame.camera && frame.camera->noise) draws[m.log_time] = *frame.camera->noise;
        return true;
      },
      frames->id);
  size_t compared = 0, smeared = 0, differ_from_render = 0;
  reader.AllMessages(
      [&](const mcap::Message& m) {
        const auto image = record::Ros2ImageFromCdr(m.data);
        EXPECT_TRUE(image && image->encoding == "rgb8");
        if (!image) return true;
        const auto seen = sensed.find(m.log_time);
        const auto d = draws.find(m.log_time);
        EXPECT_TRUE(seen != sensed.end() && d != draws.end()) << m.log_time;
        if (seen == sensed.end() || d == draws.end()) return true;
        Image render{image->width, image->height, {image->pixels.begin(), image->pixels.end()}};
        Image noisy;
        noise->Apply(d->second, render, noisy);
        EXPECT_EQ(noisy.rgb, seen->second.pixels) << "frame at " << m.log_time;
        ++compared;
        if (seen->second.smeared) ++smeared;
        if (render.rgb != noisy.rgb) ++differ_from_render;
        return true;
      },
      renders->id);
  EXPECT_EQ(compared, sensed.size());
  EXPECT_GT(compared, 250u);  // 30 s at 10 Hz
  EXPECT_EQ(differ_from_render, compared) << "every frame's noise changes its pixels";
  EXPECT_GT(smeared, 0u) << "the run turns, so some frames are blurred";
  std::filesystem::remove(path);
}

TEST(RecordCamera, TheRenderAndItsDrawsGiveWhatTheRobotSaw) { ExpectTheRenderGivesWhatTheRobotSaw(0); }
TEST(RecordCamera, SoTheyDoWithCameraLatency) { ExpectTheRenderGivesWhatTheRobotSaw(0.04); }

// Draws from a file index the noise table and size the blur: out of range, they are refused.
TEST(RecordCamera, DrawsOutOfRangeAreRefused) {
  const CameraNoiseModel model(RealisticNoise().camera, 160, 120, 100);
  const Image render{160, 120, std::vector<uint8_t>(160 * 120 * 3, 100)};
  Image out;
  EXPECT_THROW(model.Apply({1, 0x10000, 0}, render, out), std::invalid_argument);
  EXPECT_THROW(model.Apply({1, 0, 33}, render, out), std::invalid_argument);
  EXPECT_THROW(model.Apply({-1, 0, 0}, render, out), std::invalid_argument);
  EXPECT_THROW(model.Apply({NAN, 0, 0}, render, out), std::invalid_argument);
  EXPECT_NO_THROW(model.Apply({1, 0xffff, 32}, render, out));
}

}  // namespace
}  // namespace mbl::app
