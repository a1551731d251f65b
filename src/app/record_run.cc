#include "app/record_run.h"

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/file.h"
#include "learn/qtable.h"
#include "nav/nav_config.h"
#include "nav/nav_monitors.h"
#include "sim/builtin_files.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"

namespace mbl::app {

namespace {

const char* GoalKindText(GoalKind kind) {
  switch (kind) {
    case GoalKind::kNone: return "none";
    case GoalKind::kHeading: return "heading";
    case GoalKind::kPoint: return "point";
  }
  return "none";
}

std::string Exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double ParseExact(const mcap::KeyValues& meta, const std::string& key, const std::string& file) {
  const auto it = meta.find(key);
  double v = 0;
  if (it == meta.end() || std::from_chars(it->second.data(), it->second.data() + it->second.size(), v).ec != std::errc()) {
    throw InputError({file, 0, 0}, "recording metadata mbl.run lacks a numeric '" + key + "'");
  }
  return v;
}

/// A file's text: built-in files by their path after "builtin:", others from disk.
std::optional<std::string> ReadRunFile(const std::string& name) {
  if (name.rfind(kBuiltinPrefix, 0) == 0) {
    const auto text = BuiltinFile(std::string_view(name).substr(kBuiltinPrefix.size()));
    if (text) return std::string(*text);
    return std::nullopt;
  }
  std::ifstream in(name, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Required(const std::optional<std::string>& text, const std::string& name) {
  if (!text) throw InputError({name, 0, 0}, "cannot read file to attach it to the recording");
  return *text;
}

}  // namespace

void CaptureFrame(uint64_t index, const SimRobot& robot, const NavigationModule& nav, const SensorData& data,
                  const Command& command, record::Frame& f) {
  f.index = index;
  f.time = data.time;
  f.true_pose = robot.TruePose();
  f.odometry = data.odometry;
  f.psd = data.psd;
  f.camera_pan = data.camera_pan;
  f.ticks_left = data.ticks_left;
  f.ticks_right = data.ticks_right;
  if (data.camera) {
    const CameraFrame& c = *data.camera;
    f.camera = record::FrameCamera{c.time, c.index, c.pan, c.tilt, c.image.width, c.image.height};
  } else {
    f.camera.reset();
  }
  const Perception& p = nav.GetPerception();
  const SpatialMap& map = p.Map();
  f.map.range_mm = map.RangeMm();
  for (int i = 0; i < kBins; ++i) {
    f.map.source[i] = static_cast<uint8_t>(map.Sources()[i]);
  }
  f.map.age_mm = map.AgeMm();
  f.map.accessible_mm = map.AccessibleMm();
  f.map.interest_mm = map.InterestMm();
  f.map.unknown = map.UnknownBins();
  f.interest = map.AnyInterest();
  f.goal = p.Goal();
  const MonitorValues& v = nav.Values();
  f.bools.assign(v.words().begin(), v.words().end());
  f.bool_count = nav.Schema().bool_count();
  f.scalars.assign(v.scalars().begin(), v.scalars().end());
  f.decision = nav.LastDecision();
  f.action = nav.GetSelector().ChosenAction(f.decision);
  const InterimGoal& g = nav.State().goal;
  f.interim.kind = GoalKindText(g.kind);
  f.interim.heading = g.heading;
  f.interim.point = g.point;
  f.interim.action = g.action;
  f.interim.set_time = g.set_time;
  f.interim.speed = g.speed;
  f.command = command;
  f.status = StatusName(nav.Status());
  f.reason = ReasonName(nav.Reason());
}

RunRecorder::RunRecorder(const std::string& path, const SceneArgs& scene, const WorldModel& world,
                         const RunOptions& options)
    : path_(path), recorder_([&]() -> const std::string& {
        if (options.controller != "rules") {
          throw InputError({"--record", 0, 0}, "only the rules controller is recorded (got --controller " +
                                                   options.controller + ")");
        }
        return path;
      }()) {
  // Everything needed to run again: the scene's files under their own names, the robot file,
  // the rule table and config, and the run's settings.
  std::vector<std::string> attached;
  for (const std::string& file : world.files) {
    if (std::find(attached.begin(), attached.end(), file) != attached.end()) continue;
    recorder_.Attach(file, "text/plain", Required(ReadRunFile(file), file));
    attached.push_back(file);
  }
  const std::string robot = world.robot.source;
  if (!robot.empty() && std::find(attached.begin(), attached.end(), robot) == attached.end()) {
    if (const auto text = ReadRunFile(robot)) recorder_.Attach(robot, "text/plain", *text);
  }
  const std::string rules_name = options.rules.empty() ? std::string(kBuiltinPrefix) + "tables/navigation.mbt" : options.rules;
  const std::string config_name =
      options.config.empty() ? std::string(kBuiltinPrefix) + "tables/navigation.yaml" : options.config;
  recorder_.Attach(kRulesAttachment, "text/plain", Required(ReadRunFile(rules_name), rules_name));
  recorder_.Attach(kConfigAttachment, "application/yaml", Required(ReadRunFile(config_name), config_name));
  const std::string qtable_name = options.driver == "learned" ? DriverTableName(options) : "";
  if (!qtable_name.empty()) {
    recorder_.Attach(kQTableAttachment, "application/octet-stream", Required(ReadRunFile(qtable_name), qtable_name));
  }

  // For `mbl why`: the rules and monitors by index and slot.
  const RuleTable table = LoadNavigationTable(options.rules);
  nlohmann::json rules = nlohmann::json::array();
  for (int r = 0; r < table.size(); ++r) {
    rules.push_back({{"index", r},
                     {"action", table.rule(r).action},
                     {"level", table.rule(r).level},
                     {"line", table.line_of(r)},
                     {"text", FormatRule(table.rule(r))}});
  }
  recorder_.Attach(kRulesJsonAttachment, "application/json", rules.dump());
  recorder_.Attach(kMonitorsJsonAttachment, "application/json", MonitorsToJson(NavigationMonitors().schema()).dump());

  recorder_.Meta(std::string(record::kRunMetadata),
                 {{"mbl_version", MBL_VERSION},
                  {"seed", std::to_string(options.seed)},
                  {"time_limit_s", Exact(options.time_limit)},
                  {"controller", options.controller},
                  {"driver", options.driver},
                  {"qtable", qtable_name},
                  {"camera_latency_s", Exact(options.camera_latency)},
                  {"scene", world.files.empty() ? "" : world.files.front()},
                  {"scene_arg", scene.scene},
                  {"cell_size_m", Exact(scene.cell_size)},
                  {"sim_root", scene.sim_root},
                  {"goal", scene.goal},
                  {"rules", rules_name},
                  {"config", config_name}});
}

void RunRecorder::Observe(const SimRobot& robot, const NavigationModule& nav, const SensorData& data,
                          const Command& command) {
  CaptureFrame(index_++, robot, nav, data, command, frame_);
  const auto& vision = nav.GetPerception().Camera();
  const bool frame = data.camera.has_value();
  cv::Mat camera;
  if (frame) {
    const Image& image = data.camera->image;
    // A header over the packet's pixels (no copy); the recorder only reads it.
    camera = cv::Mat(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  }
  recorder_.Write(frame_, frame ? &camera : nullptr, frame && vision ? &vision->Edges() : nullptr);
}

void RunRecorder::Close() { recorder_.Close(); }

namespace {

const mcap::KeyValues& RunMetadata(const mcap::McapReader& reader, std::optional<mcap::Metadata>& storage) {
  storage = reader.FindMetadata(record::kRunMetadata);
  if (!storage) throw InputError({reader.Name(), 0, 0}, "not an MBL run recording (no mbl.run metadata)");
  return storage->metadata;
}

std::string Get(const mcap::KeyValues& m, const std::string& key, const std::string& file) {
  const auto it = m.find(key);
  if (it == m.end()) throw InputError({file, 0, 0}, "recording metadata mbl.run lacks '" + key + "'");
  return it->second;
}

}  // namespace

WorldModel LoadRecordedWorld(const mcap::McapReader& reader) {
  const std::string& file = reader.Name();
  std::optional<mcap::Metadata> storage;
  const mcap::KeyValues& m = RunMetadata(reader, storage);
  std::map<std::string, std::string> files;
  for (mcap::Attachment& a : reader.Attachments()) files[a.name] = std::move(a.data);
  const FileReader read = [&files](const std::string& path) -> std::optional<std::string> {
    const auto it = files.find(path);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  SceneArgs scene;
  scene.scene = Get(m, "scene_arg", file);
  scene.cell_size = ParseExact(m, "cell_size_m", file);
  scene.sim_root = Get(m, "sim_root", file);
  scene.goal = Get(m, "goal", file);
  const SceneOptions options = ToSceneOptions(scene);
  const std::string scene_name = Get(m, "scene", file);
  const auto text = read(scene_name);
  if (!text) throw InputError({file, 0, 0}, "the scene file '" + scene_name + "' is not attached");
  // As mbl::LoadScene does after parsing (keep in step with sim/scene_loader.cc).
  WorldModel world = ParseScene(*text, scene_name, options, read);
  world.files.insert(world.files.begin(), scene_name);
  if (world.robot.source.empty()) world.robot = *BuiltinRobot("S4Y");
  if (options.goal) AddGoalCan(world, {options.goal->x, options.goal->y, 0});
  return world;
}

RecordedRun LoadRecordedRun(const mcap::McapReader& reader, const std::string& work_dir) {
  const std::string& file = reader.Name();
  std::optional<mcap::Metadata> storage;
  const mcap::KeyValues& m = RunMetadata(reader, storage);
  RecordedRun run;
  run.world = LoadRecordedWorld(reader);
  RunOptions& o = run.options;
  const std::string seed = Get(m, "seed", file);
  if (std::from_chars(seed.data(), seed.data() + seed.size(), o.seed).ec != std::errc()) {
    throw InputError({file, 0, 0}, "recording metadata mbl.run has a bad seed '" + seed + "'");
  }
  o.time_limit = ParseExact(m, "time_limit_s", file);
  o.controller = Get(m, "controller", file);
  o.driver = m.count("driver") ? m.at("driver") : "cautious";
  if (m.count("camera_latency_s")) o.camera_latency = ParseExact(m, "camera_latency_s", file);  // (0 before it was kept)
  std::vector<std::pair<const char*, std::string*>> files = {{kRulesAttachment, &o.rules}, {kConfigAttachment, &o.config}};
  if (m.count("qtable") && !m.at("qtable").empty()) files.emplace_back(kQTableAttachment, &o.qtable);
  for (const auto& [attachment, target] : files) {
    const auto a = reader.FindAttachment(attachment);
    if (!a) throw InputError({file, 0, 0}, std::string("the recording has no ") + attachment + " attachment");
    // Checked here, so an error names the recording and the attachment, not the copy below.
    const std::string name = file + " (attachment " + attachment + ")";
    if (FindInvalidUtf8(a->data)) throw InputError({name, 0, 0}, "invalid UTF-8");
    if (target == &o.rules) (void)RuleTable::Parse(a->data, name, NavigationVocabulary());
    if (target == &o.config) (void)ParseNavConfig(a->data, name);
    if (target == &o.qtable) (void)learn::ParseQTable(a->data, name);
    *target = work_dir + "/" + attachment;
    std::ofstream out(*target, std::ios::binary);
    out << a->data;
    if (!out) throw InputError({*target, 0, 0}, "cannot write");
  }
  return run;
}

}  // namespace mbl::app
