#include "record/recorder.h"

#include "record/ros2_image.h"

#include <pthread.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "core/jpeg.h"

namespace mbl::record {

uint64_t LogTime(double time) { return time <= 0 ? 0 : static_cast<uint64_t>(std::llround(time * 1e9)); }

namespace {
mcap::WriterOptions WriterOptionsOf(const RecorderOptions& o) {
  mcap::WriterOptions w;
  w.library = "mbl";
  w.chunk_size = o.chunk_size;
  w.flush_interval = o.flush_wall_seconds;
  w.compression = o.compression;
  w.zstd_level = o.zstd_level;
  return w;
}
}  // namespace

Recorder::Recorder(const std::string& path, RecorderOptions options)
    : options_(std::move(options)), writer_(path, WriterOptionsOf(options_)) {
  const uint16_t frame_schema = writer_.AddSchema("mbl.Frame", "jsonschema", FrameJsonSchema());
  const uint16_t map_schema =
      writer_.AddSchema(std::string(kSpatialMapSchemaName), "ros2msg", std::string(SpatialMapSchema()));
  frame_channel_ = writer_.AddChannel(std::string(kFrameTopic), "json", frame_schema);
  map_channel_ = writer_.AddChannel(std::string(kMapTopic), "cdr", map_schema);
  if (options_.images) {
    if (options_.jpeg_quality < 1 || options_.jpeg_quality > 100) {
      throw std::invalid_argument("recorder: JPEG quality must be 1..100");
    }
    const uint16_t raw_schema =
        writer_.AddSchema(std::string(kRos2ImageSchemaName), "ros2msg", std::string(Ros2ImageSchema()));
    const uint16_t camera_schema = options_.camera == CameraFormat::kJpeg
                                       ? writer_.AddSchema(std::string(kRos2CompressedImageSchemaName), "ros2msg",
                                                           std::string(Ros2CompressedImageSchema()))
                                       : raw_schema;
    // Images in chunks of their own: zstd is faster on pixels and on text apart than mixed.
    camera_channel_ =
        writer_.AddChannel(std::string(options_.camera == CameraFormat::kRender ? kCameraRenderTopic : kCameraTopic),
                           "cdr", camera_schema, {}, 1);
    edges_channel_ = writer_.AddChannel(std::string(kEdgesTopic), "cdr", raw_schema, {}, 1);
  }
  if (options_.thread) {
    ring_.resize(std::max<size_t>(options_.queue, 2));
    thread_ = std::thread([this] { Run(); });
  }
}

Recorder::~Recorder() {
  try {
    Close();
  } catch (...) {  // a destructor must not throw; Close() explicitly to see errors
  }
}

void Recorder::Attach(const std::string& name, const std::string& media_type, std::string_view data) {
  writer_.AddAttachment(name, media_type, data);
}

void Recorder::Meta(const std::string& name, const mcap::KeyValues& values) { writer_.AddMetadata(name, values); }

void WriteImageMessage(mcap::McapWriter& writer, uint16_t channel, double time, int width, int height, int channels,
                       const uint8_t* data, std::string& head) {
  // Raw pixels as a ROS 2 Image in CDR; zstd squeezes flat regions.
  const std::string_view pixels(
      reinterpret_cast<const char*>(data),
      static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(channels));
  Ros2ImageHeadToCdr(time, "camera", width, height, channels == 3 ? "rgb8" : "mono8", pixels.size(), head);
  const std::string_view parts[] = {head, pixels};
  writer.Write(channel, LogTime(time), parts, LogTime(time));
}

void WriteJpegMessage(mcap::McapWriter& writer, uint16_t channel, double time, int width, int height, int channels,
                      size_t step, const uint8_t* data, int quality, std::string& head, std::string& jpeg) {
  EncodeJpeg({data, width, height, channels, step}, quality, jpeg);
  Ros2CompressedImageHeadToCdr(time, "camera", "jpeg", jpeg.size(), head);
  const std::string_view parts[] = {head, jpeg};
  writer.Write(channel, LogTime(time), parts, LogTime(time));
}

void Recorder::WriteRaw(uint16_t channel, double time, const cv::Mat& image) {
  const cv::Mat m = image.isContinuous() ? image : image.clone();
  WriteImageMessage(writer_, channel, time, m.cols, m.rows, m.channels(), m.data, text_);
}

void Recorder::Serialise(const Job& job) {
  const Frame& frame = job.frame;
  const uint64_t t = LogTime(frame.time);
  FrameToJson(frame, text_);
  writer_.Write(frame_channel_, t, text_);
  if (options_.map && (options_.map_every_tick || frame.camera || frame.index == 0)) {
    MapToCdr(frame, text_);
    writer_.Write(map_channel_, t, text_);
  }
  // (Under kView a frame with a view has no images here: Write() kept none.)
  if (options_.images && job.render) {
    const Image& r = *job.render;
    WriteImageMessage(writer_, camera_channel_, frame.time, r.width, r.height, 3, r.rgb.data(), text_);
  } else if (options_.images && !job.camera.empty()) {
    if (options_.camera == CameraFormat::kJpeg) {
      const cv::Mat& c = job.camera;
      WriteJpegMessage(writer_, camera_channel_, frame.time, c.cols, c.rows, c.channels(), c.step, c.data,
                       options_.jpeg_quality, text_, jpeg_);
    } else {
      WriteRaw(camera_channel_, frame.time, job.camera);
    }
  }
  if (options_.images && !job.edges.empty()) WriteRaw(edges_channel_, frame.time, job.edges);
  // A deterministic bound on what a crash can lose, whatever the wall-clock pace.
  if (frame.time - last_flush_time_ >= options_.flush_sim_seconds) {
    writer_.Flush();
    last_flush_time_ = frame.time;
  }
}

namespace {
// A plain copy into the slot's own buffer (cv::Mat::copyTo may dispatch to a thread pool).
void CopyImage(const cv::Mat* from, cv::Mat& to) {
  if (!from || from->empty()) {
    to.release();
    return;
  }
  to.create(from->rows, from->cols, from->type());
  if (from->isContinuous()) {
    std::memcpy(to.data, from->data, from->total() * from->elemSize());
  } else {
    from->copyTo(to);
  }
}
}  // namespace

void Recorder::Write(const Frame& frame, const cv::Mat* camera, const cv::Mat* edges) {
  if (closed_) throw mcap::McapError("recorder: write after close");
  auto fill = [&](Job& job) {
    job.frame = frame;             // copy assignment reuses the slot's storage
    job.frame.index = written_++;  // a recording's frames count from 0, wherever in a run it began
    job.frame.camera_pixels = job.frame.edge_pixels = {};  // valid only now: the copies below last
    job.render = std::move(job.frame.camera_render);
    // kView: a frame with a view needs no pixels, and its edges are found again in them.
    const bool view_only = options_.camera == CameraFormat::kView && job.frame.camera && job.frame.camera->view;
    const bool render = options_.camera == CameraFormat::kRender && job.render && job.frame.camera &&
                        job.render->width == job.frame.camera->width &&
                        job.render->height == job.frame.camera->height &&
                        job.render->rgb.size() == 3 * static_cast<size_t>(job.render->width) * job.render->height;
    if (!render) job.render.reset();
    CopyImage(render || view_only ? nullptr : camera, job.camera);
    CopyImage(view_only ? nullptr : edges, job.edges);
  };
  if (!options_.thread) {
    Job job;
    fill(job);
    Serialise(job);
    return;
  }
  std::unique_lock lock(mutex_);
  if (head_ - tail_ == ring_.size()) {
    producer_waiting_ = true;
    space_.wait(lock, [&] { return head_ - tail_ < ring_.size() || error_; });
    producer_waiting_ = false;
  }
  if (error_) std::rethrow_exception(error_);
  Job& job = ring_[head_ % ring_.size()];
  lock.unlock();
  fill(job);  // the writer never touches slots at or past head_
  lock.lock();
  ++head_;
  // Wake the writer for a batch of ticks, not every tick: a futex wake per 20 ms tick costs
  // the simulation thread more than the copy.
  if (writer_waiting_ && head_ - tail_ >= WakeBatch()) ready_.notify_one();
}

void Recorder::Run() {
  pthread_setname_np(pthread_self(), "mbl-recorder");  // shows in top and perf
  std::unique_lock lock(mutex_);
  while (true) {
    if (tail_ == head_ && !stop_) {
      // Woken by a timer, and by the producer only when the queue is half full: woken by the
      // simulation thread, the scheduler puts the writer on the simulation's core (wake-affine),
      // so with the other core busy its whole work adds to the run's wall time; woken by a timer
      // it shares that work with whatever else runs (the busy-core cost halved, measured). Time
      // orders nothing here: the file's bytes do not depend on when the writer runs.
      writer_waiting_ = true;
      ready_.wait_for(lock, kWriterPeriod, [&] { return head_ - tail_ >= WakeBatch() || stop_; });
      writer_waiting_ = false;
      if (tail_ == head_ && !stop_) continue;
    }
    if (tail_ == head_) return;  // stopped and drained
    const Job& job = ring_[tail_ % ring_.size()];
    lock.unlock();
    try {
      Serialise(job);
      ring_[tail_ % ring_.size()].render.reset();  // the robot may reuse its buffer
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      space_.notify_all();
      return;
    }
    lock.lock();
    ++tail_;
    if (producer_waiting_) space_.notify_one();
  }
}

void Recorder::Close() {
  if (closed_) return;
  closed_ = true;
  if (thread_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    ready_.notify_one();
    thread_.join();
  }
  if (error_) std::rethrow_exception(error_);
  writer_.Close();
}

}  // namespace mbl::record
