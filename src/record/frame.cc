#include "record/frame.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

namespace mbl::record {

void AppendDouble(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  out.append(buf, r.ptr);
}

namespace {

void AppendInt(std::string& out, int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// mm as metres, the text to_chars gives for mm / 1000.0 ("1.234", "0.05", "2"), without its cost.
void AppendMetres(std::string& out, int32_t mm) {
  if (mm < 0) {
    out += '-';
    mm = -mm;
  }
  AppendInt(out, mm / 1000);
  int frac = mm % 1000;
  if (frac == 0) return;
  char digits[4] = {'.', static_cast<char>('0' + frac / 100), static_cast<char>('0' + frac / 10 % 10),
                    static_cast<char>('0' + frac % 10)};
  size_t n = 4;
  while (digits[n - 1] == '0') --n;
  out.append(digits, n);
}

void AppendFloat(std::string& out, float v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back as this float
  out.append(buf, r.ptr);
}

// Strings we write are identifiers and action names; escape what JSON requires anyway.
void AppendString(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

void AppendPose(std::string& out, const Pose2& p) {
  out += '[';
  AppendDouble(out, p.x);
  out += ',';
  AppendDouble(out, p.y);
  out += ',';
  AppendDouble(out, p.theta);
  out += ']';
}

template <typename T>
void AppendInts(std::string& out, const Bins<T>& bins) {
  out += '[';
  for (int i = 0; i < kBins; ++i) {
    if (i) out += ',';
    AppendInt(out, bins[i]);
  }
  out += ']';
}

void AppendDigits(std::string& out, const Bins<uint8_t>& bins) {
  out += '"';
  for (const uint8_t b : bins) out += static_cast<char>('0' + b % 10);
  out += '"';
}

void AppendStamp(std::string& out, double time) {
  // foxglove Time {sec, nsec}; sim time is non-negative.
  const auto ns = static_cast<uint64_t>(std::llround(time * 1e9));
  out += "{\"sec\":";
  AppendInt(out, static_cast<int64_t>(ns / 1000000000u));
  out += ",\"nsec\":";
  AppendInt(out, static_cast<int64_t>(ns % 1000000000u));
  out += '}';
}

}  // namespace

char StatusLetter(RuleStatus s) {
  switch (s) {
    case RuleStatus::kNotApplicable: return 'n';
    case RuleStatus::kZeroWeight: return 'z';
    case RuleStatus::kApplicable: return 'a';
    case RuleStatus::kCompeting: return 'c';
    case RuleStatus::kChosen: return 'C';
  }
  return '?';
}

void FrameToJson(const Frame& f, std::string& out) {
  out.clear();
  out += "{\"frame\":";
  AppendInt(out, static_cast<int64_t>(f.index));
  out += ",\"t\":";
  AppendDouble(out, f.time);
  out += ",\"true_pose\":";
  AppendPose(out, f.true_pose);
  out += ",\"odometry\":";
  AppendPose(out, f.odometry);
  out += ",\"belief\":";
  AppendPose(out, f.belief);
  if (!f.objects.empty()) {  // (absent in scenes without objects, and in older recordings)
    out += ",\"objects\":[";
    for (size_t i = 0; i < f.objects.size(); ++i) {
      if (i) out += ',';
      AppendPose(out, f.objects[i]);
    }
    out += ']';
  }
  out += ",\"psd\":[";
  for (size_t i = 0; i < f.psd.size(); ++i) {
    if (i) out += ',';
    out += '[';
    AppendDouble(out, f.psd[i].time);
    out += ',';
    AppendDouble(out, f.psd[i].distance);  // null: nothing in range
    out += ']';
  }
  out += "],\"camera_pan\":";
  AppendDouble(out, f.camera_pan);
  out += ",\"ticks\":[";
  AppendInt(out, f.ticks_left);
  out += ',';
  AppendInt(out, f.ticks_right);
  out += "],\"camera\":";
  if (f.camera) {
    out += "{\"time\":";
    AppendDouble(out, f.camera->time);
    out += ",\"index\":";
    AppendInt(out, static_cast<int64_t>(f.camera->index));
    out += ",\"pan\":";
    AppendDouble(out, f.camera->pan);
    out += ",\"tilt\":";
    AppendDouble(out, f.camera->tilt);
    out += ",\"width\":";
    AppendInt(out, f.camera->width);
    out += ",\"height\":";
    AppendInt(out, f.camera->height);
    if (f.camera->noise) {
      const CameraNoiseDraws& n = *f.camera->noise;
      out += ",\"noise\":{\"gain\":";
      AppendFloat(out, n.gain);
      out += ",\"offset\":";
      AppendInt(out, n.offset);
      out += ",\"smear\":";
      AppendFloat(out, n.smear);
      out += '}';
    }
    if (f.camera->view) {
      const CameraView& v = *f.camera->view;
      out += ",\"view\":{\"x\":";
      AppendDouble(out, v.position.x);
      out += ",\"y\":";
      AppendDouble(out, v.position.y);
      out += ",\"height\":";
      AppendDouble(out, v.height);
      out += ",\"yaw\":";
      AppendDouble(out, v.yaw);
      out += ",\"tilt\":";
      AppendDouble(out, v.tilt);
      out += ",\"objects\":[";
      for (size_t i = 0; i < f.camera->objects.size(); ++i) {
        if (i) out += ',';
        AppendPose(out, f.camera->objects[i]);
      }
      out += "]}";
    }
    if (f.camera->edges) out += ",\"edges\":true";
    out += '}';
  } else {
    out += "null";
  }
  out += ",\"interest\":";
  out += f.interest ? "true" : "false";
  const GoalObservation& g = f.goal;
  out += ",\"goal\":{\"visible\":";
  out += g.visible ? "true" : "false";
  out += ",\"side\":";
  AppendString(out, SideName(g.side));
  out += ",\"bearing\":";
  AppendDouble(out, g.bearing);
  out += ",\"width\":";
  AppendDouble(out, g.width);
  out += ",\"pixels\":";
  AppendInt(out, g.pixels);
  out += ",\"distance\":";
  if (g.distance) {
    AppendDouble(out, *g.distance);
  } else {
    out += "null";
  }
  out += ",\"time\":";
  AppendDouble(out, g.time);
  // One character per boolean slot: JSON numbers lose bits of 64-bit words in JavaScript.
  out += "},\"bools\":\"";
  const size_t bools = f.bool_count > 0 ? static_cast<size_t>(f.bool_count) : f.bools.size() * 64;
  for (size_t slot = 0; slot < bools && slot / 64 < f.bools.size(); ++slot) {
    out += static_cast<char>('0' + ((f.bools[slot / 64] >> (slot % 64)) & 1u));
  }
  out += "\",\"scalars\":[";
  for (size_t i = 0; i < f.scalars.size(); ++i) {
    if (i) out += ',';
    AppendFloat(out, f.scalars[i]);
  }
  const Decision& d = f.decision;
  out += "],\"decision\":{\"draw\":";
  AppendDouble(out, d.draw);
  out += ",\"chosen\":";
  AppendInt(out, d.chosen);
  out += ",\"action\":";
  AppendString(out, f.action);
  out += f.effect ? ",\"effect\":true" : ",\"effect\":false";
  out += ",\"level\":";
  if (d.chosen >= 0) {
    AppendInt(out, d.level);
  } else {
    out += "null";
  }
  out += ",\"competing\":";
  AppendInt(out, d.competing);
  out += ",\"total_weight\":";
  AppendDouble(out, d.total_weight);
  // One letter per rule: n not applicable, z zero weight, a applicable (out-levelled),
  // c competing, C chosen; then [rule, weight, probability] for every applicable rule.
  out += ",\"status\":\"";
  for (const RuleStatus s : d.status) out += StatusLetter(s);
  out += "\",\"weights\":[";
  bool first = true;
  for (size_t r = 0; r < d.status.size(); ++r) {
    if (d.status[r] == RuleStatus::kNotApplicable) continue;
    if (!first) out += ',';
    first = false;
    out += '[';
    AppendInt(out, static_cast<int64_t>(r));
    out += ',';
    AppendDouble(out, d.Weight(static_cast<int>(r)));
    out += ',';
    AppendDouble(out, d.Probability(static_cast<int>(r)));
    out += ']';
  }
  const FrameGoal& ig = f.interim;
  out += "]},\"interim\":{\"kind\":";
  AppendString(out, ig.kind);
  out += ",\"heading\":";
  AppendDouble(out, ig.heading);
  out += ",\"point\":[";
  AppendDouble(out, ig.point.x);
  out += ',';
  AppendDouble(out, ig.point.y);
  out += "],\"action\":";
  AppendString(out, ig.action);
  out += ",\"set_time\":";
  AppendDouble(out, ig.set_time);
  out += ",\"speed\":";
  AppendDouble(out, ig.speed);
  out += "},\"command\":{\"v\":";
  AppendDouble(out, f.command.v);
  out += ",\"omega\":";
  AppendDouble(out, f.command.omega);
  out += ",\"camera_pan\":";
  if (f.command.camera_pan) {
    AppendDouble(out, *f.command.camera_pan);
  } else {
    out += "null";
  }
  out += "},\"status\":";
  AppendString(out, f.status);
  out += ",\"reason\":";
  AppendString(out, f.reason);
  out += ",\"module\":";
  AppendString(out, f.module);
  out += '}';
}

void MapToJson(const Frame& f, std::string& out) {
  out.clear();
  out += "{\"timestamp\":";
  AppendStamp(out, f.time);
  out +=
      ",\"frame_id\":\"base_link\",\"pose\":{\"position\":{\"x\":0,\"y\":0,\"z\":0},"
      "\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}},\"start_angle\":0,\"end_angle\":";
  AppendDouble(out, DegToRad(kBins - 1));
  out += ",\"ranges\":[";
  for (int i = 0; i < kBins; ++i) {
    if (i) out += ',';
    const int32_t mm = f.map.range_mm[i];
    if (mm < 0) {
      out += '0';  // nothing sensed (intensity 0)
    } else {
      AppendMetres(out, mm);
    }
  }
  out += "],\"intensities\":";
  {
    out += '[';
    for (int i = 0; i < kBins; ++i) {
      if (i) out += ',';
      out += static_cast<char>('0' + f.map.source[i] % 10);
    }
    out += ']';
  }
  out += ",\"frame\":";
  AppendInt(out, static_cast<int64_t>(f.index));
  out += ",\"age_mm\":";
  AppendInts(out, f.map.age_mm);
  out += ",\"accessible_mm\":";
  AppendInts(out, f.map.accessible_mm);
  out += ",\"interest_mm\":";
  AppendInts(out, f.map.interest_mm);
  out += ",\"unknown\":";
  AppendDigits(out, f.map.unknown);
  out += '}';
}

// The CDR layout of SpatialMapSchema(), fixed (arrays of fixed length, each element aligned to its
// size from the end of the encapsulation header): the bins are copied as they are in memory.
namespace {
static_assert(std::endian::native == std::endian::little, "CDR_LE: the bins are copied as they are");
constexpr size_t kCdrHeader = 4, kStamp = 0, kFrameAt = 8, kRangeAt = 16, kSourceAt = kRangeAt + 4 * kBins,
                 kAgeAt = kSourceAt + kBins, kAccessibleAt = kAgeAt + 4 * kBins,
                 kInterestAt = kAccessibleAt + 4 * kBins, kUnknownAt = kInterestAt + 4 * kBins,
                 kMapCdrSize = kCdrHeader + kUnknownAt + kBins;
static_assert(kAgeAt % 4 == 0, "int32 arrays are 4-aligned");
}  // namespace

std::string_view SpatialMapSchema() {
  return "# MBL's radial spatial map (perception/spatial_map.h): one bin per degree, counter-clockwise\n"
         "# from the robot's heading, at a tick with a new camera frame\n"
         "builtin_interfaces/Time timestamp\n"
         "uint64 frame              # the /frame message's frame\n"
         "int32[360] range_mm       # -1: nothing sensed\n"
         "uint8[360] source         # 0 none, 1 camera, 2 PSD, 3 camera: free, 4 PSD: free\n"
         "int32[360] age_mm         # mm of motion since sensed\n"
         "int32[360] accessible_mm\n"
         "int32[360] interest_mm    # 0: none\n"
         "uint8[360] unknown        # 1: unknown\n"
         "================================================================================\n"
         "MSG: builtin_interfaces/Time\n"
         "int32 sec\n"
         "uint32 nanosec\n";
}

void MapToCdr(const Frame& f, std::string& out) {
  static_assert(kBins == 360, "SpatialMapSchema's arrays");
  out.assign(kMapCdrSize, '\0');
  char* p = out.data();
  p[1] = 1;  // CDR_LE
  p += kCdrHeader;
  const auto ns = f.time <= 0 ? uint64_t{0} : static_cast<uint64_t>(std::llround(f.time * 1e9));
  const auto sec = static_cast<int32_t>(ns / 1000000000u);
  const auto nsec = static_cast<uint32_t>(ns % 1000000000u);
  std::memcpy(p + kStamp, &sec, 4);
  std::memcpy(p + kStamp + 4, &nsec, 4);
  const uint64_t frame = f.index;
  std::memcpy(p + kFrameAt, &frame, 8);
  std::memcpy(p + kRangeAt, f.map.range_mm.data(), 4 * kBins);
  std::memcpy(p + kSourceAt, f.map.source.data(), kBins);
  std::memcpy(p + kAgeAt, f.map.age_mm.data(), 4 * kBins);
  std::memcpy(p + kAccessibleAt, f.map.accessible_mm.data(), 4 * kBins);
  std::memcpy(p + kInterestAt, f.map.interest_mm.data(), 4 * kBins);
  std::memcpy(p + kUnknownAt, f.map.unknown.data(), kBins);
}

uint64_t MapFromCdr(std::string_view cdr, FrameMap& m, double& time) {
  if (cdr.size() != kMapCdrSize) {
    throw FrameReadError("", "/map: expected " + std::to_string(kMapCdrSize) + " bytes of " +
                                 std::string(kSpatialMapSchemaName) + " CDR, got " + std::to_string(cdr.size()));
  }
  if (cdr[0] != 0 || cdr[1] != 1) throw FrameReadError("", "/map: not little-endian CDR");
  const char* p = cdr.data() + kCdrHeader;
  int32_t sec = 0;
  uint32_t nsec = 0;
  uint64_t frame = 0;
  std::memcpy(&sec, p + kStamp, 4);
  std::memcpy(&nsec, p + kStamp + 4, 4);
  std::memcpy(&frame, p + kFrameAt, 8);
  if (sec < 0 || nsec >= 1000000000u) throw FrameReadError("timestamp", "/map: timestamp: not a time >= 0");
  time = static_cast<double>(sec) + static_cast<double>(nsec) * 1e-9;
  std::memcpy(m.range_mm.data(), p + kRangeAt, 4 * kBins);
  std::memcpy(m.source.data(), p + kSourceAt, kBins);
  std::memcpy(m.age_mm.data(), p + kAgeAt, 4 * kBins);
  std::memcpy(m.accessible_mm.data(), p + kAccessibleAt, 4 * kBins);
  std::memcpy(m.interest_mm.data(), p + kInterestAt, 4 * kBins);
  std::memcpy(m.unknown.data(), p + kUnknownAt, kBins);
  // Bounded as the JSON map's one digit per bin is.
  for (int b = 0; b < kBins; ++b) {
    if (m.source[b] > 9) throw FrameReadError("source[" + std::to_string(b) + "]", "/map: source > 9");
    if (m.unknown[b] > 9) throw FrameReadError("unknown[" + std::to_string(b) + "]", "/map: unknown > 9");
  }
  return frame;
}

void MapCdrToJson(std::string_view cdr, std::string& out) {
  Frame map;
  map.index = MapFromCdr(cdr, map.map, map.time);
  MapToJson(map, out);
}

void RawImageToJson(double time, std::string_view frame_id, int width, int height, std::string_view encoding,
                    std::string_view pixels, std::string& out) {
  out.clear();
  out += "{\"timestamp\":";
  AppendStamp(out, time);
  out += ",\"frame_id\":";
  AppendString(out, frame_id);
  out += ",\"width\":";
  AppendInt(out, width);
  out += ",\"height\":";
  AppendInt(out, height);
  out += ",\"encoding\":";
  AppendString(out, encoding);
  out += ",\"step\":";
  AppendInt(out, height > 0 ? static_cast<int64_t>(pixels.size() / static_cast<size_t>(height)) : 0);
  out += ",\"data\":\"";
  AppendBase64(out, pixels);
  out += "\"}";
}

std::string Base64(std::string_view bytes) {
  std::string out;
  AppendBase64(out, bytes);
  return out;
}

namespace {
// Pairs of base64 characters for every 12-bit value: two table reads per three bytes.
struct Base64Pairs {
  char pairs[4096][2];
  Base64Pairs() {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 4096; ++i) {
      pairs[i][0] = kAlphabet[i >> 6];
      pairs[i][1] = kAlphabet[i & 63];
    }
  }
};
}  // namespace

void AppendBase64(std::string& out, std::string_view bytes) {
  static const Base64Pairs table;
  const size_t start = out.size();
  out.resize(start + (bytes.size() + 2) / 3 * 4);
  char* o = out.data() + start;
  const auto* b = reinterpret_cast<const uint8_t*>(bytes.data());
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t n = static_cast<uint32_t>(b[i]) << 16 | static_cast<uint32_t>(b[i + 1]) << 8 | b[i + 2];
    std::memcpy(o, table.pairs[n >> 12], 2);
    std::memcpy(o + 2, table.pairs[n & 4095], 2);
    o += 4;
  }
  if (i < bytes.size()) {
    uint32_t n = static_cast<uint32_t>(b[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<uint32_t>(b[i + 1]) << 8;
    std::memcpy(o, table.pairs[n >> 12], 2);
    o[2] = i + 1 < bytes.size() ? table.pairs[n & 4095][0] : '=';
    o[3] = '=';
  }
}

std::string Base64Decode(std::string_view text) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    if (v < 0) continue;  // padding, whitespace
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xFF);
    }
  }
  return out;
}

std::string FrameJsonSchema() {
  const nlohmann::json number = {{"type", {"number", "null"}}};
  const nlohmann::json pose = {{"type", "array"},
                               {"items", {{"type", "number"}}},
                               {"minItems", 3},
                               {"maxItems", 3},
                               {"description", "x m, y m, theta rad"}};
  nlohmann::json s = {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"title", "mbl.Frame"},
      {"description", "One control tick of an MBL run: sensing, monitors, the decision and the command"},
      {"type", "object"},
      {"properties",
       {{"frame", {{"type", "integer"}, {"description", "control tick number"}}},
        {"t", {{"type", "number"}, {"description", "simulated time, s"}}},
        {"true_pose", pose},
        {"odometry", pose},
        {"belief", pose},
        {"objects",
         {{"type", "array"},
          {"items", pose},
          {"description", "true poses of the scene's objects (cans, boxes, posts) in its order; absent when none"}}},
        {"psd", {{"type", "array"}, {"description", "[time s, distance m or null]"}}},
        {"camera_pan", number},
        {"ticks", {{"type", "array"}, {"description", "encoder ticks left, right"}}},
        {"camera",
         {{"type", {"object", "null"}},
          {"description",
           "a new camera frame this tick: time s, index, pan rad, tilt rad, width px, height px; from a simulated "
           "camera also noise {gain, offset, smear} (its draws) and view {x, y, height m, yaw, tilt rad, objects "
           "[x, y, theta]} (the true view and objects it was rendered from); edges: true when the goal-module found "
           "edges in it"}}},
        {"interest",
         {{"type", "boolean"}, {"description", "an area of interest is visible (the path's thread colour)"}}},
        {"goal", {{"type", "object"}, {"description", "the red goal as last seen"}}},
        {"bools", {{"type", "string"}, {"description", "monitor booleans, one '0' or '1' per boolean slot"}}},
        {"scalars", {{"type", "array"}, {"description", "monitor scalars by slot"}}},
        {"decision",
         {{"type", "object"},
          {"description",
           "action chosen and whether it had an effect; status: one letter per rule (n, z, a, c, C); weights: [rule, "
           "weight, probability]"}}},
        {"interim", {{"type", "object"}, {"description", "interim goal (odometry frame)"}}},
        {"command", {{"type", "object"}, {"description", "v m/s, omega rad/s, camera_pan rad"}}},
        {"status", {{"type", "string"}}},
        {"reason", {{"type", "string"}}},
        {"module", {{"type", "string"}, {"description", "the goal-module in control (in a plan: the step's)"}}}}},
      {"required", {"frame", "t", "decision", "command"}}};
  return s.dump();
}

std::string LaserScanJsonSchema() {
  const nlohmann::json time = {{"type", "object"},
                               {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}}};
  const nlohmann::json xyz = {
      {"type", "object"},
      {"properties", {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}}}};
  nlohmann::json quat = xyz;
  quat["properties"]["w"] = {{"type", "number"}};
  const nlohmann::json numbers = {{"type", "array"}, {"items", {{"type", "number"}}}};
  nlohmann::json s = {{"title", "foxglove.LaserScan"},
                      {"description", "MBL's radial spatial map: 360 one-degree bins anticlockwise from the heading"},
                      {"type", "object"},
                      {"properties",
                       {{"timestamp", time},
                        {"frame_id", {{"type", "string"}}},
                        {"pose", {{"type", "object"}, {"properties", {{"position", xyz}, {"orientation", quat}}}}},
                        {"start_angle", {{"type", "number"}}},
                        {"end_angle", {{"type", "number"}}},
                        {"ranges", numbers},
                        {"intensities", numbers},
                        {"frame", {{"type", "integer"}}},
                        {"age_mm", numbers},
                        {"accessible_mm", numbers},
                        {"interest_mm", numbers},
                        {"unknown", {{"type", "string"}}}}}};
  return s.dump();
}

std::string RawImageJsonSchema() {
  const nlohmann::json time = {{"type", "object"},
                               {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}}};
  nlohmann::json s = {{"title", "foxglove.RawImage"},
                      {"description", "A raw image"},
                      {"type", "object"},
                      {"properties",
                       {{"timestamp", time},
                        {"frame_id", {{"type", "string"}}},
                        {"width", {{"type", "integer"}}},
                        {"height", {{"type", "integer"}}},
                        {"encoding", {{"type", "string"}}},
                        {"step", {{"type", "integer"}}},
                        {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}}}};
  return s.dump();
}

}  // namespace mbl::record
