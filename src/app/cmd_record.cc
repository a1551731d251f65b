// Commands on recordings (`mbl run --record FILE.mcap` writes them):
//   mbl why FILE (--time S | --frame N) [--json]   the explanation of one tick
//   mbl why FILE --rule INDEX|ACTION [--json]       every span in which a rule was in control
//   mbl path FILE -o FILE.svg                       the path diagram (dissertation Fig. 3.1)
//   mbl replay FILE [--verify]                      re-simulate; --verify compares every frame
// Exit 2 on a missing or malformed recording; replay --verify exits 1 on a divergence.
#include <stdlib.h>
#include <unistd.h>

#include <charconv>
#include <deque>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/record_run.h"
#include "core/file.h"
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

// Fast field reads from a /frame message without a full parse (the text is ours and fixed in
// shape: see record::FrameToJson).
double NumberAfter(std::string_view text, std::string_view key, size_t from = 0) {
  const size_t at = text.find(key, from);
  if (at == std::string_view::npos) return NAN;
  const char* p = text.data() + at + key.size();
  double v = NAN;
  std::from_chars(p, text.data() + text.size(), v);
  return v;
}

int ChosenOf(std::string_view frame) {
  const double c = NumberAfter(frame, "\"chosen\":");
  return std::isnan(c) ? -1 : static_cast<int>(c);
}

/// /frame messages by position, through the chunk and message indexes.
class FrameIndex {
 public:
  explicit FrameIndex(const mcap::McapReader& r) : r_(r), channel_(r.FindChannel(kFrameTopic)->id) {}

  struct Ref {
    size_t chunk = 0;
    size_t entry = 0;
  };

  const std::vector<mcap::IndexEntry>& Entries(size_t chunk) {
    auto it = entries_.find(chunk);
    if (it == entries_.end()) it = entries_.emplace(chunk, r_.MessageIndex(chunk, channel_)).first;
    return it->second;
  }
  size_t Chunks() const { return r_.Chunks().size(); }

  /// The last frame at or before `log_time` (the first frame when it is earlier than all).
  std::optional<Ref> AtTime(uint64_t log_time) {
    const auto& chunks = r_.Chunks();
    // Chunks are in file order, which is time order for our recordings: binary search.
    size_t lo = 0, hi = chunks.size();
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      if (chunks[mid].message_start_time <= log_time) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    for (size_t c = lo; c-- > 0;) {
      const auto& e = Entries(c);
      for (size_t i = e.size(); i-- > 0;) {
        if (e[i].log_time <= log_time) return Ref{c, i};
      }
    }
    return First();
  }
  /// Frame number `n` (0 first), counted from the message indexes without decompressing.
  std::optional<Ref> AtNumber(uint64_t n) {
    uint64_t before = 0;
    for (size_t c = 0; c < Chunks(); ++c) {
      const uint64_t count = r_.MessageCountIn(c, channel_);
      if (n < before + count) return Ref{c, static_cast<size_t>(n - before)};
      before += count;
    }
    return std::nullopt;
  }
  std::optional<Ref> First() {
    for (size_t c = 0; c < Chunks(); ++c) {
      if (!Entries(c).empty()) return Ref{c, 0};
    }
    return std::nullopt;
  }
  std::optional<Ref> Next(Ref ref) {
    if (ref.entry + 1 < Entries(ref.chunk).size()) return Ref{ref.chunk, ref.entry + 1};
    for (size_t c = ref.chunk + 1; c < Chunks(); ++c) {
      if (!Entries(c).empty()) return Ref{c, 0};
    }
    return std::nullopt;
  }
  std::optional<Ref> Previous(Ref ref) {
    if (ref.entry > 0) return Ref{ref.chunk, ref.entry - 1};
    for (size_t c = ref.chunk; c-- > 0;) {
      if (!Entries(c).empty()) return Ref{c, Entries(c).size() - 1};
    }
    return std::nullopt;
  }
  std::string Text(Ref ref) { return std::string(r_.MessageAt(ref.chunk, Entries(ref.chunk)[ref.entry].offset).data); }

 private:
  const mcap::McapReader& r_;
  uint16_t channel_;
  std::map<size_t, std::vector<mcap::IndexEntry>> entries_;
};

json AttachedJson(const mcap::McapReader& r, const char* name) {
  const auto a = r.FindAttachment(name);
  if (!a) throw InputError({r.Name(), 0, 0}, std::string("the recording has no ") + name + " attachment");
  try {
    return json::parse(a->data);
  } catch (const json::exception& e) {
    throw InputError({r.Name(), 0, 0}, std::string("attachment ") + name + " is not valid JSON: " + e.what());
  }
}

json ParseFrame(const std::string& text, const std::string& file) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError({file, 0, 0}, std::string("a /frame message is not valid JSON: ") + e.what());
  }
}

// The nearest frame before / after `ref` on which a rule was chosen (searching at most `limit` frames).
json NeighbourDecision(FrameIndex& index, FrameIndex::Ref ref, bool forward, const json& rules, int limit = 50000) {
  std::optional<FrameIndex::Ref> at = ref;
  for (int i = 0; i < limit; ++i) {
    at = forward ? index.Next(*at) : index.Previous(*at);
    if (!at) return nullptr;
    const std::string text = index.Text(*at);
    const int chosen = ChosenOf(text);
    // "-" rules continue the running action: not a decision (as RunResult::decisions counts).
    if (chosen < 0 || (chosen < static_cast<int>(rules.size()) && rules[chosen]["action"] == "-")) continue;
    json out = {{"frame", static_cast<int64_t>(NumberAfter(text, "\"frame\":"))}, {"t", NumberAfter(text, "\"t\":")},
                {"rule", chosen}};
    if (chosen < static_cast<int>(rules.size())) out["action"] = rules[chosen]["action"];
    return out;
  }
  return nullptr;
}

json Explain(const json& f, const json& rules, const json& monitors) {
  json held = json::array();
  json scalars = json::object();
  const std::string bools = f["bools"].is_string() ? f["bools"].get<std::string>() : std::string();
  for (const json& m : monitors) {
    const int slot = m["slot"];
    if (m["kind"] == "bool") {
      if (slot >= 0 && static_cast<size_t>(slot) < bools.size() && bools[slot] == '1') held.push_back(m["name"]);
    } else if (static_cast<size_t>(slot) < f["scalars"].size()) {
      scalars[m["name"].get<std::string>()] = {{"value", f["scalars"][slot]}, {"unit", m["unit"]}};
    }
  }
  const json& d = f["decision"];
  const std::string status = d["status"];
  json applicable = json::array(), competing = json::array(), chosen = nullptr;
  for (const json& w : d["weights"]) {
    const int r = w[0];
    const char s = r < static_cast<int>(status.size()) ? status[r] : '?';
    json rule = {{"index", r}, {"weight", w[1]}, {"probability", w[2]}};
    if (r < static_cast<int>(rules.size())) {
      rule["action"] = rules[r]["action"];
      rule["level"] = rules[r]["level"];
      rule["text"] = rules[r]["text"];
    }
    rule["status"] = s == 'z' ? "zero weight" : s == 'a' ? "applicable" : s == 'c' ? "competing" : "chosen";
    applicable.push_back(rule);
    if (s == 'c' || s == 'C') competing.push_back(rule);
    if (s == 'C') chosen = rule;
  }
  return {{"frame", f["frame"]},
          {"t", f["t"]},
          {"true_pose", f["true_pose"]},
          {"odometry", f["odometry"]},
          {"monitors_held", held},
          {"scalars", scalars},
          {"applicable", applicable},
          {"competing", competing},
          {"level", d["level"]},
          {"draw", d["draw"]},
          {"total_weight", d["total_weight"]},
          {"chosen", chosen},
          {"action", d["action"]},
          {"interim_goal", f["interim"]},
          {"command", f["command"]},
          {"goal_seen", f["goal"]},
          {"status", f["status"]},
          {"reason", f["reason"]}};
}

/// `digits` decimals, or (general) `digits` significant digits.
std::string Fixed(double v, int digits = 3, bool general = false) {
  char buf[64];
  std::snprintf(buf, sizeof buf, general ? "%.*g" : "%.*f", digits, v);
  return buf;
}

double Num(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

void PrintExplanation(const json& e, std::ostream& out) {
  out << "frame " << e["frame"] << " at t = " << Fixed(e["t"], 2) << " s\n";
  const json& p = e["true_pose"];
  const json& o = e["odometry"];
  out << "  pose: true (" << Fixed(p[0]) << ", " << Fixed(p[1]) << ") m, " << Fixed(RadToDeg(Num(p[2])), 1)
      << " deg; odometry (" << Fixed(o[0]) << ", " << Fixed(o[1]) << ") m, " << Fixed(RadToDeg(Num(o[2])), 1) << " deg\n";
  out << "  monitors held:";
  for (const json& m : e["monitors_held"]) out << " " << m.get<std::string>();
  out << "\n  scalars:";
  for (const auto& [name, v] : e["scalars"].items()) {
    out << " " << name << "=" << (v["value"].is_null() ? std::string("null") : Fixed(v["value"].get<double>(), 4, true))
        << v["unit"].get<std::string>();
  }
  out << "\n  applicable rules:\n";
  for (const json& r : e["applicable"]) {
    out << "    #" << r["index"] << " " << r.value("text", r.value("action", std::string("?"))) << "  [" << r["status"].get<std::string>()
        << ", weight " << FormatNumber(Num(r["weight"]));
    if (r["status"] == "competing" || r["status"] == "chosen") out << ", p = " << Fixed(Num(r["probability"]));
    out << "]\n";
  }
  if (e["chosen"].is_null()) {
    out << "  chosen: none (no rule competed; the action continues: -)\n";
  } else {
    out << "  chosen: #" << e["chosen"]["index"] << " " << e["action"].get<std::string>() << " on level " << e["level"]
        << " of " << e["competing"].size() << " competing, draw " << Fixed(Num(e["draw"]), 4) << " x total weight "
        << FormatNumber(Num(e["total_weight"])) << "\n";
  }
  const json& g = e["interim_goal"];
  out << "  interim goal: " << g["kind"].get<std::string>();
  if (g["kind"] == "point") out << " (" << Fixed(Num(g["point"][0])) << ", " << Fixed(Num(g["point"][1])) << ") m";
  if (g["kind"] == "heading") out << " " << Fixed(RadToDeg(Num(g["heading"])), 1) << " deg";
  if (g["kind"] != "none") out << " set by " << g["action"].get<std::string>() << " at t = " << Fixed(Num(g["set_time"]), 2) << " s";
  const json& c = e["command"];
  out << "\n  command: v = " << Fixed(Num(c["v"])) << " m/s, omega = " << Fixed(RadToDeg(Num(c["omega"])), 1) << " deg/s";
  if (!c["camera_pan"].is_null()) out << ", camera pan " << Fixed(RadToDeg(Num(c["camera_pan"])), 1) << " deg";
  out << "\n  goal-module: " << e["status"].get<std::string>();
  const std::string reason = e["reason"];
  if (!reason.empty() && reason != "none") out << " (" << reason << ")";
  out << "\n";
  for (const char* which : {"previous_decision", "next_decision"}) {
    const json& n = e[which];
    out << "  " << (which[0] == 'p' ? "previous" : "next") << " decision: ";
    if (n.is_null()) {
      out << "none\n";
    } else {
      out << "frame " << n["frame"] << " at t = " << Fixed(Num(n["t"]), 2) << " s: #" << n["rule"] << " "
          << n.value("action", std::string("?")) << "\n";
    }
  }
}

struct RuleSpan {
  int rule = -1;
  int64_t first_frame = 0, last_frame = 0;
  double start = 0, end = 0;  // s
};

void Why(const std::string& file, std::optional<double> time, std::optional<int64_t> frame, const std::string& rule,
         bool as_json) {
  const mcap::McapReader r = OpenRecording(file);
  const json rules = AttachedJson(r, kRulesJsonAttachment);
  if (!rule.empty()) {
    // Which rules: an index, or every rule with that action.
    std::vector<bool> wanted(rules.size(), false);
    int index = -1;
    const auto [p, ec] = std::from_chars(rule.data(), rule.data() + rule.size(), index);
    if (ec == std::errc() && p == rule.data() + rule.size()) {
      if (index < 0 || index >= static_cast<int>(rules.size())) {
        throw InputError({"--rule", 0, 0}, "rule index " + rule + " is out of range (0.." + std::to_string(rules.size() - 1) + ")");
      }
      wanted[index] = true;
    } else {
      for (size_t i = 0; i < rules.size(); ++i) wanted[i] = rules[i]["action"] == rule;
      if (std::find(wanted.begin(), wanted.end(), true) == wanted.end()) {
        throw InputError({"--rule", 0, 0}, "no rule has the action '" + rule + "'");
      }
    }
    // A rule is in control from the tick it is chosen until another rule is chosen. "-" rules
    // (and ticks where no rule competed) continue the running action, so they leave it in
    // control; asked about a "-" rule, the spans are its runs of consecutive ticks.
    std::vector<RuleSpan> spans;
    RuleSpan open, dash;
    auto is_dash = [&](int rule_index) {
      return rule_index >= 0 && rule_index < static_cast<int>(rules.size()) && rules[rule_index]["action"] == "-";
    };
    auto keep = [&](const RuleSpan& span) {
      if (span.rule >= 0 && span.rule < static_cast<int>(wanted.size()) && wanted[span.rule]) spans.push_back(span);
    };
    r.AllMessages(
        [&](const mcap::Message& m) {
          const int chosen = ChosenOf(m.data);
          const double t_now = NumberAfter(m.data, "\"t\":");
          const auto frame_now = static_cast<int64_t>(NumberAfter(m.data, "\"frame\":"));
          if (is_dash(chosen)) {
            if (chosen != dash.rule) {
              keep(dash);
              dash = {chosen, frame_now, frame_now, t_now, t_now};
            }
            dash.last_frame = frame_now;
            dash.end = t_now;
          } else if (dash.rule >= 0) {
            keep(dash);
            dash = {};
          }
          if (chosen >= 0 && !is_dash(chosen) && chosen != open.rule) {
            keep(open);
            open = {chosen, frame_now, frame_now, t_now, t_now};
          }
          open.last_frame = frame_now;
          open.end = t_now;
          return true;
        },
        r.FindChannel(kFrameTopic)->id);
    keep(open);
    keep(dash);
    std::sort(spans.begin(), spans.end(), [](const RuleSpan& a, const RuleSpan& b) { return a.first_frame < b.first_frame; });
    double total = 0;
    json out = json::array();
    for (const RuleSpan& s : spans) {
      total += s.end - s.start;
      out.push_back({{"rule", s.rule}, {"action", rules[s.rule]["action"]}, {"start_s", s.start}, {"end_s", s.end},
                     {"first_frame", s.first_frame}, {"last_frame", s.last_frame}});
    }
    if (as_json) {
      std::cout << json({{"spans", out}, {"total_s", total}}).dump(2) << "\n";
      return;
    }
    for (const RuleSpan& s : spans) {
      std::cout << Fixed(s.start, 2) << " - " << Fixed(s.end, 2) << " s  #" << s.rule << " "
                << rules[s.rule]["text"].get<std::string>() << "  (frames " << s.first_frame << "-" << s.last_frame << ")\n";
    }
    std::cout << spans.size() << " spans, " << Fixed(total, 2) << " s in control\n";
    return;
  }

  FrameIndex index(r);
  std::optional<FrameIndex::Ref> ref;
  if (time) {
    if (!(*time >= 0)) throw InputError({"--time", 0, 0}, "expected a time >= 0 s");
    ref = index.AtTime(record::LogTime(*time));
  } else {
    if (*frame < 0) throw InputError({"--frame", 0, 0}, "expected a frame number >= 0");
    ref = index.AtNumber(static_cast<uint64_t>(*frame));
    if (!ref) {
      throw InputError({file, 0, 0}, "has no frame " + std::to_string(*frame) + " (it has " +
                                         std::to_string(r.Stats().channel_message_counts.count(r.FindChannel(kFrameTopic)->id)
                                                            ? r.Stats().channel_message_counts.at(r.FindChannel(kFrameTopic)->id)
                                                            : 0) +
                                         ")");
    }
  }
  if (!ref) throw InputError({file, 0, 0}, "has no frames");
  const json f = ParseFrame(index.Text(*ref), file);
  json e = Explain(f, rules, AttachedJson(r, kMonitorsJsonAttachment));
  e["previous_decision"] = NeighbourDecision(index, *ref, false, rules);
  e["next_decision"] = NeighbourDecision(index, *ref, true, rules);
  if (r.Truncated()) e["truncated_recording"] = r.TruncationNote().empty() ? "no footer" : r.TruncationNote();
  if (as_json) {
    std::cout << e.dump(2) << "\n";
  } else {
    PrintExplanation(e, std::cout);
  }
}

// --- mbl path ------------------------------------------------------------------------------------

/// "[x,y,theta]" after `key`.
bool PoseAfter(std::string_view text, std::string_view key, double (&xyz)[3]) {
  size_t at = text.find(key);
  if (at == std::string_view::npos) return false;
  const char* p = text.data() + at + key.size();
  const char* end = text.data() + text.size();
  for (double& v : xyz) {
    if (p < end && (*p == '[' || *p == ',')) ++p;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc()) return false;
    p = r.ptr;
  }
  return true;
}

void Path(const std::string& file, const std::string& svg_path) {
  const mcap::McapReader r = OpenRecording(file);
  const WorldModel world = LoadRecordedWorld(r);
  std::string overlay;
  std::string points;
  bool colour_interest = false, have_colour = false;
  double last_x = NAN, last_y = NAN;
  auto flush_line = [&] {
    if (points.empty()) return;
    // The thread's colours: light blue where an area of interest was visible, tea where not.
    overlay += std::string("<polyline fill='none' stroke='") + (colour_interest ? "#5fb7e5" : "#c8a165") +
               "' stroke-width='0.025' stroke-linejoin='round' points='" + points + "'/>\n";
    points.clear();
  };
  // Rotation on the spot: heading change while the robot stays within 2 cm of where it began.
  double anchor_x = NAN, anchor_y = NAN, turned = 0, last_theta = NAN;
  std::string circles;
  auto flush_turn = [&] {
    if (std::abs(turned) >= DegToRad(20)) {
      const double radius = 0.03 + 0.04 * std::abs(turned) / kPi;  // grows with the amount of rotation
      circles += "<circle cx='" + Fixed(anchor_x) + "' cy='" + Fixed(anchor_y) + "' r='" + Fixed(radius) +
                 "' fill='none' stroke='" + (turned > 0 ? "#2e8b57" : "#b22222") + "' stroke-width='0.012'/>\n";
    }
    turned = 0;
  };
  r.AllMessages(
      [&](const mcap::Message& m) {
        double pose[3];
        if (!PoseAfter(m.data, "\"true_pose\":", pose)) return true;
        const bool interest = m.data.find("\"interest\":true") != std::string_view::npos;
        if (std::isnan(anchor_x) || std::hypot(pose[0] - anchor_x, pose[1] - anchor_y) > 0.02) {
          flush_turn();
          anchor_x = pose[0];
          anchor_y = pose[1];
        } else if (!std::isnan(last_theta)) {
          turned += WrapAngle(pose[2] - last_theta);
        }
        last_theta = pose[2];
        if (!have_colour || interest != colour_interest) {
          if (!points.empty()) points += Fixed(pose[0]) + "," + Fixed(pose[1]) + " ";  // join the pieces
          flush_line();
          colour_interest = interest;
          have_colour = true;
        }
        if (points.empty() || std::hypot(pose[0] - last_x, pose[1] - last_y) >= 0.01) {
          points += Fixed(pose[0]) + "," + Fixed(pose[1]) + " ";
          last_x = pose[0];
          last_y = pose[1];
        }
        return true;
      },
      r.FindChannel(kFrameTopic)->id);
  flush_line();
  flush_turn();
  SvgOptions options;
  options.overlay = overlay + circles;
  WriteFileAtomically(svg_path, WorldToSvg(world, options), "SVG");
}

// --- mbl replay ----------------------------------------------------------------------------------

/// The recorded /frame and /map messages in order, a chunk at a time. A tick's /map message
/// may open the next chunk, so the two topics queue separately.
class RecordedFrames {
 public:
  explicit RecordedFrames(const mcap::McapReader& r)
      : r_(r), frame_(r.FindChannel(kFrameTopic)->id), map_(r.FindChannel(record::kMapTopic) ? r.FindChannel(record::kMapTopic)->id : -1) {}
  /// The next recorded frame and its map message ("" when none was recorded at that tick: the
  /// map is written at the camera rate); false at the end.
  bool Next(std::string& frame, std::string& map) {
    // A frame's map has its log time and is in the same chunk or the next.
    while ((frames_.empty() || (map_ >= 0 && (maps_.empty() || maps_.back().first < frames_.front().first))) &&
           chunk_ < r_.Chunks().size()) {
      r_.ChunkMessages(chunk_++, [&](const mcap::Message& m) {
        if (m.channel_id == frame_) frames_.emplace_back(m.log_time, m.data);
        if (m.channel_id == map_) maps_.emplace_back(m.log_time, m.data);
        return true;
      });
    }
    if (frames_.empty()) return false;
    const uint64_t t = frames_.front().first;
    frame = std::move(frames_.front().second);
    frames_.pop_front();
    while (!maps_.empty() && maps_.front().first < t) maps_.pop_front();
    map.clear();
    if (!maps_.empty() && maps_.front().first == t) {
      map = std::move(maps_.front().second);
      maps_.pop_front();
    }
    return true;
  }

 private:
  const mcap::McapReader& r_;
  int frame_, map_;
  size_t chunk_ = 0;
  std::deque<std::pair<uint64_t, std::string>> frames_, maps_;  // log time, message
};

struct StopReplay {};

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
      out += (a.contains(ptr) ? a.at(ptr).dump() : "(none)") + " -> " + (b.contains(ptr) ? b.at(ptr).dump() : "(none)") + "\n";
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
  std::string mine, mine_map, theirs, theirs_map;
  uint64_t index = 0, matched = 0;
  bool ended = false;  // the recording ran out of frames (a truncated file)
  std::string divergence;
  json divergence_json = nullptr;
  const auto observe = [&](const record::Frame& frame) {
    if (!recorded.Next(theirs, theirs_map)) {
      ended = true;
      throw StopReplay{};
    }
    record::FrameToJson(frame, mine);
    record::MapToJson(frame, mine_map);
    if (mine != theirs || (!theirs_map.empty() && mine_map != theirs_map)) {
      const bool in_frame = mine != theirs;
      divergence = "frame " + std::to_string(index) + " at t = " + Fixed(frame.time, 2) + " s differs (" +
                   (in_frame ? "/frame" : "/map") + "):\n" + (in_frame ? Differences(theirs, mine) : Differences(theirs_map, mine_map));
      divergence_json = {{"frame", index}, {"t", frame.time}, {"topic", in_frame ? "/frame" : "/map"}};
      throw StopReplay{};
    }
    ++matched;
    ++index;
  };
  RunResult result;
  try {
    std::vector<FrameObserver> observers;
    if (verify) observers.push_back(observe);
    result = RunScene(run.world, run.options, observers);
  } catch (const StopReplay&) {
  }
  if (verify && divergence.empty() && !ended) {
    std::string extra, extra_map;
    if (recorded.Next(extra, extra_map)) {
      divergence = "the replay ended after " + std::to_string(matched) + " frames, the recording goes on";
      divergence_json = {{"frame", matched}, {"topic", "/frame"}};
    }
  }
  if (as_json) {
    json j = {{"frames_matched", matched}, {"verified", verify && divergence.empty()}, {"divergence", divergence_json},
              {"truncated_recording", r.Truncated()}};
    std::cout << j.dump(2) << "\n";
  } else if (!verify) {
    std::cout << StatusName(result.status) << " after " << result.sim_time << " s simulated, " << result.decisions
              << " decisions\n";
  } else if (divergence.empty()) {
    std::cout << "replay: all " << matched << " frames match the recording bit for bit"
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
  auto* cmd = app.add_subcommand("path", "Draw a recorded run's path: rotations, thread colours, walls, start and goal");
  auto file = std::make_shared<std::string>();
  auto svg = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "Recording (.mcap)")->required();
  cmd->add_option("-o,--output", *svg, "SVG file to write")->required();
  cmd->callback([=] { Path(*file, *svg); });
}

void AddReplayCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("replay", "Re-simulate a recorded run from its attachments and seed");
  auto file = std::make_shared<std::string>();
  auto verify = std::make_shared<bool>(false);
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("FILE", *file, "Recording (.mcap)")->required();
  cmd->add_flag("--verify", *verify, "Compare every frame with the recording bit for bit (exit 1 at the first divergence)");
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([=] { Replay(*file, *verify, *as_json); });
}

}  // namespace mbl::app
