// `mbl run --record`, `mbl why`, `mbl path`, `mbl replay` end to end (the mbl binary).
#include <gtest/gtest.h>

#include <cmath>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "run_mbl.h"  // (same folder: these tests link no mbl library)

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "record/frame.h"
#include "record/mcap.h"
#include "record/recorder.h"

namespace {

using Result = mbl::test::MblResult;
const std::string& kMbl = mbl::test::MblPath();
Result Mbl(const std::string& args) { return mbl::test::RunMbl(args); }

// Per process: ctest runs the tests of this file as parallel processes, and a shared recording
// rewritten by one while another reads it (mmap) would crash the reader.
std::string Temp(const std::string& name) { return mbl::test::TempPath(name); }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// One short recorded run shared by the tests.
const std::string& Recording() {
  static const std::string path = [] {
    std::string p = Temp("run.mcap");
    const Result r = Mbl("run --time-limit 20 --seed 3 --json --record " + p);
    EXPECT_TRUE(r.code == 0 || r.code == 1) << r.out;
    return p;
  }();
  return path;
}

TEST(RecordCli, WhyExplainsATick) {
  const Result r = Mbl("why " + Recording() + " --time 5 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame"], 250);  // 20 ms ticks
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 5.0);
  for (const char* field : {"monitors_held", "scalars", "applicable", "competing", "chosen", "draw", "interim_goal",
                            "command", "status", "previous_decision", "next_decision"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  double p = 0;
  for (const auto& rule : j["competing"]) p += rule["probability"].get<double>();
  if (!j["competing"].empty()) {
    EXPECT_NEAR(p, 1.0, 1e-9);
    EXPECT_EQ(j["chosen"]["status"], "chosen");
  }
  EXPECT_EQ(Mbl("why " + Recording() + " --frame 250 --json").out, r.out);
  const Result text = Mbl("why " + Recording() + " --frame 0");
  EXPECT_EQ(text.code, 0) << text.out;
  EXPECT_NE(text.out.find("frame 0 at t = "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("monitors held:"), std::string::npos) << text.out;
}

TEST(RecordCli, WhyRuleListsSpans) {
  const Result r = Mbl("why " + Recording() + " --rule MC --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  double total = 0;
  for (const auto& s : j["spans"]) {
    EXPECT_EQ(s["action"], "MC");
    EXPECT_LE(s["start_s"].get<double>(), s["end_s"].get<double>());
    total += s["end_s"].get<double>() - s["start_s"].get<double>();
  }
  EXPECT_DOUBLE_EQ(total, j["total_s"].get<double>());
  EXPECT_EQ(Mbl("why " + Recording() + " --rule 2").code, 0);
  EXPECT_EQ(Mbl("why " + Recording() + " --rule NOSUCH").code, 2);
  EXPECT_EQ(Mbl("why " + Recording() + " --rule 9999").code, 2);
}

TEST(RecordCli, PathDrawsTheRun) {
  const std::string svg = Temp("path.svg");
  const Result r = Mbl("path " + Recording() + " -o " + svg);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string text = ReadAll(svg);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("<polyline"), std::string::npos);
  EXPECT_NE(text.find("<line"), std::string::npos) << "walls";
}

// One version everywhere: `mbl --version`, the recording's metadata (the CMake package's is
// checked by examples/hello-module's version_agrees test).
TEST(RecordCli, TheRecordingNamesTheVersionAndTheModule) {
  using namespace mbl;
  const mcap::McapReader r = mcap::McapReader::Open(Recording());
  const auto meta = r.FindMetadata(record::kRunMetadata);
  ASSERT_TRUE(meta);
  std::string version = Mbl("--version").out;
  version.erase(version.find_last_not_of('\n') + 1);
  EXPECT_EQ(meta->metadata.at("mbl_version"), version);
  EXPECT_EQ(meta->metadata.at("module"), "find_goal");
}

// Every frame of a real run reads back (record::FrameFromJson) and writes again to the same bytes,
// its map too.
TEST(RecordCli, EveryRecordedFrameReadsBackBitForBit) {
  using namespace mbl;
  const mcap::McapReader r = mcap::McapReader::Open(Recording());
  const uint16_t frame_channel = r.FindChannel(record::kFrameTopic)->id;
  const uint16_t map_channel = r.FindChannel(record::kMapTopic)->id;
  std::map<uint64_t, std::string> frames, maps;  // by log time
  r.AllMessages([&](const mcap::Message& m) {
    if (m.channel_id == frame_channel) frames[m.log_time] = m.data;
    if (m.channel_id == map_channel) maps[m.log_time] = m.data;
    return true;
  });
  ASSERT_GT(frames.size(), 900u);
  ASSERT_GT(maps.size(), 90u);
  record::Frame f;
  std::string text, map;
  size_t with_map = 0, chosen = 0;
  for (const auto& [t, recorded] : frames) {
    const auto m = maps.find(t);
    const std::string recorded_map = m == maps.end() ? "" : m->second;
    ASSERT_NO_THROW(record::FrameFromJson(recorded, recorded_map, f)) << recorded;
    record::FrameToJson(f, text);
    ASSERT_EQ(text, recorded);
    if (!recorded_map.empty()) {
      record::MapToCdr(f, map);
      ASSERT_EQ(map, recorded_map);
      ++with_map;
    }
    chosen += f.decision.chosen >= 0;
  }
  EXPECT_EQ(with_map, maps.size());
  EXPECT_GT(chosen, 10u);
}

// A table's own monitors run with the navigation module: recorded in every frame like the
// built-in ones (with their definitions in the recording), explained by `why`, and replayed bit
// for bit from the recording alone.
TEST(RecordCli, TableDefinedMonitorsAreRecordedExplainedAndReplayed) {
  const std::string table = Temp("own-monitors.mbt");
  {
    std::ofstream out(table);
    out << ReadAll(std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt")
        << "monitor SIDE_GAP = abs(PSD_LEFT - PSD_RIGHT) ; how far off-centre\n"
           "monitor WALL_NEAR = PSD_FRONT < 400 & !PURSUING\n"
           "monitor OPEN_SIDE = PSD_LEFT >= 2000 | PSD_RIGHT >= 2000\n"
           "STOP -10 0 WALL_NEAR OPEN_SIDE ; weight 0: shown, never drawn\n";
  }
  const std::string p = Temp("own-monitors.mcap");
  const Result run = Mbl("run --time-limit 10 --seed 3 --rules " + table + " --record " + p);
  ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
  int open_side = 0;
  for (const double t : {1.0, 3.0, 5.0, 7.0, 9.0}) {
    const Result why = Mbl("why " + p + " --time " + std::to_string(t) + " --json");
    ASSERT_EQ(why.code, 0) << why.out;
    const auto j = nlohmann::json::parse(why.out);
    const auto& s = j["scalars"];
    ASSERT_TRUE(s.contains("SIDE_GAP")) << s;
    EXPECT_NEAR(s["SIDE_GAP"]["value"].get<double>(),
                std::fabs(s["PSD_LEFT"]["value"].get<double>() - s["PSD_RIGHT"]["value"].get<double>()), 1e-3);
    const auto& held = j["monitors_held"];
    const bool open = std::find(held.begin(), held.end(), "OPEN_SIDE") != held.end();
    EXPECT_EQ(open, s["PSD_LEFT"]["value"].get<double>() >= 2000 || s["PSD_RIGHT"]["value"].get<double>() >= 2000);
    open_side += open;
  }
  EXPECT_GT(open_side, 0);  // (the run does pass open sides: the monitor is not trivially false)
  const Result replay = Mbl("replay " + p + " --verify");
  EXPECT_EQ(replay.code, 0) << replay.out;
  EXPECT_NE(replay.out.find("match the recording bit for bit"), std::string::npos) << replay.out;
  // Without the table's monitors the same seed drives the same run: they only observe here.
  const Result plain = Mbl("run --time-limit 10 --seed 3 --json");
  const Result own = Mbl("run --time-limit 10 --seed 3 --json --rules " + table);
  const auto a = nlohmann::json::parse(plain.out.substr(plain.out.find('{')));
  const auto b = nlohmann::json::parse(own.out.substr(own.out.find('{')));
  EXPECT_EQ(a["decisions"], b["decisions"]);
  EXPECT_EQ(a["path_length_m"], b["path_length_m"]);
  EXPECT_EQ(a["belief_error_m"], b["belief_error_m"]);
}

TEST(RecordCli, ReplayMatchesBitForBit) {
  const Result r = Mbl("replay " + Recording() + " --verify");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("match the recording bit for bit"), std::string::npos) << r.out;
}

// Noise comes from the run's seeded generator and the profile is in the recording: a noisy run
// replays bit for bit, and its odometry is not its true pose.
TEST(RecordCli, ANoisyRunReplaysBitForBit) {
  const std::string p = Temp("noisy.mcap");
  const Result run = Mbl("run --time-limit 20 --seed 3 --noise realistic --noise-scale 1.5 --record " + p);
  ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
  const Result r = Mbl("replay " + p + " --verify");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("match the recording bit for bit"), std::string::npos) << r.out;
  const auto drift = [](const nlohmann::json& j) {
    return std::hypot(j["odometry"][0].get<double>() - j["true_pose"][0].get<double>(),
                      j["odometry"][1].get<double>() - j["true_pose"][1].get<double>());
  };
  const std::string q = Temp("ideal.mcap");
  const Result exact = Mbl("run --time-limit 20 --seed 3 --noise ideal --record " + q);
  ASSERT_TRUE(exact.code == 0 || exact.code == 1) << exact.out;
  const double noisy = drift(nlohmann::json::parse(Mbl("why " + p + " --time 15 --json").out));
  const double ideal = drift(nlohmann::json::parse(Mbl("why " + q + " --time 15 --json").out));
  EXPECT_LT(ideal, 0.003);  // encoder quantisation only
  EXPECT_GT(noisy, ideal);
}

// A scene's noise file sets the realistic figures: `base: ideal` and nothing else drives as
// exactly as --noise ideal; the file is attached, so the recording replays without it.
TEST(RecordCli, AScenesNoiseFileIsUsedAndRecorded) {
  const std::string dir = Temp("noise-scene");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/exact.yaml") << "base: ideal\n";
  std::ofstream(dir + "/exact.sim") << "maze " << MBL_SOURCE_DIR << "/worlds/warehouse.maz\nnoise exact.yaml\n"
                                    << "can 2340 1980 0\nrobi S4Y\n";
  const std::string p = Temp("noise-scene.mcap");
  const Result run = Mbl("run " + dir + "/exact.sim --time-limit 20 --seed 3 --noise realistic --record " + p);
  ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
  const nlohmann::json at = nlohmann::json::parse(Mbl("why " + p + " --time 15 --json").out);
  EXPECT_LT(std::hypot(at["odometry"][0].get<double>() - at["true_pose"][0].get<double>(),
                       at["odometry"][1].get<double>() - at["true_pose"][1].get<double>()),
            0.003);  // encoder quantisation only
  std::filesystem::remove_all(dir);
  const Result r = Mbl("replay " + p + " --verify");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(RecordCli, BadNoiseOptionsAreErrors) {
  for (const char* bad : {"--noise noisy", "--noise-scale -1", "--noise-scale nan", "--noise-scale 1e300"}) {
    const Result r = Mbl(std::string("run --time-limit 1 ") + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
  }
}

// The camera as its true view by default (no pixels: exact, and nearly free to write), its
// noise-free render, or JPEG or raw pixels as sensed on request; the edge image raw with pixels.
TEST(RecordCli, TheCameraIsRecordedAsViewRenderJpegOrRaw) {
  std::map<std::string, uint64_t> sizes;
  for (const std::string format : {"", "view", "render", "jpeg", "raw"}) {
    const std::string p = Temp("camera-" + format + ".mcap");
    const Result run =
        Mbl("run --time-limit 10 --seed 3 --record " + p + (format.empty() ? "" : " --record-camera " + format));
    ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
    const auto reader = mbl::mcap::McapReader::Open(p);
    uint64_t bytes = 0, images = 0;
    for (size_t c = 0; c < reader.Chunks().size(); ++c) bytes += reader.Chunks()[c].compressed_size;
    sizes[format] = bytes;
    const bool view = format.empty() || format == "view";
    const bool render = format == "render";
    const auto* camera = reader.FindChannel(render ? mbl::record::kCameraRenderTopic : mbl::record::kCameraTopic);
    const auto* edges = reader.FindChannel(mbl::record::kEdgesTopic);
    ASSERT_TRUE(camera && edges) << format;
    for (size_t c = 0; c < reader.Chunks().size(); ++c)
      images += reader.MessageCountIn(c, camera->id) + reader.MessageCountIn(c, edges->id);
    if (view) {
      EXPECT_EQ(images, 0u) << format << ": no pixels";
      continue;
    }
    EXPECT_EQ(images, 2u * 101) << format << ": a camera image and its edges at 10 Hz";
    EXPECT_EQ(reader.FindChannel(render ? mbl::record::kCameraTopic : mbl::record::kCameraRenderTopic), nullptr);
    EXPECT_EQ(reader.Schemas().at(camera->schema_id).name,
              format == "jpeg" ? "sensor_msgs/msg/CompressedImage" : "sensor_msgs/msg/Image")
        << format;
    EXPECT_EQ(reader.Schemas().at(edges->schema_id).name, "sensor_msgs/msg/Image");
  }
  EXPECT_EQ(sizes[""], sizes["view"]);
  EXPECT_LT(sizes["view"], sizes["render"]);
  EXPECT_LT(sizes["render"], sizes["jpeg"]);  // in the file: renders compress, noise does not
  EXPECT_LT(sizes["jpeg"] * 5, sizes["raw"]);
  const Result bad = Mbl("run --time-limit 1 --record " + Temp("bad.mcap") + " --record-camera png");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--record-camera"), std::string::npos) << bad.out;
}

// mbl export makes the camera images and edges of a recording that keeps views, the same
// pixels a raw recording of the run keeps, and a copy that replays as the original does, its
// map as foxglove.LaserScan.
TEST(RecordCli, ExportMakesTheCameraImagesAgain) {
  const std::string view = Temp("export-view.mcap"), raw = Temp("export-raw.mcap"), out = Temp("export-out.mcap");
  for (const auto& [path, format] : {std::pair{view, "view"}, std::pair{raw, "raw"}}) {
    const Result run =
        Mbl("run --time-limit 10 --seed 5 --camera-latency 0.04 --record " + path + " --record-camera " + format);
    ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
  }
  const Result exported = Mbl("export " + view + " -o " + out + " --camera raw");
  ASSERT_EQ(exported.code, 0) << exported.out;
  const auto images = [](const std::string& path, std::string_view topic) {
    const auto reader = mbl::mcap::McapReader::Open(path);
    std::map<uint64_t, std::string> messages;
    const auto* c = reader.FindChannel(topic);
    if (c) {
      reader.AllMessages(
          [&](const mbl::mcap::Message& m) {
            messages[m.log_time] = m.data;
            return true;
          },
          c->id);
    }
    return messages;
  };
  for (const std::string_view topic : {mbl::record::kCameraTopic, mbl::record::kEdgesTopic, mbl::record::kFrameTopic}) {
    const auto mine = images(out, topic), theirs = images(raw, topic);
    EXPECT_GT(mine.size(), 90u) << topic;
    EXPECT_TRUE(mine == theirs) << topic << ": " << mine.size() << " messages, the raw recording " << theirs.size();
  }
  const auto reader = mbl::mcap::McapReader::Open(out);
  const auto* map = reader.FindChannel(mbl::record::kMapTopic);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->message_encoding, "json");
  EXPECT_EQ(reader.Schemas().at(map->schema_id).name, "foxglove.LaserScan");
  EXPECT_EQ(Mbl("replay " + out + " --verify").code, 0);
  const Result again = Mbl("export " + raw + " -o " + Temp("export-again.mcap"));
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("keeps its camera images already"), std::string::npos) << again.out;
  const Result nowhere = Mbl("export " + view + " -o /nonexistent/copy.mcap");
  EXPECT_EQ(nowhere.code, 2) << nowhere.out;
  EXPECT_NE(nowhere.out.find("/nonexistent/copy.mcap.part"), std::string::npos) << nowhere.out;
}

// A plan runs through the same loop as a run: recorded, explained and replayed alike, its
// frames naming the step in control.
TEST(RecordCli, APlanIsRecordedExplainedAndReplayed) {
  const std::string p = Temp("plan.mcap");
  const std::string recipe = Temp("plan.yaml");
  std::ofstream(recipe) << "steps:\n  - module: find_goal\n    time_limit_s: 4\n    on_failure: skip\n"
                           "  - module: return_to_start\n    time_limit_s: 4\n";
  const Result plan = Mbl("plan " + recipe + " --json --record " + p);
  ASSERT_TRUE(plan.code == 0 || plan.code == 1) << plan.out;
  const auto outcomes = nlohmann::json::parse(plan.out)["steps"];
  ASSERT_EQ(outcomes.size(), 2u) << plan.out;
  const double second = outcomes[1]["start_time_s"].get<double>();

  const Result early = Mbl("why " + p + " --time 1 --json");
  ASSERT_EQ(early.code, 0) << early.out;
  const Result late = Mbl("why " + p + " --time " + std::to_string(second + 1) + " --json");
  ASSERT_EQ(late.code, 0) << late.out;
  // The frames themselves say which module was in control.
  auto reader = mbl::mcap::McapReader::Open(p);
  std::map<std::string, int> modules;
  reader.AllMessages(
      [&](const mbl::mcap::Message& m) {
        ++modules[nlohmann::json::parse(m.data)["module"].get<std::string>()];
        return true;
      },
      reader.FindChannel("/frame")->id);
  EXPECT_GE(modules["find_goal"], 200);      // its 4 s at 50 Hz
  EXPECT_GE(modules["return_to_start"], 1);  // (it may be there already)
  EXPECT_EQ(modules.size(), 2u);

  const Result replay = Mbl("replay " + p + " --verify --json");
  ASSERT_EQ(replay.code, 0) << replay.out;
  EXPECT_EQ(nlohmann::json::parse(replay.out)["verified"], true) << replay.out;
  EXPECT_EQ(Mbl("path " + p + " -o " + Temp("plan.svg")).code, 0);
}

TEST(RecordCli, ReplayFindsTheFirstDivergence) {
  // Copies of the recording with one message of frame 100 changed: replay --verify names that frame.
  using namespace mbl::mcap;
  const McapReader recording = McapReader::Open(Recording());
  const auto copy = [&](const std::string& name, const std::string& topic, const auto& change, const McapReader& in) {
    std::string changed = Temp(name);
    McapWriter out(changed);
    std::map<uint16_t, uint16_t> schema_ids, channel_ids;
    for (const auto& [id, s] : in.Schemas()) schema_ids[id] = out.AddSchema(s.name, s.encoding, s.data);
    for (const auto& [id, c] : in.Channels()) {
      channel_ids[id] =
          out.AddChannel(c.topic, c.message_encoding, c.schema_id ? schema_ids[c.schema_id] : 0, c.metadata);
    }
    for (const Attachment& a : in.Attachments()) out.AddAttachment(a.name, a.media_type, a.data);
    for (const Metadata& m : in.AllMetadata()) out.AddMetadata(m.name, m.metadata);
    const uint16_t channel = in.FindChannel(topic)->id;
    in.AllMessages([&](const Message& m) {
      std::string data(m.data);
      if (m.channel_id == channel && m.log_time == 2000000000ull) change(data);  // frame 100, t = 2 s
      out.Write(channel_ids[m.channel_id], m.log_time, data);
      return true;
    });
    out.Close();
    return changed;
  };
  const auto replace_number = [](std::string& data, const std::string& key, const std::string& value) {
    const size_t at = data.find(key) + key.size();
    data.replace(at, data.find(',', at) - at, value);
  };
  const std::string command = copy(
      "changed.mcap", "/frame",
      [&](std::string& data) { replace_number(data, "\"command\":{\"v\":", "9.5"); },  // a different speed
      recording);
  Result r = Mbl("replay " + command + " --verify");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("100 frames match; first divergence: frame 100 at t = 2.00 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/command/v"), std::string::npos) << r.out;
  // The camera's view (what its images are made from), and the map's bins.
  const std::string view = copy(
      "changed-view.mcap", "/frame", [&](std::string& data) { replace_number(data, "\"view\":{\"x\":", "0.5"); },
      recording);
  r = Mbl("replay " + view + " --verify");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("/camera/view/x"), std::string::npos) << r.out;
  const std::string map = copy(
      "changed-map.mcap", "/map", [](std::string& data) { data[4 + 16 + 4 * 10] ^= 1; }, recording);
  r = Mbl("replay " + map + " --verify");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("frame 100 at t = 2.00 s differs (/map)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/ranges/10"), std::string::npos) << r.out;
  // A recorded camera render is compared pixel for pixel.
  const std::string renders = Temp("renders.mcap");
  ASSERT_EQ(Mbl("run --time-limit 3 --seed 1 --record " + renders + " --record-camera render").code, 1);
  const std::string render = copy(
      "changed-render.mcap", "/camera/render",
      [](std::string& data) { data[data.size() - 1000] = static_cast<char>(data[data.size() - 1000] ^ 1); },
      McapReader::Open(renders));
  r = Mbl("replay " + render + " --verify");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("100 frames match; first divergence: frame 100 at t = 2.00 s differs (/camera/render)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("1 of 57600 bytes of the pixels differ"), std::string::npos) << r.out;
}

TEST(RecordCli, BadRecordingsAreErrors) {
  const std::string junk = Temp("junk.mcap");
  std::ofstream(junk) << "not an mcap file at all";
  Result r = Mbl("why " + junk + " --time 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(junk + ": byte 0: not an MCAP file"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("why /nonexistent.mcap --time 1").code, 2);
  r = Mbl("why " + Recording());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--time"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("why " + Recording() + " --frame 99999999").code, 2);
  EXPECT_EQ(Mbl("replay " + junk + " --verify").code, 2);
  EXPECT_EQ(Mbl("run --time-limit 1 --controller wall-follower --record " + Temp("x.mcap")).code, 2);
  // A corrupted chunk (a byte in the middle of its compressed records): an error naming the
  // byte, never a crash (zstd's content checksum finds it).
  std::string bytes = ReadAll(Recording());
  const auto chunks = mbl::mcap::McapReader::Open(Recording()).Chunks();
  ASSERT_FALSE(chunks.empty());
  const auto& chunk = chunks[chunks.size() / 2];
  const size_t at = chunk.chunk_start_offset + chunk.chunk_length - chunk.compressed_size / 2;
  bytes[at] = static_cast<char>(bytes[at] ^ 0x5A);
  const std::string bad = Temp("bad.mcap");
  std::ofstream(bad, std::ios::binary) << bytes;
  r = Mbl("why " + bad + " --rule MC");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("byte"), std::string::npos) << r.out;
}

// A recording whose rule table attachment does not parse: the error names the recording and
// the attachment (it named a temporary copy, /tmp/mbl-replay-XXXX/rules.mbt, before).
TEST(RecordCli, ABadAttachmentIsNamedInTheRecording) {
  namespace mcap = mbl::mcap;
  const mcap::McapReader good = mcap::McapReader::Open(Recording());
  const std::string bad = Temp("bad-attachment.mcap");
  {
    mcap::McapWriter w(bad);
    std::map<uint16_t, uint16_t> schemas, channels;
    for (const auto& [id, schema] : good.Schemas())
      schemas[id] = w.AddSchema(schema.name, schema.encoding, schema.data);
    for (const auto& [id, channel] : good.Channels()) {
      channels[id] = w.AddChannel(channel.topic, channel.message_encoding,
                                  channel.schema_id ? schemas[channel.schema_id] : 0, channel.metadata);
    }
    for (const mcap::Attachment& a : good.Attachments()) {
      w.AddAttachment(a.name, a.media_type,
                      a.name == "rules.mbt" ? std::string("- 10 1 ; wait\nGO 1 x ; a bad weight\n") : a.data);
    }
    for (const mcap::Metadata& m : good.AllMetadata()) w.AddMetadata(m.name, m.metadata);
    good.AllMessages([&](const mcap::Message& m) {
      w.Write(channels[m.channel_id], m.log_time, m.data, m.publish_time);
      return true;
    });
    w.Close();
  }
  const Result r = Mbl("replay " + bad + " --verify");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad + " (attachment rules.mbt):2:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("mbl-replay-"), std::string::npos) << r.out;
}

// `mbl run --record` killed with SIGKILL: why and replay still read the complete chunks.
TEST(RecordCli, SigkilledRecordingIsReadable) {
  const std::string rec = Temp("killed.mcap");
  unlink(rec.c_str());
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    // A scene without a goal at 20x real time: the run cannot succeed before it is killed.
    const std::string scene = std::string(MBL_SOURCE_DIR) + "/worlds/warehouse.maz";
    execl(kMbl.c_str(), kMbl.c_str(), "run", scene.c_str(), "--time-limit", "3600", "--seed", "5", "--speed", "20",
          "--json", "--record", rec.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until a few chunks of frames are on disk (a chunk at least every 10 s simulated = 0.5 s
  // here; the camera's noisy images, in chunks of their own, fill ~0.2 MB a simulated second).
  struct stat st {};
  for (int i = 0; i < 600 && (stat(rec.c_str(), &st) != 0 || st.st_size < 5'000'000); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed: exit " << WEXITSTATUS(status) << ", "
                                   << st.st_size << " bytes";
  Result r = Mbl("why " + rec + " --frame 10 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame"], 10);
  EXPECT_TRUE(j.contains("truncated_recording"));
  r = Mbl("replay " + rec + " --verify");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("cut off"), std::string::npos) << r.out;
}

}  // namespace
