// Frame serialisation: valid JSON, exact doubles, deterministic text; and reading it back.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/rng.h"
#include "record/frame.h"

namespace mbl::record {
namespace {

Frame Sample() {
  Frame f;
  f.index = 12;
  f.time = 0.24000000000000002;
  f.true_pose = {1.0 / 3.0, -2.5, 0.1};
  f.odometry = {0.3, -2.4, 0.12};
  f.belief = {0.31, -2.45, 0.11};
  f.psd = {{0.24, 0.5}, {0.24, std::numeric_limits<double>::infinity()}};
  f.camera = FrameCamera{0.2, 2, 0.0, -0.087, 160, 120, {}, {}, {}, false};
  f.map.range_mm.fill(kNothingMm);
  f.map.range_mm[3] = 1234;
  f.map.source[3] = 2;
  f.goal.visible = true;
  f.goal.distance = 1.5;
  f.bools = {5};
  f.bool_count = 4;
  f.scalars = {0.1f, 3.0f};
  // (Weights of applicable rules live inside the Selector's Decision; the end-to-end tests
  // record real decisions.)
  f.decision.status = {RuleStatus::kNotApplicable, RuleStatus::kNotApplicable};
  f.decision.chosen = -1;
  f.decision.draw = 0.25;
  f.action = "MC";
  f.interim.kind = "point";
  f.command = {0.25, -0.5, 0.3};
  return f;
}

TEST(Frame, JsonIsValidAndExact) {
  std::string text;
  const Frame f = Sample();
  FrameToJson(f, text);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["frame"], 12);
  EXPECT_EQ(j["t"].get<double>(), f.time);
  EXPECT_EQ(j["true_pose"][0].get<double>(), 1.0 / 3.0);
  EXPECT_TRUE(j["psd"][1][1].is_null());
  EXPECT_EQ(j["bools"], "1010");
  EXPECT_EQ(j["scalars"][0].get<float>(), 0.1f);
  EXPECT_EQ(j["decision"]["status"], "nn");
  EXPECT_TRUE(j["decision"]["level"].is_null());
  EXPECT_EQ(j["decision"]["action"], "MC");
  EXPECT_EQ(j["command"]["camera_pan"].get<double>(), 0.3);
  EXPECT_EQ(j["camera"]["width"], 160);
  std::string again;
  FrameToJson(f, again);
  EXPECT_EQ(text, again);
  Frame f2 = f;
  MapToJson(f, text);
  const auto m = nlohmann::json::parse(text);
  EXPECT_EQ(m["ranges"].size(), 360u);
  EXPECT_EQ(m["ranges"][3].get<double>(), 1.234);
  EXPECT_EQ(m["ranges"][0].get<double>(), 0);
  // The fast mm -> m text equals the shortest round trip of mm / 1000.0.
  for (const int32_t mm : {1, 10, 100, 1000, 1001, 1230, 2000, 999, 12345}) {
    f2.map.range_mm[0] = mm;
    MapToJson(f2, text);
    EXPECT_EQ(nlohmann::json::parse(text)["ranges"][0].get<double>(), mm / 1000.0) << mm;
    std::string shortest;
    AppendDouble(shortest, mm / 1000.0);
    EXPECT_NE(text.find("\"ranges\":[" + shortest + ","), std::string::npos) << mm << " " << shortest;
  }
  EXPECT_EQ(m["intensities"][3], 2);
  EXPECT_TRUE(nlohmann::json::accept(FrameJsonSchema()));
  EXPECT_TRUE(nlohmann::json::accept(LaserScanJsonSchema()));
  EXPECT_TRUE(nlohmann::json::accept(RawImageJsonSchema()));
}

TEST(Frame, Base64RoundTrip) {
  for (const std::string& s : std::vector<std::string>{"", "a", "ab", "abc", "abcd", std::string("\0\xff\x10", 3)}) {
    EXPECT_EQ(Base64Decode(Base64(s)), s);
  }
  EXPECT_EQ(Base64("abcd"), "YWJjZA==");
  std::string img;
  RawImageToJson(1.5, "camera", 3, 1, "mono8", "xyz", img);
  const auto j = nlohmann::json::parse(img);
  EXPECT_EQ(j["timestamp"]["sec"], 1);
  EXPECT_EQ(j["timestamp"]["nsec"], 500000000);
  EXPECT_EQ(Base64Decode(j["data"].get<std::string>()), "xyz");
}

// A frame with a bit of everything: infinite and finite PSD readings, a camera, a decision with
// every rule status and weights that are not round, booleans past the first 64-bit word.
Frame Varied() {
  Frame f;
  f.index = 123456;
  f.time = 2469.1200000000003;
  f.true_pose = {1.0 / 3.0, -2.5e-7, -3.0000000000000004};
  f.odometry = {1e21, -0.0, 6.283185307179586};
  const double inf = std::numeric_limits<double>::infinity();
  f.psd = {{2469.1, 0.123456789}, {2469.1, inf}, {2469.12, 1.5}};
  f.camera_pan = -1.0471975511965976;
  f.ticks_left = -9007199254740993;  // past a double's integers
  f.ticks_right = 42;
  f.camera = FrameCamera{2469.1,
                         24691,
                         0.5235987755982988,
                         -0.08726646259971647,
                         160,
                         120,
                         CameraNoiseDraws{1.0312345f, 65535, 4.1999998f},
                         CameraView{{1.25, -0.5}, 0.1, 2.5000000000000004, -0.087},
                         {{0.3, 0.4, 1.0}, {-1.5, 2.25, -3.0}},
                         true};
  for (int b = 0; b < kBins; ++b) {
    f.map.range_mm[b] = b % 7 == 0 ? kNothingMm : b * 13 + b % 3;
    f.map.source[b] = static_cast<uint8_t>(b % 7 == 0 ? 0 : 1 + b % 4);
    f.map.age_mm[b] = b * 11 - 100;
    f.map.accessible_mm[b] = b % 5 == 0 ? 0 : 2000 - b;
    f.map.interest_mm[b] = b % 9 == 0 ? 350 : 0;
    f.map.unknown[b] = static_cast<uint8_t>(b % 2);
  }
  f.map.range_mm[1] = 0;  // 0 m from a sensor (source 2) stays 0
  f.map.range_mm[2] = std::numeric_limits<int32_t>::max();
  f.map.source[1] = 2;
  f.interest = true;
  f.goal = {true, Side::kLeft, 0.3141592653589793, 0.05, 347, 1.25, 2469.1};
  f.bools = {0x8000000000000001u, 0x5u};
  f.bool_count = 70;
  f.scalars = {0.1f, -3.5f, 1e-20f, std::numeric_limits<float>::max(), 156.8f};
  Decision& d = f.decision;
  d.status = {RuleStatus::kNotApplicable, RuleStatus::kZeroWeight,    RuleStatus::kApplicable, RuleStatus::kCompeting,
              RuleStatus::kChosen,        RuleStatus::kNotApplicable, RuleStatus::kCompeting};
  d.SetWeight(1, -0.5);
  d.SetWeight(2, 7);
  d.SetWeight(3, 0.1);
  d.SetWeight(4, 2.0 / 3.0);
  d.SetWeight(6, 1e-9);
  d.candidates = {3, 4, 6};
  d.total_weight = 0.1 + 2.0 / 3.0 + 1e-9;
  d.draw = 0.7123456789;
  d.chosen = 4;
  d.level = 2;
  d.competing = 3;
  f.action = "MX";
  f.interim = {"point", 0.7853981633974483, {2.072348855285199, -0.25638003458183967}, "MX \"quoted\"\\\n", 2468.9,
               0.5};
  f.command = {0.4601091424685727, -1.0471975511965976, std::nullopt};
  f.status = "running";
  f.reason = "none";
  f.effect = false;
  f.module = "return_to_start";
  return f;
}

void ExpectSameText(const Frame& f) {
  std::string text, map, again, again_map;
  FrameToJson(f, text);
  MapToJson(f, map);
  Frame back;
  FrameFromJson(text, map, back);
  FrameToJson(back, again);
  MapToJson(back, again_map);
  EXPECT_EQ(again, text);
  EXPECT_EQ(again_map, map);
}

TEST(FrameReader, ReadsBackBitForBit) {
  const Frame f = Varied();
  ExpectSameText(f);
  std::string text, map;
  FrameToJson(f, text);
  MapToJson(f, map);
  Frame back;
  FrameFromJson(text, map, back);
  EXPECT_EQ(back.index, f.index);
  EXPECT_EQ(std::bit_cast<uint64_t>(back.time), std::bit_cast<uint64_t>(f.time));
  EXPECT_EQ(back.true_pose.y, f.true_pose.y);
  EXPECT_TRUE(std::signbit(back.odometry.y));  // -0 stays -0
  EXPECT_EQ(back.belief, f.belief);
  EXPECT_EQ(back.psd, f.psd);
  EXPECT_EQ(back.psd[1].distance, std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.ticks_left, f.ticks_left);
  ASSERT_TRUE(back.camera);
  EXPECT_EQ(back.camera->index, 24691u);
  EXPECT_EQ(back.camera->height, 120);
  EXPECT_EQ(back.map.range_mm, f.map.range_mm);
  EXPECT_EQ(back.map.source, f.map.source);
  EXPECT_EQ(back.map.age_mm, f.map.age_mm);
  EXPECT_EQ(back.map.accessible_mm, f.map.accessible_mm);
  EXPECT_EQ(back.map.interest_mm, f.map.interest_mm);
  EXPECT_EQ(back.map.unknown, f.map.unknown);
  EXPECT_EQ(back.goal.side, Side::kLeft);
  EXPECT_EQ(back.goal.distance, 1.25);
  EXPECT_EQ(back.bools, f.bools);
  EXPECT_EQ(back.bool_count, 70);
  EXPECT_EQ(back.scalars, f.scalars);
  const Decision& d = back.decision;
  EXPECT_EQ(d.status, f.decision.status);
  EXPECT_EQ(d.candidates, f.decision.candidates);
  EXPECT_EQ(d.chosen, 4);
  EXPECT_EQ(d.level, 2);
  for (int r = 0; r < 7; ++r) {
    EXPECT_EQ(d.Weight(r), f.decision.Weight(r)) << r;
    EXPECT_EQ(d.Probability(r), f.decision.Probability(r)) << r;
  }
  EXPECT_EQ(back.interim.action, f.interim.action);
  EXPECT_EQ(back.interim.point.y, f.interim.point.y);
  EXPECT_FALSE(back.command.camera_pan);
  EXPECT_FALSE(back.effect);
  EXPECT_EQ(back.module, "return_to_start");
  // A recording from before effect and module were kept reads with their defaults.
  std::string older = text;
  older.erase(older.find(",\"effect\":false"), std::string(",\"effect\":false").size());
  older.erase(older.find(",\"module\":\"return_to_start\""), std::string(",\"module\":\"return_to_start\"").size());
  Frame old_back;
  FrameFromJson(older, map, old_back);
  EXPECT_TRUE(old_back.effect);
  EXPECT_EQ(old_back.module, "");
  // No map message: the map is a default one, the frame the same.
  FrameFromJson(text, "", back);
  std::string again;
  FrameToJson(back, again);
  EXPECT_EQ(again, text);
  EXPECT_EQ(back.map.range_mm, FrameMap{}.range_mm);
}

// Recordings from before the Localizer have no belief: it was the odometry.
TEST(FrameReader, AFrameWithoutABeliefBelievesItsOdometry) {
  const Frame f = Sample();
  std::string text, map;
  FrameToJson(f, text);
  MapToJson(f, map);
  const size_t at = text.find(",\"belief\":");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find(']', at) + 1 - at);
  Frame back;
  FrameFromJson(text, map, back);
  EXPECT_EQ(back.belief, f.odometry);
}

TEST(FrameReader, ReadsBackRandomFrames) {
  // Doubles of every magnitude and sign, non-finite ones (null), strings with escapes, varying
  // lengths: one reused Frame reads them all back to the same bytes.
  Rng rng(7);
  auto number = [&] {
    const double u = rng.Uniform01();
    switch (rng.Next() % 8) {
      case 0: return 0.0;
      case 1: return std::ldexp(u, static_cast<int>(rng.Next() % 2000) - 1000) * (rng.Next() % 2 ? -1 : 1);
      case 2: return std::round(u * 1000);
      case 3: return std::numeric_limits<double>::quiet_NaN();
      default: return (u - 0.5) * 20;
    }
  };
  Frame back;
  for (int n = 0; n < 500; ++n) {
    Frame f = Varied();
    f.index = rng.Next() >> 1;  // the writer's range: int64
    f.time = number();
    f.true_pose = {number(), number(), number()};
    f.psd.resize(rng.Next() % 6);
    for (PsdReading& p : f.psd) p = {number(), rng.Next() % 3 ? number() : std::numeric_limits<double>::infinity()};
    if (rng.Next() % 2) f.camera.reset();
    f.goal.distance = rng.Next() % 2 ? std::optional<double>(number()) : std::nullopt;
    f.goal.side = static_cast<Side>(rng.Next() % 3);
    f.bool_count = static_cast<int>(rng.Next() % 200);
    f.bools.assign(static_cast<size_t>(f.bool_count + 63) / 64, 0);
    for (uint64_t& w : f.bools) w = rng.Next();
    f.scalars.resize(rng.Next() % 30);
    for (float& s : f.scalars) s = static_cast<float>(number());
    Decision& d = f.decision;
    d.status.assign(rng.Next() % 40, RuleStatus::kNotApplicable);
    d.candidates.clear();
    d.total_weight = 0;
    for (size_t r = 0; r < d.status.size(); ++r) {
      d.status[r] = static_cast<RuleStatus>(rng.Next() % 5);
      if (d.status[r] != RuleStatus::kNotApplicable) d.SetWeight(static_cast<int>(r), number());
      if (d.status[r] == RuleStatus::kCompeting || d.status[r] == RuleStatus::kChosen) {
        d.candidates.push_back(static_cast<int>(r));
        d.total_weight += d.Weight(static_cast<int>(r));
      }
    }
    d.chosen = d.candidates.empty() ? -1 : d.candidates.back();
    d.draw = d.chosen < 0 ? -1 : rng.Uniform01();
    d.competing = static_cast<int>(d.candidates.size());
    f.action = std::string(rng.Next() % 4, "ab\"\\\x01/"[rng.Next() % 6]);
    f.interim.kind = rng.Next() % 2 ? "heading" : "none";
    f.command.camera_pan = rng.Next() % 2 ? std::optional<double>(number()) : std::nullopt;
    for (int32_t& mm : f.map.range_mm) mm = rng.Next() % 4 ? static_cast<int32_t>(rng.Next() % 5000) : kNothingMm;
    for (int b = 0; b < kBins; ++b) f.map.source[b] = f.map.range_mm[b] < 0 ? 0 : static_cast<uint8_t>(rng.Next() % 5);
    std::string text, map, again, again_map;
    FrameToJson(f, text);
    MapToJson(f, map);
    ASSERT_NO_THROW(FrameFromJson(text, map, back)) << text;
    FrameToJson(back, again);
    MapToJson(back, again_map);
    ASSERT_EQ(again, text);
    ASSERT_EQ(again_map, map);
  }
}

// The FrameReadError for `text` (with the Varied frame's map), or "" when it reads.
std::string ReadError(const std::string& text, const std::string& map = "") {
  Frame f;
  try {
    FrameFromJson(text, map, f);
  } catch (const FrameReadError& e) {
    return e.field() + " | " + e.what();
  }
  return "";
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(FrameReader, BadMessagesNameTheField) {
  std::string text, map;
  FrameToJson(Varied(), text);
  MapToJson(Varied(), map);
  EXPECT_EQ(ReadError(text, map), "");
  EXPECT_EQ(ReadError("not json"), " | /frame message: expected an object");
  EXPECT_EQ(ReadError(""), " | /frame message: missing value");
  EXPECT_EQ(ReadError(text + "x"), " | /frame message: not JSON: byte " + std::to_string(text.size()) +
                                       ": expected the end of the message, found 'x'");
  EXPECT_EQ(ReadError(Replaced(text, "\"goal\":", "\"gaol\":")), "goal | /frame message: goal: missing");
  EXPECT_EQ(ReadError(Replaced(text, "\"pixels\":347,", "")), "goal.pixels | /frame message: goal.pixels: missing");
  EXPECT_EQ(ReadError(Replaced(text, "\"t\":2469.1200000000003", "\"t\":\"soon\"")),
            "t | /frame message: t: expected a number");
  EXPECT_EQ(ReadError(Replaced(text, "\"frame\":123456", "\"frame\":1.5")),
            "frame | /frame message: frame: expected an integer >= 0");
  EXPECT_EQ(ReadError(Replaced(text, "\"frame\":123456", "\"frame\":9223372036854775808")),
            "frame | /frame message: frame: integer out of range");  // the writer's int64
  EXPECT_EQ(ReadError(Replaced(text, "\"side\":\"left\"", "\"side\":\"up\"")),
            "goal.side | /frame message: goal.side: expected left, ahead or right");
  EXPECT_EQ(ReadError(Replaced(text, "\"interest\":true", "\"interest\":1")),
            "interest | /frame message: interest: expected true or false");
  EXPECT_EQ(ReadError(Replaced(text, "\"psd\":[[", "\"psd\":[[1],[")),
            "psd[0] | /frame message: psd[0]: expected 2 elements, found 1");
  EXPECT_EQ(ReadError(Replaced(text, "\"status\":\"nzacCnc\"", "\"status\":\"nzacCnx\"")),
            "decision.status | /frame message: decision.status: rule 6: expected a status letter n, z, a, c or C");
  EXPECT_EQ(ReadError(Replaced(text, "\"status\":\"nzacCnc\"", "\"status\":\"nzacCcc\"")),
            "decision.weights[4] | /frame message: decision.weights[4]: rule 6 out of order (expected rule 5)");
  EXPECT_EQ(ReadError(Replaced(text, "\"status\":\"nzacCnc\"", "\"status\":\"nzacCn\"")),
            "decision.weights[4] | /frame message: decision.weights[4]: rule 6 has no weight (its status is n or it is "
            "past the status)");
  EXPECT_EQ(ReadError(Replaced(text, "[6,1e-09,", "[6,1e-09,0],[6,1e-09,")),
            "decision.weights[5] | /frame message: decision.weights[5]: rule 6 out of order (expected no more rules)");
  EXPECT_EQ(ReadError(Replaced(text, "\"status\":\"nzacCnc\"", "\"status\":\"nzacCnca\"")),
            "decision.weights | /frame message: decision.weights: no entry for rule 7 (status a)");
  EXPECT_EQ(ReadError(Replaced(text, "\"level\":2", "\"level\":null")),
            "decision.level | /frame message: decision.level: expected an integer (a rule was chosen)");
  EXPECT_EQ(ReadError(Replaced(text, "\"bools\":\"1", "\"bools\":\"2")),
            "bools | /frame message: bools: expected '0' or '1' per boolean slot");
  EXPECT_EQ(ReadError(Replaced(text, "\"scalars\":[0.1,", "\"scalars\":[0.1,{},")),
            "scalars[1] | /frame message: scalars[1]: expected a number");
  EXPECT_EQ(ReadError(Replaced(text, "\"ticks\":[", "\"ticks\":[1e999,")),
            "ticks[0] | /frame message: ticks[0]: expected an integer");
  EXPECT_EQ(ReadError(Replaced(text, "\"camera\":{", "\"camera\":{\"index\":-1,")),
            "camera.index | /frame message: camera.index: expected an integer >= 0");
  EXPECT_EQ(ReadError(Replaced(text, "\"command\":{\"v\":", "\"command\":{\"v\"")),
            "command | /frame message: command: not JSON: byte " +
                std::to_string(text.find("\"command\":{\"v\":") + 14) + ": expected ':', found '0'");
  // The map: bins, the frame it belongs to.
  EXPECT_EQ(ReadError(text, Replaced(map, "\"ranges\":[0,", "\"ranges\":[")),
            "ranges | /map message: ranges: expected 360 elements, found 359");
  EXPECT_EQ(ReadError(text, Replaced(map, "\"frame\":123456", "\"frame\":7")),
            "frame | /map message: frame: 7 is not the /frame message's frame 123456");
  EXPECT_EQ(ReadError(text, Replaced(map, "\"unknown\":\"0", "\"unknown\":\"x")),
            "unknown | /map message: unknown: expected a digit per bin");
  EXPECT_EQ(ReadError(text, Replaced(map, "\"ranges\":[0,", "\"ranges\":[-1,")),
            "ranges[0] | /map message: ranges[0]: expected a range >= 0 m");
  EXPECT_EQ(ReadError(text, "{}"), "ranges | /map message: ranges: missing");
  // Fields the reader does not know are skipped (the live display's extras), as is whitespace.
  std::string live = text;
  live.insert(live.size() - 1,
              ",\"wall_time_ms\":1.7e12,\"in_control\":{\"rule\":3,\"a\":[null,true,\"\\u00e9\"]},\"decisions\":[]");
  EXPECT_EQ(ReadError(live, map), "");
  EXPECT_EQ(ReadError(" \n" + Replaced(text, ",\"t\":", " , \"t\" : ") + "\n", map), "");
}

TEST(FrameReader, EveryPrefixAndMutationIsReadOrRefused) {
  std::string text, map;
  FrameToJson(Varied(), text);
  MapToJson(Varied(), map);
  Frame f;
  for (size_t n = 0; n < text.size(); ++n) {
    EXPECT_THROW(FrameFromJson(std::string_view(text).substr(0, n), "", f), FrameReadError) << n;
  }
  for (size_t n = 1; n < map.size(); n += 7) {
    EXPECT_THROW(FrameFromJson(text, std::string_view(map).substr(0, n), f), FrameReadError) << n;
  }
  Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    std::string bad = text;
    bad[rng.Next() % bad.size()] = "{}[]\",:0-.e\\ntu"[rng.Next() % 16];
    try {
      FrameFromJson(bad, "", f);
      std::string again;
      FrameToJson(f, again);  // what reads writes again
      Frame twice;
      FrameFromJson(again, "", twice);
    } catch (const FrameReadError&) {}
  }
}

}  // namespace
}  // namespace mbl::record
