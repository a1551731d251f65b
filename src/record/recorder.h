#pragma once
// Recorder: writes Frames to an MCAP file (DESIGN.md section 2: an observer outside the core).
// Channels: /frame (mbl.Frame JSON, every tick), /map (mbl_msgs/msg/SpatialMap CDR, MBL's bins,
// on ticks with a new camera frame unless map_every_tick), and on ticks with a new camera frame
// under CameraFormat kRender, kJpeg or kRaw (or from a real robot) /camera/render (ROS 2 Image: a
// simulated camera's noise-free render, its noise draws in the frame) or /camera (ROS 2
// CompressedImage JPEG, or Image with raw pixels), and /edges (ROS 2 Image, mono8).
// Attachments and metadata make the recording self-contained (scene, robot, rules, config,
// seed, version).
//
// Write() only copies the tick into a bounded queue; a writer thread, woken every few ms,
// serialises, compresses and writes it, so a run pays little for being recorded. The file's
// bytes do not depend on the threading (one writer, frames in order) except where the
// wall-clock flush cuts chunks.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "record/frame.h"
#include "record/mcap.h"

namespace mbl::record {

/// Channel topics and attachment names shared by the recorder and its readers.
inline constexpr std::string_view kFrameTopic = "/frame";
inline constexpr std::string_view kMapTopic = "/map";
inline constexpr std::string_view kCameraTopic = "/camera";
inline constexpr std::string_view kCameraRenderTopic = "/camera/render";
inline constexpr std::string_view kEdgesTopic = "/edges";
/// Metadata record with the run's settings (seed, version, scene options, ...).
inline constexpr std::string_view kRunMetadata = "mbl.run";

/// How the camera's images are kept. kView (the default): no pixels for a simulated frame, only
/// its true view and the objects' poses (FrameCamera::view, objects) and its noise draws in the
/// frame, from which a reader renders it again with the attached scene, applies the noise and
/// finds the edges: exact, and nearly free to write (renders cost the writer more than all the
/// rest; `mbl export` writes a copy with the images, for viewers such as Foxglove). kRender: the
/// noise-free render on /camera/render, raw (about 45:1 under zstd), and the draws. A frame without
/// a view or render (a real robot's) is written as it is. kJpeg: the pixels as sensed, JPEG, on
/// /camera (what Foxglove shows as the robot saw it); kRaw: the same, raw (a 15-minute recording
/// is 400 MB). The edge image (not under kView) stays raw: binary edges squeeze under zstd, JPEG
/// would blur them.
enum class CameraFormat { kView, kRender, kJpeg, kRaw };

struct RecorderOptions {
  bool images = true;  ///< write the camera (/camera/render or /camera) and /edges
  bool map = true;     ///< write /map
  /// false: /map on ticks with a new camera frame (10 Hz) and the first; true: every tick. The
  /// map is six arrays of 360 bins (6.5 KB), half of a recording's bytes.
  bool map_every_tick = false;
  CameraFormat camera = CameraFormat::kView;
  int jpeg_quality = 90;             ///< 1..100
  double flush_sim_seconds = 10;     ///< s of simulated time after which the open chunk is written
  double flush_wall_seconds = 2;     ///< s of wall time after which the open chunk is written
  uint64_t chunk_size = 2 << 20;     ///< bytes of uncompressed records per chunk
  std::string compression = "zstd";  ///< of the chunks: "zstd" or "" (none)
  int zstd_level = 1;
  bool thread = true;  ///< serialise and write on a writer thread
  /// Ticks the queue holds before Write() waits for the writer: 1024, 60 ms of a full-speed
  /// run, against the writer's 5 ms period.
  size_t queue = 1024;
};

class Recorder {
 public:
  /// Creates the file and its channels (McapError when it cannot).
  explicit Recorder(const std::string& path, RecorderOptions options = {});
  ~Recorder();  ///< Close()s, swallowing errors
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Attachments and metadata go before the first frame.
  void Attach(const std::string& name, const std::string& media_type, std::string_view data);
  void Meta(const std::string& name, const mcap::KeyValues& values);
  /// One tick, numbered in the recording (Frame::index 0 first). `camera` (CV_8UC3 RGB) and `edges` (CV_8UC1) are written when non-null and
  /// non-empty (pass them only on ticks with a new frame). Rethrows a writer thread's error.
  void Write(const Frame& frame, const cv::Mat* camera = nullptr, const cv::Mat* edges = nullptr);
  /// Drains the queue, writes the summary and footer; idempotent.
  void Close();

 private:
  struct Job {
    Frame frame;
    cv::Mat camera, edges;
    std::shared_ptr<const Image> render;  // kRender: held, not copied
  };
  void Serialise(const Job& job);
  void WriteRaw(uint16_t channel, double time, const cv::Mat& image);
  void Run();  // the writer thread

  RecorderOptions options_;
  mcap::McapWriter writer_;
  uint16_t frame_channel_ = 0, map_channel_ = 0, camera_channel_ = 0, edges_channel_ = 0;
  double last_flush_time_ = 0;
  uint64_t written_ = 0;  // frames handed to Write
  std::string text_;
  std::string jpeg_;

  // A ring of jobs: [tail_, head_) are queued; slots are reused so steady state allocates nothing.
  std::vector<Job> ring_;
  size_t head_ = 0, tail_ = 0;
  bool stop_ = false, closed_ = false;
  bool writer_waiting_ = false, producer_waiting_ = false;
  size_t WakeBatch() const { return ring_.size() / 2; }
  static constexpr std::chrono::milliseconds kWriterPeriod{5};
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::thread thread_;
};

/// ns of log time for a simulated time in s.
uint64_t LogTime(double time);

/// Writes an image (height rows of width * channels bytes: rgb8 or mono8) on `channel` as a ROS 2
/// Image, its pixels copied once (into the chunk); `head` is scratch for the message's head.
void WriteImageMessage(mcap::McapWriter& writer, uint16_t channel, double time, int width, int height, int channels,
                       const uint8_t* data, std::string& head);
/// The same as a ROS 2 CompressedImage, JPEG of `quality` (rows `step` bytes apart); `jpeg` is
/// scratch for the encoded image.
void WriteJpegMessage(mcap::McapWriter& writer, uint16_t channel, double time, int width, int height, int channels,
                      size_t step, const uint8_t* data, int quality, std::string& head, std::string& jpeg);

}  // namespace mbl::record
