// The replay console session: a recording's frames served by seek, and its timeline
// (docs/console.md).
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "app/builtins.h"
#include "app/console_session.h"
#include "app/record_run.h"
#include "core/jpeg.h"
#include "nav/nav_actions.h"
#include "record/frame.h"
#include "record/mcap.h"
#include "record/query.h"
#include "record/recorder.h"
#include "record/ros2_image.h"

namespace mbl::app {

namespace {

/// Pixels a replayed JPEG may decode to (a camera's images are 160 x 120).
constexpr size_t kMaxImagePixels = size_t{1} << 22;

/// One channel's messages by position, through the chunk message indexes.
struct MessageRefs {
  struct Ref {
    uint64_t log_time = 0;
    size_t chunk = 0;
    uint64_t offset = 0;
  };
  std::vector<Ref> refs;
  std::string topic;
  std::string schema;  ///< the channel's schema name

  void Load(const mcap::McapReader& r, std::string_view name) {
    const mcap::Channel* channel = r.FindChannel(name);
    if (!channel) return;
    topic = name;
    if (const auto it = r.Schemas().find(channel->schema_id); it != r.Schemas().end()) schema = it->second.name;
    for (size_t c = 0; c < r.Chunks().size(); ++c) {
      for (const mcap::IndexEntry& e : r.MessageIndex(c, channel->id)) refs.push_back({e.log_time, c, e.offset});
    }
  }
  /// The last message at or before `log_time`, or nullptr.
  const Ref* AtOrBefore(uint64_t log_time) const {
    auto it = std::upper_bound(refs.begin(), refs.end(), log_time,
                               [](uint64_t t, const Ref& ref) { return t < ref.log_time; });
    if (it == refs.begin()) return nullptr;
    return &*(it - 1);
  }
};

class ReplaySession {
 public:
  ReplaySession(console::FoxgloveServer& server, const std::string& path, const ConsoleSettings& settings)
      : server_(server), settings_(settings), path_(path), reader_(mcap::McapReader::Open(path)) {
    frames_.Load(reader_, record::kFrameTopic);
    maps_.Load(reader_, record::kMapTopic);
    cameras_.Load(reader_, record::kCameraTopic);
    if (cameras_.refs.empty()) {
      cameras_.Load(reader_, record::kCameraRenderTopic);
      try {
        camera_noise_ = RecordedCameraNoise(reader_);
      } catch (const InputError& e) {
        render_note_ = std::string("the camera shows the noise-free render: ") + e.what();
      }
    }
    edges_.Load(reader_, record::kEdgesTopic);
    if (cameras_.refs.empty()) {  // the frames keep the camera's views (or there is no camera)
      try {
        remade_ = RecordedCamera::Open(reader_);
      } catch (const InputError& e) {
        render_note_ = std::string("no camera images: ") + e.what();
      }
    }
    if (!reader_.FindChannel(record::kFrameTopic))
      throw InputError({path, 0, 0}, "not an MBL recording (no /frame channel)");
    if (frames_.refs.empty()) {
      throw InputError({path, 0, 0},
                       "the recording has no indexed frames (a recording cut off before its first chunk?)");
    }
    // The vocabulary of the recorded module (by its registered type; navigation before modules
    // were named), with the recorded table's own monitors, is what its rules were written in.
    const ModuleType* type = nullptr;
    if (const auto m = reader_.FindMetadata(record::kRunMetadata))
      type = CurrentRegistry().FindModule(RecordedModule(m->metadata));
    const VocabularyType* vocabulary = type ? CurrentRegistry().FindVocabulary(type->vocabulary) : nullptr;
    const Vocabulary base = vocabulary ? vocabulary->vocabulary : NavigationVocabulary();
    std::optional<RuleTable> recorded;
    if (const auto a = reader_.FindAttachment(kRulesAttachment)) {
      try {
        recorded = RuleTable::Parse(a->data, kRulesAttachment, base);
      } catch (const InputError&) {}
    }
    const Vocabulary vocab = recorded ? recorded->vocabulary() : base;
    if (const auto a = reader_.FindAttachment(kRulesJsonAttachment)) {
      rules_ = console::RulesJsonFromRecording(nlohmann::json::parse(a->data, nullptr, false), vocab);
    } else {
      rules_ = nlohmann::json::array();
    }
    if (const auto a = reader_.FindAttachment(kMonitorsJsonAttachment)) {
      monitors_ = nlohmann::json::parse(a->data, nullptr, false);
      if (monitors_.is_discarded()) monitors_ = nlohmann::json::array();
    } else {
      monitors_ = MonitorsToJson(*vocab.monitors);
    }
    actions_ = ActionsToJson(*base.actions);
    if (const auto m = reader_.FindMetadata(record::kRunMetadata)) {
      for (const auto& [k, v] : m->metadata) metadata_[k] = v;
    }
    channels_ = console::AddConsoleChannels(server_, true);
    server_.OnClientMessage([this](const console::ClientMessage& m) { mailbox_.Post(m); });
    server_.OnSubscribe([this](uint64_t client, uint32_t channel) {
      uint64_t t = 0;
      std::string payload;
      if (channel == channels_.timeline) {
        std::lock_guard lock(timeline_mutex_);
        for (const std::string& piece : timeline_) server_.PublishTo(client, channel, 0, piece);
        return;
      }
      if (mailbox_.Latest(channel, t, payload)) server_.PublishTo(client, channel, t, payload);
    });
  }

  void Run(const std::function<bool()>& stop) {
    BuildTimeline();
    server_.Start();
    if (settings_.started) settings_.started();
    echo_.Add("replay of " + path_ + ": " + std::to_string(frames_.refs.size()) + " frames");
    if (!render_note_.empty()) echo_.Add(render_note_);
    Seek(0);
    PublishState();
    while (!stop()) {
      for (const console::ClientMessage& m : mailbox_.Take(Clock::now() + std::chrono::milliseconds(50), stop))
        Handle(m);
      if (dirty_) PublishState();
    }
    server_.Stop();  // no more callbacks into this session once it returns
  }

 private:
  using Clock = std::chrono::steady_clock;

  std::string Read(const MessageRefs::Ref& ref) const {
    return std::string(reader_.MessageAt(ref.chunk, ref.offset).data);
  }

  /// An image message as the page's foxglove.RawImage JSON: recordings keep images as ROS 2
  /// Images or CompressedImages (JPEG) in CDR, older ones as that JSON already. Nothing for a
  /// message that is none of these (the page keeps its last image).
  std::optional<std::string> ReadImage(const MessageRefs& channel, const MessageRefs::Ref& ref) const {
    // The draws first: reading the frame's chunk may replace the one the image's bytes are in.
    const std::optional<CameraNoiseDraws> draws =
        channel.topic == record::kCameraRenderTopic ? DrawsAt(ref.log_time) : std::nullopt;
    const std::string_view data = reader_.MessageAt(ref.chunk, ref.offset).data;
    std::string out;
    if (channel.schema == record::kRos2CompressedImageSchemaName) {
      const auto image = record::Ros2CompressedImageFromCdr(data);
      if (!image || image->format != "jpeg") return std::nullopt;
      try {
        const JpegImage pixels = DecodeJpeg(image->data, kMaxImagePixels);
        record::RawImageToJson(image->time, image->frame_id, pixels.width, pixels.height,
                               pixels.channels == 3 ? "rgb8" : "mono8", pixels.pixels, out);
      } catch (const std::runtime_error&) {
        return std::nullopt;
      }
      return out;
    }
    const auto image = record::Ros2ImageFromCdr(data);
    if (!image) return data.starts_with("{") ? std::optional<std::string>(data) : std::nullopt;
    if (draws && image->encoding == "rgb8" && image->step == 3 * static_cast<uint32_t>(image->width)) {
      // The render with its tick's camera noise applied: the pixels the robot saw.
      const Image render{image->width, image->height, {image->pixels.begin(), image->pixels.end()}};
      Image noisy;
      try {
        camera_noise_->Apply(*draws, render, noisy);
        record::RawImageToJson(image->time, image->frame_id, noisy.width, noisy.height, "rgb8",
                               {reinterpret_cast<const char*>(noisy.rgb.data()), noisy.rgb.size()}, out);
        return out;
      } catch (const std::invalid_argument&) {  // (the render is shown as it is)
      }
    }
    record::RawImageToJson(image->time, image->frame_id, image->width, image->height, image->encoding, image->pixels,
                           out);
    return out;
  }

  /// A /map message as the page's foxglove.LaserScan JSON (recordings keep MBL's bins in CDR,
  /// older ones that JSON already); nothing for a message that is neither.
  std::optional<std::string> ReadMap(const MessageRefs::Ref& ref) const {
    const std::string data = Read(ref);
    if (data.starts_with("{")) return data;
    std::string json;
    try {
      record::MapCdrToJson(data, json);
    } catch (const record::FrameReadError&) {
      return std::nullopt;
    }
    return json;
  }

  /// The camera noise's draws of the frame at `log_time`, when there is a noise model to apply them.
  std::optional<CameraNoiseDraws> DrawsAt(uint64_t log_time) const {
    const MessageRefs::Ref* ref = frames_.AtOrBefore(log_time);
    if (!camera_noise_ || !ref || ref->log_time != log_time) return std::nullopt;
    record::Frame frame;
    try {
      record::FrameFromJson(Read(*ref), "", frame);
    } catch (const record::FrameReadError&) {
      return std::nullopt;
    }
    return frame.camera ? frame.camera->noise : std::nullopt;
  }

  /// The camera and edges of the last frame with a camera at or before `frame`, made again from
  /// its view (a new frame comes every few ticks; none further back than kLookBack is shown).
  void SendRemadeCamera(int64_t frame) {
    static constexpr int64_t kLookBack = 500;
    for (int64_t k = frame; k >= 0 && k > frame - kLookBack; --k) {
      const MessageRefs::Ref& ref = frames_.refs[static_cast<size_t>(k)];
      try {
        record::FrameFromJson(Read(ref), "", camera_frame_);
      } catch (const record::FrameReadError&) {
        return;
      }
      if (!camera_frame_.camera) continue;
      if (k == remade_frame_) return;  // shown already
      try {
        if (!remade_->Remake(camera_frame_)) return;
      } catch (const InputError& e) {
        echo_.Add(std::string("no camera images: ") + e.what());
        remade_.reset();
        return;
      }
      remade_frame_ = k;
      const double t = camera_frame_.time;  // (as the recorder stamps a tick's images)
      const Image& pixels = remade_->Pixels();
      std::string out;
      record::RawImageToJson(t, "camera", pixels.width, pixels.height, "rgb8",
                             {reinterpret_cast<const char*>(pixels.rgb.data()), pixels.rgb.size()}, out);
      Send(channels_.camera, ref.log_time, std::move(out));
      if (const cv::Mat* edges = remade_->Edges()) {
        out.clear();
        record::RawImageToJson(t, "camera", edges->cols, edges->rows, "mono8",
                               {reinterpret_cast<const char*>(edges->data), edges->total()}, out);
        Send(channels_.edges, ref.log_time, std::move(out));
      }
      return;
    }
  }

  void Send(uint32_t channel, uint64_t t, std::string payload) {
    server_.Publish(channel, t, payload);
    mailbox_.Keep(channel, t, std::move(payload));
  }

  std::string Seek(int64_t frame) {
    const int64_t n = static_cast<int64_t>(frames_.refs.size());
    if (frame < 0 || frame >= n) {
      throw std::invalid_argument("no frame " + std::to_string(frame) + " (the recording has " + std::to_string(n) +
                                  ")");
    }
    current_ = frame;
    const MessageRefs::Ref& ref = frames_.refs[static_cast<size_t>(frame)];
    const std::string text = Read(ref);
    Send(channels_.frame, ref.log_time, console::WithWallTime(text, console::WallTimeMs()));
    if (const auto* m = maps_.AtOrBefore(ref.log_time)) {
      if (auto map = ReadMap(*m)) Send(channels_.map, m->log_time, std::move(*map));
    }
    if (const auto* c = cameras_.AtOrBefore(ref.log_time)) {
      if (auto image = ReadImage(cameras_, *c)) Send(channels_.camera, c->log_time, std::move(*image));
    }
    if (const auto* e = edges_.AtOrBefore(ref.log_time)) {
      if (auto image = ReadImage(edges_, *e)) Send(channels_.edges, e->log_time, std::move(*image));
    }
    if (remade_) SendRemadeCamera(frame);
    server_.BroadcastTime(ref.log_time);
    std::ostringstream line;
    line << "frame " << frame << " at t=" << static_cast<double>(ref.log_time) / 1e9 << " s";
    try {
      record::FrameFromJson(text, "", frame_);
      const int chosen = frame_.decision.chosen;
      line << ": "
           << (chosen >= 0 ? "rule #" + std::to_string(chosen) + " " + frame_.action : std::string("no rule chosen"));
    } catch (const record::FrameReadError& e) {
      line << " (" << e.what() << ")";
    }
    dirty_ = true;
    return line.str();
  }

  void BuildTimeline() {
    // Per frame: time, the status letters, the chosen rule and [rule, weight, probability].
    constexpr size_t kPiece = 2000;
    nlohmann::json piece;
    std::vector<std::string> pieces;
    const size_t n = frames_.refs.size();
    for (size_t i = 0; i < n; ++i) {
      if (i % kPiece == 0) {
        if (i) pieces.push_back(piece.dump());
        piece = {{"frames", n},
                 {"offset", i},
                 {"t", nlohmann::json::array()},
                 {"status", nlohmann::json::array()},
                 {"chosen", nlohmann::json::array()},
                 {"weights", nlohmann::json::array()}};
      }
      const MessageRefs::Ref& ref = frames_.refs[i];
      bool ok = true;
      try {
        record::FrameFromJson(reader_.MessageAt(ref.chunk, ref.offset).data, "", frame_);
      } catch (const record::FrameReadError&) {
        ok = false;  // an empty entry: the page shows no decision there
      }
      const Decision& d = frame_.decision;
      piece["t"].push_back(ok ? frame_.time : static_cast<double>(ref.log_time) / 1e9);
      piece["status"].push_back(ok ? record::StatusLetters(d) : std::string());
      piece["chosen"].push_back(ok ? d.chosen : -1);
      piece["weights"].push_back(ok ? record::WeightsJson(d) : nlohmann::json::array());
    }
    if (n) pieces.push_back(piece.dump());
    std::lock_guard lock(timeline_mutex_);
    timeline_ = std::move(pieces);
  }

  void PublishState() {
    dirty_ = false;
    nlohmann::json s = {{"mode", "replay"},
                        {"manual", false},
                        {"paused", false},
                        {"frozen", false},
                        {"recording", false},
                        {"recorded_frames", 0},
                        {"unsaved", false},
                        {"rules_file", metadata_.value("rules", std::string(kRulesAttachment))},
                        {"recording_file", path_},
                        {"run", metadata_},
                        {"monitors", monitors_},
                        {"rules", rules_},
                        {"actions", actions_},
                        {"echo", echo_.Json()},
                        {"frame_count", frames_.refs.size()},
                        {"frame", current_},
                        {"qtable", nullptr},
                        {"wall_time_ms", console::WallTimeMs()}};
    Send(channels_.console, frames_.refs[static_cast<size_t>(current_)].log_time,
         s.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  void Handle(const console::ClientMessage& m) {
    const bool command = HandleCommand(server_, echo_, m, [&](const console::CommandArgs& a) {
      if (a.Name() == "seek") {
        echo_.Add(Seek(a.Int("frame")));
      } else if (a.Name() == "timeline") {
        std::lock_guard lock(timeline_mutex_);
        for (const std::string& piece : timeline_) server_.PublishTo(m.client, channels_.timeline, 0, piece);
        echo_.Add("timeline: " + std::to_string(frames_.refs.size()) + " frames");
      } else {
        throw std::invalid_argument("'" + a.Name() + "' is not available in replay mode (seek, timeline are)");
      }
    });
    dirty_ = dirty_ || command;
  }

  console::FoxgloveServer& server_;
  ConsoleSettings settings_;
  std::string path_;
  mcap::McapReader reader_;
  MessageRefs frames_, maps_, cameras_, edges_;
  std::optional<CameraNoiseModel> camera_noise_;  // for /camera/render
  std::unique_ptr<RecordedCamera> remade_;        // for frames that keep the camera's views
  record::Frame camera_frame_;
  int64_t remade_frame_ = -1;
  std::string render_note_;
  nlohmann::json rules_, monitors_, actions_;
  nlohmann::json metadata_ = nlohmann::json::object();
  console::Channels channels_;
  SessionMailbox mailbox_;
  console::EchoBox echo_;
  std::mutex timeline_mutex_;
  std::vector<std::string> timeline_;
  int64_t current_ = 0;
  bool dirty_ = true;
  record::Frame frame_;  // the frame last read (storage reused)
};

}  // namespace

void RunReplayConsole(console::FoxgloveServer& server, const std::string& recording, const ConsoleSettings& settings,
                      const std::function<bool()>& stop) {
  ReplaySession session(server, recording, settings);
  const StopServer guard{server};  // before the session goes, even on an exception
  session.Run(stop);
}

}  // namespace mbl::app
