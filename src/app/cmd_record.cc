// Commands on recordings (`mbl run --record FILE.mcap` writes them):
//   mbl why FILE (--time S | --frame N) [--json]   the explanation of one tick
//   mbl why FILE --rule INDEX|ACTION [--json]       every span in which a rule was in control
//   mbl path FILE -o FILE.svg                       the path diagram (dissertation Fig. 3.1)
//   mbl replay FILE [--verify]                      re-simulate; --verify compares every frame
//   mbl export FILE -o OUT.mcap [--camera jpeg|raw] a copy with the camera images made again
// Exit 2 on a missing or malformed recording; replay --verify exits 1 on a divergence.
// The answers come from record/query.h; here are the options and the printing.
#include <stdlib.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/record_run.h"
#include "core/file.h"
#include "record/query.h"
#include "record/ros2_image.h"
#include "sim/world_svg.h"

namespace mbl::app {

namespace {

using nlohmann::json;
using record::kFrameTopic;

mcap::McapReader OpenRecording(const std::string& path) {
  mcap::McapReader r = mcap::McapReader::Open(path);
  if (!r.FindChannel(kFrameTopic)) throw InputError({path, 0, 0}, "not an MBL recording (no /frame channel)");
  return r;
}

/// An attachment read by `parse` (record::RulesFromJson, record::MonitorsFromJson).
template <typename T>
std::vector<T> Attached(const mcap::McapReader& r, const char* name, std::vector<T> (*parse)(std::string_view)) {
  const auto a = r.FindAttachment(name);
  if (!a) throw InputError({r.Name(), 0, 0}, std::string("the recording has no ") + name + " attachment");
  try {
    return parse(a->data);
  } catch (const std::invalid_argument& e) {
    throw InputError({r.Name(), 0, 0}, std::string("attachment ") + name + ": " + e.what());
  }
}

/// `digits` decimals, or (general) `digits` significant digits.
std::string Fixed(double v, int digits = 3, bool general = false) {
  char buf[64];
  std::snprintf(buf, sizeof buf, general ? "%.*g" : "%.*f", digits, v);
  return buf;
}

void PrintExplanation(const record::Explanation& e, std::ostream& out) {
  const record::Frame& f = e.frame;
  out << "frame " << f.index << " at t = " << Fixed(f.time, 2) << " s\n";
  const Pose2& p = f.true_pose;
  const Pose2& o = f.odometry;
  out << "  pose: true (" << Fixed(p.x) << ", " << Fixed(p.y) << ") m, " << Fixed(RadToDeg(p.theta), 1)
      << " deg; odometry (" << Fixed(o.x) << ", " << Fixed(o.y) << ") m, " << Fixed(RadToDeg(o.theta), 1) << " deg\n";
  out << "  monitors held:";
  for (const std::string& m : e.monitors_held) out << " " << m;
  out << "\n  scalars:";
  for (const auto& [name, s] : e.scalars) {
    out << " " << name << "="
        << (std::isfinite(s.value) ? Fixed(record::FrameDouble(s.value), 4, true) : std::string("null")) << s.unit;
  }
  out << "\n  applicable rules:\n";
  for (const record::WeighedRule& r : e.applicable) {
    const bool competing = r.status == RuleStatus::kCompeting || r.status == RuleStatus::kChosen;
    out << "    #" << r.index << " " << (r.rule ? r.rule->text : std::string("?")) << "  ["
        << (r.status == RuleStatus::kZeroWeight   ? "zero weight"
            : r.status == RuleStatus::kApplicable ? "applicable"
            : r.status == RuleStatus::kCompeting  ? "competing"
                                                  : "chosen")
        << ", weight " << FormatNumber(r.weight);
    if (competing) out << ", p = " << Fixed(r.probability);
    out << "]\n";
  }
  const Decision& d = f.decision;
  if (const record::WeighedRule* chosen = e.Chosen()) {
    out << "  chosen: #" << chosen->index << " " << f.action << " on level "
        << (d.chosen >= 0 ? std::to_string(d.level) : std::string("null")) << " of " << e.Competing().size()
        << " competing, draw " << Fixed(d.draw, 4) << " x total weight " << FormatNumber(d.total_weight)
        << (f.effect ? "" : "; the action had no effect") << "\n";
  } else {
    out << "  chosen: none (no rule competed; the action continues: -)\n";
  }
  const record::FrameGoal& g = f.interim;
  out << "  interim goal: " << g.kind;
  if (g.kind == "point") out << " (" << Fixed(g.point.x) << ", " << Fixed(g.point.y) << ") m";
  if (g.kind == "heading") out << " " << Fixed(RadToDeg(g.heading), 1) << " deg";
  if (g.kind != "none") out << " set by " << g.action << " at t = " << Fixed(g.set_time, 2) << " s";
  const Command& c = f.command;
  out << "\n  command: v = " << Fixed(c.v) << " m/s, omega = " << Fixed(RadToDeg(c.omega), 1) << " deg/s";
  if (c.camera_pan) out << ", camera pan " << Fixed(RadToDeg(*c.camera_pan), 1) << " deg";
  out << "\n  goal-module: " << (f.module.empty() ? "" : f.module + ", ") << f.status;
  if (!f.reason.empty() && f.reason != "none") out << " (" << f.reason << ")";
  out << "\n";
  for (const bool previous : {true, false}) {
    const std::optional<record::DecisionAt>& n = previous ? e.previous_decision : e.next_decision;
    out << "  " << (previous ? "previous" : "next") << " decision: ";
    if (!n) {
      out << "none\n";
    } else {
      out << "frame " << n->frame << " at t = " << Fixed(n->time, 2) << " s: #" << n->rule << " "
          << n->action.value_or("?") << "\n";
    }
  }
}

void WhyRule(const mcap::McapReader& r, const std::vector<record::RecordedRule>& rules, const std::string& rule,
             bool as_json) {
  // Which rules: an index, or every rule with that action.
  std::vector<bool> wanted(rules.size(), false);
  int index = -1;
  const auto [p, ec] = std::from_chars(rule.data(), rule.data() + rule.size(), index);
  if (ec == std::errc() && p == rule.data() + rule.size()) {
    if (index < 0 || index >= static_cast<int>(rules.size())) {
      throw InputError({"--rule", 0, 0},
                       "rule index " + rule + " is out of range (0.." + std::to_string(rules.size() - 1) + ")");
    }
    wanted[index] = true;
  } else {
    for (size_t i = 0; i < rules.size(); ++i) wanted[i] = rules[i].action == rule;
    if (std::find(wanted.begin(), wanted.end(), true) == wanted.end()) {
      throw InputError({"--rule", 0, 0}, "no rule has the action '" + rule + "'");
    }
  }
  const std::vector<record::RuleSpan> spans = record::RuleSpans(r, rules, wanted);
  if (as_json) {
    std::cout << record::RuleSpansToJson(spans, rules).dump(2) << "\n";
    return;
  }
  double total = 0;
  for (const record::RuleSpan& s : spans) {
    total += s.end - s.start;
    std::cout << Fixed(s.start, 2) << " - " << Fixed(s.end, 2) << " s  #" << s.rule << " " << rules[s.rule].text
              << "  (frames " << s.first_frame << "-" << s.last_frame << ")\n";
  }
  std::cout << spans.size() << " spans, " << Fixed(total, 2) << " s in control\n";
}

void Why(const std::string& file, std::optional<double> time, std::optional<int64_t> frame, const std::string& rule,
         bool as_json) {
  const mcap::McapReader r = OpenRecording(file);
  const auto rules = Attached(r, kRulesJsonAttachment, record::RulesFromJson);
  if (!rule.empty()) {
    WhyRule(r, rules, rule, as_json);
    return;
  }
  record::FrameIndex index(r);
  std::optional<record::FrameIndex::Ref> ref;
  if (time) {
    if (!(*time >= 0)) throw InputError({"--time", 0, 0}, "expected a time >= 0 s");
    ref = index.AtTime(record::LogTime(*time));
  } else {
    if (*frame < 0) throw InputError({"--frame", 0, 0}, "expected a frame number >= 0");
    ref = index.AtNumber(static_cast<uint64_t>(*frame));
    if (!ref) {
      throw InputError({file, 0, 0},
                       "has no frame " + std::to_string(*frame) + " (it has " + std::to_string(index.Count()) + ")");
    }
  }
  if (!ref) throw InputError({file, 0, 0}, "has no frames");
  const record::Explanation e =
      record::Explain(index, *ref, rules, Attached(r, kMonitorsJsonAttachment, record::MonitorsFromJson));
  if (as_json) {
    json j = record::ExplanationToJson(e);
    if (r.Truncated()) j["truncated_recording"] = r.TruncationNote().empty() ? "no footer" : r.TruncationNote();
    std::cout << j.dump(2) << "\n";
  } else {
    PrintExplanation(e, std::cout);
  }
}

// --- mbl path ------------------------------------------------------------------------------------

void Path(const std::string& file, const std::string& svg_path) {
  const mcap::McapReader r = OpenRecording(file);
  const WorldModel world = LoadRecordedWorld(r);
  const record::RecordedPath path = record::ExtractPath(r);
  std::string overlay;
  for (const record::RecordedPath::Piece& piece : path.pieces) {
    // The thread's colours: light blue where an area of interest was visible, tea where not.
    overlay += std::string("<polyline fill='none' stroke='") + (piece.interest ? "#5fb7e5" : "#c8a165") +
               "' stroke-width='0.025' stroke-linejoin='round' points='";
    for (const Vec2& p : piece.points) overlay += Fixed(p.x) + "," + Fixed(p.y) + " ";
    overlay += "'/>\n";
  }
  for (const record::RecordedPath::Rotation& turn : path.rotations) {
    const double radius = 0.03 + 0.04 * std::abs(turn.turned) / kPi;  // grows with the amount of rotation
    overlay += "<circle cx='" + Fixed(turn.at.x) + "' cy='" + Fixed(turn.at.y) + "' r='" + Fixed(radius) +
               "' fill='none' stroke='" + (turn.turned > 0 ? "#2e8b57" : "#b22222") + "' stroke-width='0.012'/>\n";
  }
  for (const std::vector<Vec2>& track : path.objects) {
    if (track.size() < 2) continue;  // (it did not move)
    overlay += "<polyline fill='none' stroke='#4169e1' stroke-width='0.015' stroke-dasharray='0.04 0.02' points='";
    for (const Vec2& p : track) overlay += Fixed(p.x) + "," + Fixed(p.y) + " ";
    overlay += "'/>\n";
  }
  SvgOptions options;
  options.overlay = overlay;
  WriteFileAtomically(svg_path, WorldToSvg(world, options), "SVG");
}

// --- mbl export ----------------------------------------------------------------------------------

/// A copy of a recording whose frames keep the camera's views, with the camera images and edges
/// made again (RecordedCamera) on /camera and /edges at their frames' times, for viewers that
/// show images (Foxglove). Everything else is copied as it is, so the copy replays and verifies
/// as the original does. Written to a temporary file renamed at the end: an error loses nothing.
void Export(const std::string& file, const std::string& out_path, const std::string& camera, int quality) {
  const mcap::McapReader r = OpenRecording(file);
  for (const std::string_view topic : {record::kCameraTopic, record::kCameraRenderTopic}) {
    const mcap::Channel* c = r.FindChannel(topic);
    uint64_t messages = 0;
    for (size_t k = 0; c && k < r.Chunks().size(); ++k) messages += r.MessageCountIn(k, c->id);
    if (messages > 0) {
      throw InputError({file, 0, 0}, "the recording keeps its camera images already (on " + std::string(topic) +
                                         "): there is nothing to export");
    }
  }
  const std::unique_ptr<RecordedCamera> remade = RecordedCamera::Open(r);
  if (!remade) throw InputError({file, 0, 0}, "the recorded robot has no camera: there is nothing to export");
  const std::string part = out_path + ".part";
  // Whatever stops the copy (a bad frame, a full disk), the .part file goes with it.
  struct RemovePart {
    const std::string& path;
    bool keep = false;
    ~RemovePart() {
      std::error_code ec;
      if (!keep) std::filesystem::remove(path, ec);
    }
  } remove_part{part};
  {
    mcap::WriterOptions options;
    options.library = "mbl";
    mcap::McapWriter w(part, options);
    for (const mcap::Attachment& a : r.Attachments())
      w.AddAttachment(a.name, a.media_type, a.data, a.log_time, a.create_time);
    for (const mcap::Metadata& m : r.AllMetadata()) w.AddMetadata(m.name, m.metadata);
    std::map<uint16_t, uint16_t> schemas, channels;  // the recording's id -> the copy's
    for (const auto& [id, schema] : r.Schemas()) schemas[id] = w.AddSchema(schema.name, schema.encoding, schema.data);
    uint16_t map_from = 0, map_to = 0;  // a CDR /map becomes foxglove.LaserScan JSON, which viewers draw
    for (const auto& [id, channel] : r.Channels()) {
      if (channel.topic == record::kCameraTopic || channel.topic == record::kCameraRenderTopic ||
          channel.topic == record::kEdgesTopic)
        continue;  // (empty: replaced below)
      if (channel.topic == record::kMapTopic && channel.message_encoding == "cdr") {
        map_from = id;
        map_to = w.AddChannel(channel.topic, "json",
                              w.AddSchema("foxglove.LaserScan", "jsonschema", record::LaserScanJsonSchema()));
        continue;
      }
      const uint16_t schema = channel.schema_id ? schemas.at(channel.schema_id) : 0;
      channels[id] = w.AddChannel(channel.topic, channel.message_encoding, schema, channel.metadata);
    }
    const bool jpeg = camera == "jpeg";
    const uint16_t image_schema =
        w.AddSchema(std::string(record::kRos2ImageSchemaName), "ros2msg", std::string(record::Ros2ImageSchema()));
    const uint16_t camera_schema = jpeg ? w.AddSchema(std::string(record::kRos2CompressedImageSchemaName), "ros2msg",
                                                      std::string(record::Ros2CompressedImageSchema()))
                                        : image_schema;
    // Images in chunks of their own, as the recorder writes them.
    const uint16_t camera_channel = w.AddChannel(std::string(record::kCameraTopic), "cdr", camera_schema, {}, 1);
    const uint16_t edges_channel = w.AddChannel(std::string(record::kEdgesTopic), "cdr", image_schema, {}, 1);
    const uint16_t frame_id = r.FindChannel(kFrameTopic)->id;
    record::Frame frame;
    std::string head, encoded;
    uint64_t index = 0;
    std::string map_json;
    r.AllMessages([&](const mcap::Message& m) {
      if (map_to && m.channel_id == map_from) {
        try {
          record::MapCdrToJson(m.data, map_json);
        } catch (const record::FrameReadError& e) {
          throw InputError({file + " (/map at t = " + Fixed(static_cast<double>(m.log_time) / 1e9, 3) + " s)", 0, 0},
                           e.what());
        }
        w.Write(map_to, m.log_time, map_json, m.publish_time);
        return true;
      }
      const auto to = channels.find(m.channel_id);
      if (to == channels.end()) return true;
      w.Write(to->second, m.log_time, m.data, m.publish_time);
      if (m.channel_id != frame_id) return true;
      try {
        record::FrameFromJson(m.data, "", frame);
      } catch (const record::FrameReadError& e) {
        throw InputError(
            {file + " (frame " + std::to_string(index) + (e.field().empty() ? "" : ", " + e.field()) + ")", 0, 0},
            e.what());
      }
      ++index;
      if (!remade->Remake(frame)) return true;
      const Image& p = remade->Pixels();
      // At the frame's log time, as the recorder writes a tick's images.
      const double t = static_cast<double>(m.log_time) / 1e9;
      if (jpeg) {
        record::WriteJpegMessage(w, camera_channel, t, p.width, p.height, 3, 3 * static_cast<size_t>(p.width),
                                 p.rgb.data(), quality, head, encoded);
      } else {
        record::WriteImageMessage(w, camera_channel, t, p.width, p.height, 3, p.rgb.data(), head);
      }
      if (const cv::Mat* e = remade->Edges())
        record::WriteImageMessage(w, edges_channel, t, e->cols, e->rows, 1, e->data, head);
      return true;
    });
    w.Close();
  }
  std::error_code ec;
  std::filesystem::rename(part, out_path, ec);
  if (ec) throw InputError({out_path, 0, 0}, "cannot write: " + ec.message());
  remove_part.keep = true;
  std::cout << "exported " << file << " to " << out_path << " with the camera images (" << camera << ") and edges\n";
}

// --- mbl replay ----------------------------------------------------------------------------------

/// The recorded /frame, /map and /camera/render messages in order, a chunk at a time. A tick's
/// /map message may open the next chunk, and images are in chunks of their own, so each topic
/// queues separately.
class RecordedFrames {
 public:
  explicit RecordedFrames(const mcap::McapReader& r)
      : r_(r),
        frame_(r.FindChannel(kFrameTopic)->id),
        map_(Id(r, record::kMapTopic)),
        render_(Id(r, record::kCameraRenderTopic)) {}
  /// The next recorded frame, its map message and its camera render's message ("" when none was
  /// recorded at that tick: both come at the camera rate); false at the end.
  bool Next(std::string& frame, std::string& map, std::string& render) {
    const auto behind = [&](int channel, const Queue& q) {
      return channel >= 0 && (q.empty() || q.back().first < frames_.front().first);
    };
    while ((frames_.empty() || behind(map_, maps_) || behind(render_, renders_)) && chunk_ < r_.Chunks().size()) {
      r_.ChunkMessages(chunk_++, [&](const mcap::Message& m) {
        if (m.channel_id == frame_) frames_.emplace_back(m.log_time, m.data);
        if (m.channel_id == map_) maps_.emplace_back(m.log_time, m.data);
        if (m.channel_id == render_) renders_.emplace_back(m.log_time, m.data);
        return true;
      });
    }
    if (frames_.empty()) return false;
    const uint64_t t = frames_.front().first;
    frame = std::move(frames_.front().second);
    frames_.pop_front();
    Take(maps_, t, map);
    Take(renders_, t, render);
    return true;
  }
  bool HasRenders() const { return render_ >= 0; }

 private:
  using Queue = std::deque<std::pair<uint64_t, std::string>>;  // log time, message
  static int Id(const mcap::McapReader& r, std::string_view topic) {
    const mcap::Channel* c = r.FindChannel(topic);
    return c ? c->id : -1;
  }
  static void Take(Queue& q, uint64_t t, std::string& out) {
    while (!q.empty() && q.front().first < t) q.pop_front();
    out.clear();
    if (!q.empty() && q.front().first == t) {
      out = std::move(q.front().second);
      q.pop_front();
    }
  }
  const mcap::McapReader& r_;
  int frame_, map_, render_;
  size_t chunk_ = 0;
  Queue frames_, maps_, renders_;
};

struct StopReplay {};

/// A CDR /map message as MapToJson's text (for the differences), "" when it is none.
std::string MapAsJson(std::string_view cdr) {
  std::string out;
  try {
    record::MapCdrToJson(cdr, out);
  } catch (const record::FrameReadError&) {
    return "";
  }
  return out;
}

/// The first differences between two JSON texts, as "path: recorded -> replayed".
std::string Differences(const std::string& recorded, const std::string& replayed) {
  try {
    const json a = json::parse(recorded), b = json::parse(replayed);
    std::string out;
    int n = 0;
    for (const json& op : json::diff(a, b)) {
      if (n++ == 5) break;
      const std::string path = op["path"];
      out += "    " + path + ": ";
      const json::json_pointer ptr(path);
      out += (a.contains(ptr) ? a.at(ptr).dump() : "(none)") + " -> " +
             (b.contains(ptr) ? b.at(ptr).dump() : "(none)") + "\n";
    }
    return out;
  } catch (const json::exception&) {
    return "    (not comparable as JSON)\n";
  }
}

void Replay(const std::string& file, bool verify, bool as_json) {
  const mcap::McapReader r = OpenRecording(file);
  char dir_template[] = "/tmp/mbl-replay-XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (!dir) throw InputError({"/tmp", 0, 0}, "cannot create a temporary directory");
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{dir};
  RecordedRun run = LoadRecordedRun(r, dir);
  run.options.progress = false;
  RecordedFrames recorded(r);
  const mcap::Channel* map_channel = r.FindChannel(record::kMapTopic);
  const bool map_cdr = map_channel && map_channel->message_encoding == "cdr";  // (JSON in older recordings)
  std::string mine, mine_map, theirs, theirs_map, theirs_render;
  uint64_t index = 0, matched = 0;
  bool ended = false;  // the recording ran out of frames (a truncated file)
  std::string divergence;
  json divergence_json = nullptr;
  const auto observe = [&](const record::Frame& frame) {
    if (!recorded.Next(theirs, theirs_map, theirs_render)) {
      ended = true;
      throw StopReplay{};
    }
    record::FrameToJson(frame, mine);
    if (map_cdr) {
      record::MapToCdr(frame, mine_map);
    } else {
      record::MapToJson(frame, mine_map);
    }
    const std::string where = "frame " + std::to_string(index) + " at t = " + Fixed(frame.time, 2) + " s differs (";
    if (mine != theirs || (!theirs_map.empty() && mine_map != theirs_map)) {
      const bool in_frame = mine != theirs;
      divergence = where + (in_frame ? "/frame" : "/map") + "):\n" +
                   (in_frame  ? Differences(theirs, mine)
                    : map_cdr ? Differences(MapAsJson(theirs_map), MapAsJson(mine_map))
                              : Differences(theirs_map, mine_map));
      divergence_json = {{"frame", index}, {"t", frame.time}, {"topic", in_frame ? "/frame" : "/map"}};
      throw StopReplay{};
    }
    // The camera render, pixel for pixel, where the recording keeps renders.
    if (recorded.HasRenders() && frame.camera && frame.camera_render) {
      const Image& mine_render = *frame.camera_render;
      const auto image = record::Ros2ImageFromCdr(theirs_render);
      const std::string_view pixels(reinterpret_cast<const char*>(mine_render.rgb.data()), mine_render.rgb.size());
      if (!image || image->width != mine_render.width || image->height != mine_render.height ||
          image->pixels != pixels) {
        size_t differ = 0;
        if (image && image->pixels.size() == pixels.size()) {
          for (size_t i = 0; i < pixels.size(); ++i) differ += image->pixels[i] != pixels[i];
        }
        divergence =
            where + std::string(record::kCameraRenderTopic) + "):\n    " +
            (theirs_render.empty() ? std::string("no render recorded at this tick")
             : !image              ? std::string("the recorded render is no Image")
             : differ ? std::to_string(differ) + " of " + std::to_string(pixels.size()) + " bytes of the pixels differ"
                      : std::string("the image sizes differ")) +
            "\n";
        divergence_json = {{"frame", index}, {"t", frame.time}, {"topic", record::kCameraRenderTopic}};
        throw StopReplay{};
      }
    }
    ++matched;
    ++index;
  };
  RunResult result;
  try {
    std::vector<FrameObserver> observers;
    if (verify) observers.push_back(observe);
    result = RunScene(run.world, run.options, observers);
  } catch (const StopReplay&) {}
  if (verify && divergence.empty() && !ended) {
    std::string extra, extra_map, extra_render;
    if (recorded.Next(extra, extra_map, extra_render)) {
      divergence = "the replay ended after " + std::to_string(matched) + " frames, the recording goes on";
      divergence_json = {{"frame", matched}, {"topic", "/frame"}};
    }
  }
  if (as_json) {
    json j = {{"frames_matched", matched},
              {"verified", verify && divergence.empty()},
              {"divergence", divergence_json},
              {"truncated_recording", r.Truncated()}};
    std::cout << j.dump(2) << "\n";
  } else if (!verify) {
    std::cout << StatusName(result.status) << " after " << result.sim_time << " s simulated, " << result.decisions
              << " decisions\n";
  } else if (divergence.empty()) {
    std::cout << "replay: all " << matched << " frames match the recording bit for bit"
              << (recorded.HasRenders() ? ", and their camera renders pixel for pixel" : "")
              << (r.Truncated() ? " (the recording was cut off; its complete frames were compared)" : "") << "\n";
  } else {
    std::cout << "replay: " << matched << " frames match; first divergence: " << divergence;
    if (divergence.back() != '\n') std::cout << "\n";
  }
  ExitCode() = verify && !divergence.empty() ? 1 : 0;
}

}  // namespace

void AddWhyCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("why", "Explain a recorded decision: monitors, rules, draw, interim goal, command");
  auto file = std::make_shared<std::string>();
  auto time = std::make_shared<double>(-1);
  auto frame = std::make_shared<int64_t>(-1);
  auto rule = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("FILE", *file, "Recording (.mcap) from mbl run --record")->required();
  auto* t = cmd->add_option("--time", *time, "Simulated time in s (the last frame at or before it)");
  auto* f = cmd->add_option("--frame", *frame, "Frame (control tick) number, 0 first");
  auto* ru = cmd->add_option("--rule", *rule, "Every time span in which this rule (index or action) was in control");
  t->excludes(f);
  ru->excludes(t)->excludes(f);
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([=] {
    if (t->count() == 0 && f->count() == 0 && ru->count() == 0) {
      throw InputError({"<command line>", 0, 0}, "mbl why needs --time S, --frame N or --rule INDEX|ACTION");
    }
    Why(*file, t->count() ? std::optional<double>(*time) : std::nullopt,
        f->count() ? std::optional<int64_t>(*frame) : std::nullopt, *rule, *as_json);
  });
}

void AddPathCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "path", "Draw a recorded run's path: rotations, thread colours, walls, start and goal, pushed objects");
  auto file = std::make_shared<std::string>();
  auto svg = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "Recording (.mcap)")->required();
  cmd->add_option("-o,--output", *svg, "SVG file to write")->required();
  cmd->callback([=] { Path(*file, *svg); });
}

void AddExportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("export",
                                 "Copy a recording with the camera images and edges made again from its frames' "
                                 "views, for viewers that show images (Foxglove)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto camera = std::make_shared<std::string>("jpeg");
  auto quality = std::make_shared<int>(90);
  cmd->add_option("FILE", *file, "Recording (.mcap) that keeps the camera's views (mbl run --record)")->required();
  cmd->add_option("-o,--output", *out, "MCAP file to write")->required();
  cmd->add_option("--camera", *camera, "jpeg (CompressedImage) | raw (Image, exact)")
      ->check(CLI::IsMember({"jpeg", "raw"}))
      ->default_str("jpeg");
  cmd->add_option("--quality", *quality, "JPEG quality")->check(CLI::Range(1, 100))->default_str("90");
  cmd->callback([=] { Export(*file, *out, *camera, *quality); });
}

void AddReplayCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("replay", "Re-simulate a recorded run from its attachments and seed");
  auto file = std::make_shared<std::string>();
  auto verify = std::make_shared<bool>(false);
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("FILE", *file, "Recording (.mcap)")->required();
  cmd->add_flag("--verify", *verify,
                "Compare every frame with the recording bit for bit (exit 1 at the first divergence)");
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([=] { Replay(*file, *verify, *as_json); });
}

}  // namespace mbl::app
