// A recording keeps a simulated camera's true view and objects (the default) or its noise-free
// render, and each frame's noise draws; rendered again from the view (RecordedCamera) or with the
// noise applied again (RecordedCameraNoise), they give the pixels the robot saw, bit for bit, with
// motion blur, camera latency and its background render included, and the view gives the edges
// the goal-module found.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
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
  std::vector<uint8_t> pixels, edges;
  bool smeared = false;
};

struct Scene {
  std::string file = std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt";
  std::string module;  // "": find_goal
  double seconds = 30;
};

// Runs `scene` recorded and returns what the robot saw, by frame log time.
std::map<uint64_t, Sensed> RunRecorded(const std::string& path, double camera_latency, record::CameraFormat camera,
                                       const Scene& scene = {}) {
  WorldModel world = mbl::LoadScene(scene.file);
  RunOptions options;
  options.seed = 4;
  options.time_limit = scene.seconds;
  options.camera_latency = camera_latency;
  if (!scene.module.empty()) options.module = scene.module;
  record::RecorderOptions recorder_options;
  recorder_options.camera = camera;
  RunRecorder recorder(path, SceneArgs{}, world, options, recorder_options);
  std::map<uint64_t, Sensed> sensed;
  const FrameObserver keep = [&](const record::Frame& f) {
    if (!f.camera || f.camera_pixels.empty()) return;
    const record::PixelView& v = f.camera_pixels;
    Sensed& s = sensed[record::LogTime(f.time)];
    s.pixels.assign(v.data, v.data + static_cast<size_t>(v.width) * static_cast<size_t>(v.height) * 3);
    const record::PixelView& e = f.edge_pixels;
    if (!e.empty()) s.edges.assign(e.data, e.data + static_cast<size_t>(e.width) * static_cast<size_t>(e.height));
    s.smeared = f.camera->noise && f.camera->noise->smear > 1.0f / 16;
  };
  RunScene(world, options, {recorder.Observer(), keep});
  recorder.Close();
  return sensed;
}

void ExpectTheViewGivesWhatTheRobotSaw(double camera_latency, const Scene& scene = {}) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-view.mcap";
  const std::map<uint64_t, Sensed> sensed = RunRecorded(path, camera_latency, record::CameraFormat::kView, scene);
  const bool navigation = scene.module.empty();
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  EXPECT_EQ(reader.FindChannel(record::kCameraRenderTopic), nullptr);
  for (const std::string_view topic : {record::kCameraTopic, record::kEdgesTopic}) {
    const mcap::Channel* c = reader.FindChannel(topic);
    for (size_t k = 0; c && k < reader.Chunks().size(); ++k)
      EXPECT_EQ(reader.MessageCountIn(k, c->id), 0u) << topic << ": no pixels are written";
  }
  const std::unique_ptr<RecordedCamera> camera = RecordedCamera::Open(reader);
  ASSERT_TRUE(camera);
  size_t compared = 0, with_edges = 0, smeared = 0;
  std::vector<Pose2> first_objects, last_objects;
  record::Frame frame;
  reader.AllMessages(
      [&](const mcap::Message& m) {
        record::FrameFromJson(m.data, "", frame);
        if (!frame.camera) return true;
        const auto seen = sensed.find(m.log_time);
        EXPECT_TRUE(seen != sensed.end()) << m.log_time;
        EXPECT_TRUE(camera->Remake(frame)) << "a simulated frame keeps its view";
        if (seen == sensed.end()) return true;
        EXPECT_EQ(camera->Pixels().rgb, seen->second.pixels) << "frame at " << m.log_time;
        const cv::Mat* edges = camera->Edges();
        EXPECT_EQ(edges != nullptr, !seen->second.edges.empty()) << "frame at " << m.log_time;
        if (edges && !seen->second.edges.empty()) {
          EXPECT_TRUE(std::equal(seen->second.edges.begin(), seen->second.edges.end(), edges->data))
              << "edges of the frame at " << m.log_time;
          ++with_edges;
        }
        if (seen->second.smeared) ++smeared;
        if (compared == 0) first_objects = frame.camera->objects;
        last_objects = frame.camera->objects;
        ++compared;
        return true;
      },
      reader.FindChannel(record::kFrameTopic)->id);
  EXPECT_EQ(compared, sensed.size());
  EXPECT_GT(compared, 250u);  // 30 s or more at 10 Hz
  if (navigation) {
    EXPECT_EQ(with_edges, compared) << "the navigation goal-module finds edges in every frame";
  } else {
    EXPECT_EQ(with_edges, 0u) << "the push goal-modules find none";
    EXPECT_NE(first_objects, last_objects) << "the box was pushed";
  }
  EXPECT_GT(smeared, 0u) << "the run turns, so some frames are blurred";
  std::filesystem::remove(path);
}

TEST(RecordCamera, TheViewGivesWhatTheRobotSawAndItsEdges) { ExpectTheViewGivesWhatTheRobotSaw(0); }
TEST(RecordCamera, SoDoesItWithCameraLatency) { ExpectTheViewGivesWhatTheRobotSaw(0.04); }
// Objects in the frame are where they were when it was taken, the box while it is pushed too.
TEST(RecordCamera, SoDoesItWhileTheRobotPushesABox) {
  ExpectTheViewGivesWhatTheRobotSaw(0.04, {std::string(MBL_SOURCE_DIR) + "/worlds/push/two-rooms.sim", "push_box", 60});
}

void ExpectTheRenderGivesWhatTheRobotSaw(double camera_latency) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-render.mcap";
  const std::map<uint64_t, Sensed> sensed = RunRecorded(path, camera_latency, record::CameraFormat::kRender);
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

// A view read from a file reaches the renderer only when it fits the recorded scene and is
// within bounds: else an error names the recording and the frame.
TEST(RecordCamera, AViewThatDoesNotFitIsAnError) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-bad-view.mcap";
  (void)RunRecorded(path, 0, record::CameraFormat::kView);
  const mcap::McapReader reader = mcap::McapReader::Open(path);
  const std::unique_ptr<RecordedCamera> camera = RecordedCamera::Open(reader);
  ASSERT_TRUE(camera);
  record::Frame good;
  reader.AllMessages(
      [&](const mcap::Message& m) {
        record::FrameFromJson(m.data, "", good);
        return !good.camera;
      },
      reader.FindChannel(record::kFrameTopic)->id);
  ASSERT_TRUE(good.camera && good.camera->view);
  ASSERT_TRUE(camera->Remake(good));
  const std::vector<std::function<void(record::FrameCamera&)>> breaks = {
      [](record::FrameCamera& c) { c.view->position.x = NAN; },
      [](record::FrameCamera& c) { c.view->position.y = 1e300; },
      [](record::FrameCamera& c) { c.view->height = -1; },
      [](record::FrameCamera& c) { c.view->yaw = INFINITY; },
      [](record::FrameCamera& c) { c.view->tilt = -1.5; },
      [](record::FrameCamera& c) { c.width = 320; },
      [](record::FrameCamera& c) {
        c.objects.push_back({0, 0, 0});
      },
      [](record::FrameCamera& c) {
        c.noise = CameraNoiseDraws{1, 0x10000, 0};
      },
  };
  for (size_t k = 0; k < breaks.size(); ++k) {
    record::Frame bad = good;
    breaks[k](*bad.camera);
    try {
      camera->Remake(bad);
      ADD_FAILURE() << "break " << k << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("(frame " + std::to_string(good.index) + ")"), std::string::npos)
          << e.what();
    }
  }
  record::Frame none = good;
  none.camera->view.reset();
  EXPECT_FALSE(camera->Remake(none));
  std::filesystem::remove(path);
}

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
