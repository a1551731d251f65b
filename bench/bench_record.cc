// The recorder's writer alone: 15 simulated minutes of ticks (frames, maps, camera and edge
// images from a real run of the navigation goal-module in the micromouse maze 50.txt, taken
// once and kept in memory) serialised, compressed and written on the calling thread. CPU time
// per 15 minutes is what a recorded run's writer thread costs; the variants say which part costs
// what. Counter MB: the file's size.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "app/run_scene.h"
#include "core/jpeg.h"
#include "record/recorder.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

struct Tick {
  record::Frame frame;
  cv::Mat camera, edges;
};

const std::vector<Tick>& Ticks() {
  static const std::vector<Tick> ticks = [] {
    WorldModel world = LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt");
    std::erase_if(world.objects, [](const WorldObject& o) { return o.kind == ObjectKind::kCan; });
    world.goals.clear();
    app::RunOptions options;
    options.seed = 1;
    options.time_limit = 900;
    std::vector<Tick> out;
    const auto copy = [](const record::PixelView& v, int type) {
      return v.empty() ? cv::Mat() : cv::Mat(v.height, v.width, type, const_cast<uint8_t*>(v.data)).clone();
    };
    app::RunScene(world, options, {[&](const record::Frame& f) {
                    out.push_back({f, copy(f.camera_pixels, CV_8UC3), copy(f.edge_pixels, CV_8UC1)});
                    out.back().frame.camera_pixels = out.back().frame.edge_pixels = {};
                    // (the render is shared, and the robot makes a new one while this one is held)
                  }});
    return out;
  }();
  return ticks;
}

void BM_RecorderWriter15Min(benchmark::State& state, record::RecorderOptions options) {
  const std::vector<Tick>& ticks = Ticks();
  options.thread = false;
  options.flush_wall_seconds = 1e9;  // chunks cut by size and simulated time only
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mbl-bench-writer-" + std::to_string(getpid()) + ".mcap")).string();
  for (auto _ : state) {
    record::Recorder recorder(path, options);
    for (const Tick& t : ticks)
      recorder.Write(t.frame, t.camera.empty() ? nullptr : &t.camera, t.edges.empty() ? nullptr : &t.edges);
    recorder.Close();
  }
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}

record::RecorderOptions Options(bool images, bool map, const std::string& compression = "zstd",
                                record::CameraFormat camera = record::CameraFormat::kView) {
  record::RecorderOptions o;
  o.camera = camera;
  o.compression = compression;
  o.images = images;
  o.map = map;
  return o;
}

BENCHMARK_CAPTURE(BM_RecorderWriter15Min, everything, Options(true, true))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, render_camera, Options(true, true, "zstd", record::CameraFormat::kRender))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, jpeg_camera, Options(true, true, "zstd", record::CameraFormat::kJpeg))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, raw_camera, Options(true, true, "zstd", record::CameraFormat::kRaw))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, no_images, Options(false, true))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, no_map, Options(true, false))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, frames_only, Options(false, false))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, everything_uncompressed, Options(true, true, ""))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecorderWriter15Min, no_images_uncompressed, Options(false, true, ""))
    ->Unit(benchmark::kMillisecond);

// The parts of one tick's cost, over every tick of the 15 minutes.
void BM_FrameCopy(benchmark::State& state) {
  const std::vector<Tick>& ticks = Ticks();
  record::Frame slot;
  for (auto _ : state) {
    for (const Tick& t : ticks) {
      slot = t.frame;
      benchmark::DoNotOptimize(slot);
    }
  }
}
BENCHMARK(BM_FrameCopy)->Unit(benchmark::kMillisecond);

void BM_FrameToJson(benchmark::State& state) {
  const std::vector<Tick>& ticks = Ticks();
  std::string text;
  for (auto _ : state) {
    for (const Tick& t : ticks) record::FrameToJson(t.frame, text);
  }
}
BENCHMARK(BM_FrameToJson)->Unit(benchmark::kMillisecond);

void BM_MapToJson(benchmark::State& state) {
  const std::vector<Tick>& ticks = Ticks();
  std::string text;
  for (auto _ : state) {
    for (const Tick& t : ticks) {
      if (t.frame.camera) record::MapToJson(t.frame, text);
    }
  }
}
BENCHMARK(BM_MapToJson)->Unit(benchmark::kMillisecond);

void BM_CameraJpeg(benchmark::State& state) {
  const std::vector<Tick>& ticks = Ticks();
  std::string jpeg;
  size_t bytes = 0, images = 0;
  for (auto _ : state) {
    bytes = images = 0;
    for (const Tick& t : ticks) {
      if (t.camera.empty()) continue;
      EncodeJpeg({t.camera.data, t.camera.cols, t.camera.rows, 3, t.camera.step}, 90, jpeg);
      bytes += jpeg.size();
      ++images;
    }
  }
  state.counters["KB_per_image"] = images ? static_cast<double>(bytes) / static_cast<double>(images) / 1e3 : 0;
}
BENCHMARK(BM_CameraJpeg)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mbl
