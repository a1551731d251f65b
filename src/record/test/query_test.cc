// Queries on recordings (record/query.h), on recordings the Recorder writes from made-up ticks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "record/query.h"
#include "record/recorder.h"

namespace mbl::record {
namespace {

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + std::to_string(getpid()) + "-" + name; }

// Rule 0 waits ("-"), the others act.
const char* kRules = R"([{"index":0,"action":"-","level":9,"line":1,"text":"- 9 1 STALE ; wait"},
                         {"index":1,"action":"MC","level":2,"line":2,"text":"MC 2 1 CAM_AHEAD"},
                         {"index":2,"action":"MX","level":1,"line":3,"text":"MX 1 0.5"},
                         {"index":3,"action":"MC","level":1,"line":4,"text":"MC 1 2 !CAM_AHEAD"}])";
const char* kMonitors = R"([{"name":"STALE","kind":"bool","slot":0,"unit":"","description":"","reads":[]},
                            {"name":"CAM_AHEAD","kind":"bool","slot":65,"unit":"","description":"","reads":[]},
                            {"name":"PSD_FRONT","kind":"scalar","slot":1,"unit":"mm","description":"","reads":[]},
                            {"name":"CAM_PAN","kind":"scalar","slot":0,"unit":"deg","description":"","reads":[]},
                            {"name":"LATER","kind":"scalar","slot":9,"unit":"s","description":"","reads":[]}])";

// Which rule each tick chooses (-1: none competed).
const std::vector<int> kChosen = {-1, 1, -1, 0, 0, 2, 2, -1, 1, 0, -1, 3, 3, 3, -1, -1, 0, 2, 1, -1};

Frame Tick(uint64_t i) {
  Frame f;
  f.index = i;
  f.time = 0.02 * static_cast<double>(i);
  f.true_pose = {0.005 * static_cast<double>(i), 1, 0.5};
  f.odometry = f.true_pose;
  f.interest = i >= 10;
  f.bools = {i % 2 ? 1u : 0u, 2u};  // STALE on odd ticks, CAM_AHEAD (slot 65) always
  f.bool_count = 70;
  f.scalars = {0.1f, 1645.5f};
  const int chosen = kChosen[i % kChosen.size()];
  Decision& d = f.decision;
  d.status.assign(4, RuleStatus::kNotApplicable);
  if (chosen >= 0) {
    d.status[static_cast<size_t>(chosen)] = RuleStatus::kChosen;
    d.SetWeight(chosen, 1.5);
    const int other = (chosen + 1) % 4;
    d.status[static_cast<size_t>(other)] = RuleStatus::kCompeting;
    d.SetWeight(other, 0.5);
    d.status[static_cast<size_t>((chosen + 2) % 4)] = RuleStatus::kZeroWeight;
    d.SetWeight((chosen + 2) % 4, 0);
    d.candidates = {std::min(chosen, other), std::max(chosen, other)};
    d.total_weight = 2;
    d.draw = 0.125;
    d.chosen = chosen;
    d.level = 1;
    d.competing = 2;
  }
  f.action = chosen < 0 ? "-" : std::vector<std::string>{"-", "MC", "MX", "MC"}[static_cast<size_t>(chosen)];
  f.interim = {"point", 0, {2.5, -1}, "MX", 0.1, 1};
  f.command = {0.4, 0, std::nullopt};
  return f;
}

// `n` ticks in chunks of a few frames each.
std::string Record(const std::string& name, uint64_t n, const std::function<void(Frame&)>& change = {}) {
  std::string path = Temp(name);
  RecorderOptions o;
  o.thread = false;
  o.images = false;
  o.chunk_size = 3000;
  Recorder recorder(path, o);
  for (uint64_t i = 0; i < n; ++i) {
    Frame f = Tick(i);
    if (change) change(f);
    recorder.Write(f);
  }
  recorder.Close();
  return path;
}

TEST(Query, FramesByNumberAndTime) {
  const std::string path = Record("index.mcap", 200);
  const mcap::McapReader r = mcap::McapReader::Open(path);
  ASSERT_GT(r.Chunks().size(), 5u);
  FrameIndex index(r);
  EXPECT_EQ(index.Count(), 200u);
  Frame f;
  for (uint64_t n = 0; n < 200; ++n) {
    const auto ref = index.AtNumber(n);
    ASSERT_TRUE(ref) << n;
    index.Read(*ref, f);
    EXPECT_EQ(f.index, n);
    const auto at = index.AtTime(LogTime(0.02 * static_cast<double>(n) + 0.01));  // between ticks: the one before
    ASSERT_TRUE(at);
    index.Read(*at, f);
    EXPECT_EQ(f.index, n);
    if (n > 0) {
      index.Read(*index.Previous(*ref), f);
      EXPECT_EQ(f.index, n - 1);
    }
    if (n < 199) {
      index.Read(*index.Next(*ref), f);
      EXPECT_EQ(f.index, n + 1);
    }
  }
  EXPECT_FALSE(index.AtNumber(200));
  EXPECT_FALSE(index.Previous(*index.First()));
  EXPECT_FALSE(index.Next(*index.AtNumber(199)));
  index.Read(*index.AtTime(LogTime(1e6)), f);
  EXPECT_EQ(f.index, 199u);
}

TEST(Query, ExplainsATick) {
  const std::string path = Record("explain.mcap", 40);
  const mcap::McapReader r = mcap::McapReader::Open(path);
  const auto rules = RulesFromJson(kRules);
  const auto monitors = MonitorsFromJson(kMonitors);
  FrameIndex index(r);
  // Tick 6 chose MX (rule 2); the decisions around it are tick 5 (MX) and tick 8 (MC).
  const Explanation e = Explain(index, *index.AtNumber(6), rules, monitors);
  EXPECT_EQ(e.frame.index, 6u);
  EXPECT_EQ(e.monitors_held, std::vector<std::string>{"CAM_AHEAD"});
  ASSERT_EQ(e.scalars.size(), 2u);  // LATER's slot is past the frame's scalars
  EXPECT_EQ(e.scalars.at("PSD_FRONT").value, 1645.5f);
  EXPECT_EQ(e.scalars.at("PSD_FRONT").unit, "mm");
  ASSERT_EQ(e.applicable.size(), 3u);
  EXPECT_EQ(e.applicable[0].index, 0);
  EXPECT_EQ(e.applicable[0].status, RuleStatus::kZeroWeight);
  EXPECT_EQ(e.applicable[1].rule->action, "MX");
  EXPECT_EQ(e.applicable[2].probability, 0.25);
  ASSERT_NE(e.Chosen(), nullptr);
  EXPECT_EQ(e.Chosen()->index, 2);
  EXPECT_EQ(e.Competing().size(), 2u);
  ASSERT_TRUE(e.previous_decision);
  EXPECT_EQ(e.previous_decision->frame, 5u);
  EXPECT_EQ(e.previous_decision->action, "MX");
  ASSERT_TRUE(e.next_decision);
  EXPECT_EQ(e.next_decision->frame, 8u);  // tick 7 chose nothing
  EXPECT_EQ(e.next_decision->rule, 1);
  // "-" rules are no decisions: after tick 8 comes tick 11 (9 waited).
  EXPECT_EQ(NeighbourDecision(index, *index.AtNumber(8), true, rules)->frame, 11u);
  EXPECT_EQ(NeighbourDecision(index, *index.AtNumber(1), false, rules), std::nullopt);
  EXPECT_EQ(NeighbourDecision(index, *index.AtNumber(8), true, rules, 2), std::nullopt);  // searched too few
  EXPECT_EQ(Explain(index, *index.AtNumber(0), rules, monitors).monitors_held.size(), 1u);
  EXPECT_EQ(Explain(index, *index.AtNumber(1), rules, monitors).monitors_held.size(), 2u);  // STALE too
}

TEST(Query, ExplanationJsonHasTheFramesNumbers) {
  // The frame's values in the explanation are as parsing its /frame message gives them.
  const std::string path = Record("explain-json.mcap", 20, [](Frame& f) {
    f.true_pose = {1.0 / 3.0, -0.0, 2};
    f.interim.heading = 1e-300;
    f.interim.point = {1e21, 123456789012345678.0};
    f.goal.distance = 0.1 + 0.2;
    f.command.camera_pan = -1.0471975511965976;
    f.scalars[1] = 0.3f;
  });
  const mcap::McapReader r = mcap::McapReader::Open(path);
  FrameIndex index(r);
  const auto ref = *index.AtNumber(12);
  const nlohmann::json j = ExplanationToJson(Explain(index, ref, RulesFromJson(kRules), MonitorsFromJson(kMonitors)));
  std::string text;
  Frame f;
  index.Read(ref, f);
  FrameToJson(f, text);
  const nlohmann::json parsed = nlohmann::json::parse(text);
  EXPECT_EQ(j["true_pose"].dump(), parsed["true_pose"].dump());
  EXPECT_EQ(j["odometry"].dump(), parsed["odometry"].dump());
  EXPECT_EQ(j["interim_goal"].dump(), parsed["interim"].dump());
  EXPECT_EQ(j["command"].dump(), parsed["command"].dump());
  EXPECT_EQ(j["goal_seen"].dump(), parsed["goal"].dump());
  for (const char* field : {"draw", "total_weight", "level", "action"})
    EXPECT_EQ(j[field], parsed["decision"][field]) << field;
  EXPECT_EQ(j["scalars"]["PSD_FRONT"]["value"].dump(), parsed["scalars"][1].dump());
  EXPECT_EQ(WeightsJson(f.decision).dump(), parsed["decision"]["weights"].dump());
  EXPECT_EQ(StatusLetters(f.decision), parsed["decision"]["status"]);
  EXPECT_EQ(j["chosen"]["text"], "MC 1 2 !CAM_AHEAD");
  EXPECT_EQ(j["previous_decision"]["frame"], 11);
  EXPECT_EQ(j["next_decision"]["frame"], 13);
  EXPECT_EQ(j["next_decision"]["action"], "MC");
}

TEST(Query, FrameNumbersAreWhatParsingTheTextGives) {
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const double u = rng.Uniform01();
    double v = 0;
    switch (i % 5) {
      case 0: v = std::ldexp(u, static_cast<int>(rng.Next() % 2100) - 1050); break;
      case 1: v = std::round((u - 0.5) * 1e6); break;
      case 2: v = std::round(u * 1e20) * (rng.Next() % 2 ? 1 : -1); break;
      case 3: v = (u - 0.5) * 100; break;
      case 4: v = i % 3 == 0 ? -0.0 : i % 3 == 1 ? std::numeric_limits<double>::infinity() : NAN; break;
    }
    std::string text;
    AppendDouble(text, v);
    ASSERT_EQ(FrameNumber(v).dump(), nlohmann::json::parse(text).dump()) << text;
    const auto f = static_cast<float>(v);
    Frame frame;
    frame.scalars = {f};
    FrameToJson(frame, text);
    const nlohmann::json parsed = nlohmann::json::parse(text)["scalars"][0];
    ASSERT_EQ(FrameNumber(f).dump(), parsed.dump()) << text;
    if (std::isfinite(f)) {
      ASSERT_EQ(FrameDouble(f), parsed.get<double>());
    }
  }
}

TEST(Query, RuleSpans) {
  const std::string path = Record("spans.mcap", static_cast<uint64_t>(kChosen.size()));
  const mcap::McapReader r = mcap::McapReader::Open(path);
  const auto rules = RulesFromJson(kRules);
  auto spans = [&](const std::vector<bool>& wanted) {
    std::string out;
    for (const RuleSpan& s : RuleSpans(r, rules, wanted)) {
      out += std::to_string(s.rule) + ":" + std::to_string(s.first_frame) + "-" + std::to_string(s.last_frame) + " ";
    }
    return out;
  };
  // kChosen = -1, 1, -1, 0, 0, 2, 2, -1, 1, 0, -1, 3, 3, 3, -1, -1, 0, 2, 1, -1: a rule stays in
  // control through ticks without a choice and "-" ticks until another rule is chosen.
  EXPECT_EQ(spans({false, true, false, false}), "1:1-4 1:8-10 1:18-19 ");
  EXPECT_EQ(spans({false, false, true, false}), "2:5-7 2:17-17 ");
  EXPECT_EQ(spans({false, true, false, true}), "1:1-4 1:8-10 3:11-16 1:18-19 ");
  EXPECT_EQ(spans({true, false, false, false}), "0:3-4 0:9-9 0:16-16 ");  // runs of "-" ticks
  const nlohmann::json j = RuleSpansToJson(RuleSpans(r, rules, {false, false, true, false}), rules);
  EXPECT_EQ(j["spans"][0]["action"], "MX");
  EXPECT_DOUBLE_EQ(j["spans"][0]["end_s"].get<double>(), 0.14);
  EXPECT_NEAR(j["total_s"].get<double>(), 0.04, 1e-12);
}

TEST(Query, PathPiecesAndRotations) {
  // Straight on at 6 mm a tick (points at least 1 cm apart: every other tick), an area of
  // interest from tick 10, then at 0.5 m a turn on the spot of 0.1 rad a tick from tick 20 to 29.
  const std::string path = Record("path.mcap", 30, [](Frame& f) {
    const double i = static_cast<double>(f.index);
    f.true_pose = f.index < 20 ? Pose2{0.006 * i, 1, 0.5} : Pose2{0.5, 1, 0.5 + 0.1 * (i - 19)};
  });
  const RecordedPath p = ExtractPath(mcap::McapReader::Open(path));
  ASSERT_EQ(p.pieces.size(), 2u);
  EXPECT_FALSE(p.pieces[0].interest);
  EXPECT_TRUE(p.pieces[1].interest);
  ASSERT_EQ(p.pieces[0].points.size(), 6u);  // ticks 0, 2, 4, 6, 8 and the join at 10
  EXPECT_DOUBLE_EQ(p.pieces[0].points.back().x, 0.06);
  EXPECT_DOUBLE_EQ(p.pieces[1].points.front().x, 0.06);
  EXPECT_DOUBLE_EQ(p.pieces[1].points.back().x, 0.5);
  ASSERT_EQ(p.rotations.size(), 1u);
  EXPECT_NEAR(p.rotations[0].turned, 0.9, 1e-12);  // from tick 20's heading to tick 29's
  EXPECT_DOUBLE_EQ(p.rotations[0].at.x, 0.5);
}

TEST(Query, BadInputIsAnErrorNamingWhatIsWrong) {
  const std::string path = Temp("bad-frame.mcap");
  {
    mcap::McapWriter w(path);
    const uint16_t channel = w.AddChannel(std::string(kFrameTopic), "json", 0);
    std::string text;
    FrameToJson(Tick(0), text);
    w.Write(channel, 0, text);
    FrameToJson(Tick(1), text);
    w.Write(channel, 20'000'000, text.replace(text.find("\"pixels\":0"), 10, "\"pixels\":\"many\""));
    w.Close();
  }
  const mcap::McapReader r = mcap::McapReader::Open(path);
  try {
    ForEachFrame(r, [](const Frame&) { return true; });
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": /frame message: goal.pixels: expected an integer (log time 0.020 s)");
  }
  FrameIndex index(r);
  Frame f;
  index.Read(*index.AtNumber(0), f);
  EXPECT_THROW(index.Read(*index.AtNumber(1), f), InputError);
  EXPECT_THROW(ExtractPath(r), InputError);

  auto error = [](std::string_view text, bool rules) {
    try {
      rules ? (void)RulesFromJson(text) : (void)MonitorsFromJson(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("[{", true), "not valid JSON");
  EXPECT_EQ(error("{}", true), "not a JSON array");
  EXPECT_EQ(error(R"([{"action":"-","level":1,"text":"x"},{"action":"MC","text":"y"}])", true), "[1].level: missing");
  EXPECT_EQ(error(R"([{"action":"-","level":1.5,"text":"x"}])", true), "[0].level: expected an integer");
  EXPECT_EQ(error(R"([{"name":"A","kind":"bool","slot":0,"unit":7}])", false), "[0].unit: expected a string");
  EXPECT_EQ(error(kRules, true), "");
  EXPECT_EQ(error(kMonitors, false), "");
}

}  // namespace
}  // namespace mbl::record
